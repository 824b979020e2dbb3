"""`hsm-soccer drill NAME --seed N [--param KEY=VALUE ...] [--json FILE]`: run one drill, print JSON."""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("drill", help="run one skill drill (walk, turn, kick, getup, ...) and print metrics")
    p.add_argument("name", help="drill name; `hsm-soccer drill list` lists them")
    p.add_argument("--seed", type=int, default=0, help="random seed (same seed, same JSON)")
    p.add_argument(
        "--param", action="append", default=[], metavar="KEY=VALUE", help="override a drill parameter (repeatable)"
    )
    p.add_argument("--json", metavar="FILE", help="also write the metrics to FILE (atomically)")
    add_robot_arguments(p, "the robot the drill runs (default: the built-in one)")
    p.set_defaults(func=run)


def add_robot_arguments(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("--robot", metavar="FILE", help=f"a robot model file (.urdf or MJCF .xml): {what}")
    p.add_argument(
        "--robot-config",
        metavar="ROBOT.toml",
        help="a TOML with a [robot] table as a team file's ([robot.servo], [robot.camera], [robot.walk]); "
        "--robot replaces its model",
    )


def robot_section(args: argparse.Namespace):
    """The [robot] settings the command line gives: --robot-config's, with --robot's model."""
    import os

    from matches.play.robot_section import RobotSection, load_robot_config

    section = load_robot_config(args.robot_config) if args.robot_config else RobotSection(source="--robot")
    if args.robot:
        from dataclasses import replace

        section = replace(section, model=os.path.abspath(args.robot))
    return section


def run(args: argparse.Namespace) -> int:
    from matches.drills import parse_params, registry, run_drill
    from matches.recording.output_dir import prepare_file
    from matches.play.results import write_json_atomic

    specs = registry()
    if args.name == "list":
        for name, spec in sorted(specs.items()):
            defaults = " ".join(f"{k}={v}" for k, v in spec.params.items())
            print(f"{name:10s} {spec.help} [{defaults}]")
        return 0
    if args.name not in specs:
        raise ValueError(f"unknown drill {args.name!r}; known: {', '.join(sorted(specs))}")
    params = parse_params(specs[args.name], args.param)
    if args.json:  # before the drill runs: a --json that cannot be written is one clear error
        prepare_file(args.json, flag="--json")
    robot = None
    if args.robot or args.robot_config:
        from gait.drills import DrillRobot

        section = robot_section(args)
        robot = DrillRobot(section.robot(), section.manager_config(), section.label())
    result = run_drill(args.name, args.seed, params, robot=robot)
    text = json.dumps(result, indent=2, sort_keys=True)
    print(text)
    if args.json:
        write_json_atomic(args.json, result, sort_keys=True)
    return 0
