"""`hsm-soccer tune-kick --robot FILE [--robot-config ROBOT.toml]`: find a robot's kick tuning
with the kick drill (gait/drills/kick_search.py) and print the `[robot.kick]` table to keep."""

from __future__ import annotations

import argparse
import json

from matches.commands.drill import add_robot_arguments, robot_section


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "tune-kick", help="search a robot's kick tuning with the kick drill; prints the [robot.kick] table"
    )
    add_robot_arguments(p, "the robot to tune")
    p.add_argument("--rounds", type=int, default=8, help="cross-entropy rounds (default 8)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the search (same seed, same result)")
    p.add_argument("--json", metavar="FILE", help="also write the search's figures to FILE (atomically)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if not (args.robot or args.robot_config):
        raise ValueError("give --robot FILE (and optionally --robot-config ROBOT.toml): the robot to tune")
    if args.rounds < 1:
        raise ValueError(f"--rounds must be 1 or more, got {args.rounds}")
    from gait.drills import DrillRobot
    from gait.drills.kick_search import search_kick_tuning
    from matches.play.results import write_json_atomic
    from matches.recording.output_dir import prepare_file

    if args.json:
        prepare_file(args.json, flag="--json")
    section = robot_section(args)
    robot = DrillRobot(section.robot(), section.manager_config(), section.label())
    result = search_kick_tuning(robot, rounds=args.rounds, seed=args.seed)
    for name, figures in result.kicks.items():
        kept = "kept" if name in (result.tuning.kicks or ()) else "left out"
        print(f"{name:20s} {figures['median_m']:.2f} m median, {figures['falls']} falls: {kept}")
    print(result.toml(), end="")
    if args.json:
        summary = {"score": result.score, "kicks": result.kicks, "rounds": result.rounds, "toml": result.toml()}
        write_json_atomic(args.json, json.loads(json.dumps(summary, default=float)), sort_keys=True)
    return 0
