"""`hsm-soccer tune-kick --robot FILE [--robot-config ROBOT.toml]`: find a robot's kick tuning
with the kick drill (gait/drills/kick_search.py) and print the `[robot.kick]` table to keep."""

from __future__ import annotations

import argparse

from matches.commands.robot_args import add_tuning_arguments, tuning_robot, write_tuning_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tune-kick", help="search a robot's kick tuning with the kick drill; prints the [robot.kick] table"
    )
    add_tuning_arguments(p, "")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gait.drills.kick_search import search_kick_tuning

    robot = tuning_robot(args)
    result = search_kick_tuning(robot, rounds=args.rounds, seed=args.seed)
    for name, figures in result.kicks.items():
        kept = "kept" if name in (result.tuning.kicks or ()) else "left out"
        print(f"{name:20s} {figures['median_m']:.2f} m median, {figures['falls']} falls: {kept}")
    print(result.toml(), end="")
    write_tuning_json(
        args.json, {"score": result.score, "kicks": result.kicks, "rounds": result.rounds, "toml": result.toml()}
    )
    return 0
