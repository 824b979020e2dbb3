"""`hsm-soccer tune-getup --robot FILE [--robot-config ROBOT.toml] [--side front|back|both]`: find
a robot's get-ups with the getup drill's set-up (gait/drills/getup_search.py) and print the
`[robot.getup_front]` / `[robot.getup_back]` tables to keep."""

from __future__ import annotations

import argparse

from matches.commands.robot_args import add_tuning_arguments, tuning_robot, write_tuning_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune-getup", help="search a robot's get-ups; prints the [robot.getup_*] tables")
    add_tuning_arguments(p, " per side")
    p.add_argument("--side", choices=("front", "back", "both"), default="both", help="which get-up (default both)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from gait.drills.getup_search import search_getup_tuning

    robot = tuning_robot(args)
    summary = {}
    for side in ("front", "back") if args.side == "both" else (args.side,):
        result = search_getup_tuning(robot, side, rounds=args.rounds, seed=args.seed)
        took = f", median {result.median_duration_s:.2f} s" if result.median_duration_s else ""
        print(f"# from the {side}: stood up in {result.successes} of {result.tries} tries{took}")
        print(result.toml())
        summary[side] = {k: v for k, v in asdict(result).items() if k != "tuning"} | {"toml": result.toml()}
    write_tuning_json(args.json, summary)
    return 0
