"""`hsm-soccer drill NAME --seed N [--param KEY=VALUE ...] [--json FILE]`: run one drill, print JSON."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

from matches.commands.robot_args import add_robot_arguments, drill_robot


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("drill", help="run one skill drill (walk, turn, kick, getup, ...) and print metrics")
    p.add_argument("name", help="drill name; `hsm-soccer drill list` lists them")
    p.add_argument("--seed", type=int, default=0, help="random seed (same seed, same JSON)")
    p.add_argument(
        "--param", action="append", default=[], metavar="KEY=VALUE", help="override a drill parameter (repeatable)"
    )
    p.add_argument("--json", metavar="FILE", help="also write the metrics to FILE (atomically)")
    p.add_argument(
        "--sensors",
        choices=("on", "off"),
        default="on",
        help="on (default, as in matches): the robot's own noisy IMU and encoders; off: the simulator's "
        'exact readings (a team file\'s [sensors] noise = "off")',
    )
    add_robot_arguments(p, "the robot the drill runs (default: the built-in one)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.drills import parse_params, registry, run_drill
    from matches.recording.output_dir import prepare_file
    from matches.play.results import write_json_atomic
    from gait.drills import builtin_robot
    from robot_models.sensor_models import SensorNoise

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
    robot = drill_robot(args) if args.robot or args.robot_config else builtin_robot()
    robot = replace(robot, sensors=SensorNoise(enabled=args.sensors == "on"))
    result = run_drill(args.name, args.seed, params, robot=robot)
    text = json.dumps(result, indent=2, sort_keys=True)
    print(text)
    if args.json:
        write_json_atomic(args.json, result, sort_keys=True)
    return 0
