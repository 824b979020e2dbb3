"""`hsm-soccer tune-getup --robot FILE [--robot-config ROBOT.toml] [--side front|back|both]`: find
a robot's get-ups with the getup drill's set-up (gait/drills/getup_search.py) and print the
`[robot.getup_front]` / `[robot.getup_back]` tables to keep."""

from __future__ import annotations

import argparse
import json

from matches.commands.drill import add_robot_arguments, robot_section


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune-getup", help="search a robot's get-ups; prints the [robot.getup_*] tables")
    add_robot_arguments(p, "the robot to tune")
    p.add_argument("--side", choices=("front", "back", "both"), default="both", help="which get-up (default both)")
    p.add_argument("--rounds", type=int, default=8, help="cross-entropy rounds per side (default 8)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the search (same seed, same result)")
    p.add_argument("--json", metavar="FILE", help="also write the search's figures to FILE (atomically)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if not (args.robot or args.robot_config):
        raise ValueError("give --robot FILE (and optionally --robot-config ROBOT.toml): the robot to tune")
    if args.rounds < 1:
        raise ValueError(f"--rounds must be 1 or more, got {args.rounds}")
    from dataclasses import asdict

    from gait.drills import DrillRobot
    from gait.drills.getup_search import search_getup_tuning
    from matches.play.results import write_json_atomic
    from matches.recording.output_dir import prepare_file

    if args.json:
        prepare_file(args.json, flag="--json")
    section = robot_section(args)
    robot = DrillRobot(section.robot(), section.manager_config(), section.label())
    summary = {}
    for side in ("front", "back") if args.side == "both" else (args.side,):
        result = search_getup_tuning(robot, side, rounds=args.rounds, seed=args.seed)
        took = f", median {result.median_duration_s:.2f} s" if result.median_duration_s else ""
        print(f"# from the {side}: stood up in {result.successes} of {result.tries} tries{took}")
        print(result.toml())
        summary[side] = {k: v for k, v in asdict(result).items() if k != "tuning"} | {"toml": result.toml()}
    if args.json:
        write_json_atomic(args.json, json.loads(json.dumps(summary, default=float)), sort_keys=True)
    return 0
