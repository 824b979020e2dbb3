"""The robot a command runs, from `--robot FILE` and `--robot-config ROBOT.toml` (drill,
tune-kick, tune-getup, model), and what the tune-* commands share: their flags, their checks
before the search starts and their --json figures."""

from __future__ import annotations

import argparse
import json
import os
from dataclasses import replace
from typing import Any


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
    from matches.play.robot_section import RobotSection, load_robot_config

    section = load_robot_config(args.robot_config) if args.robot_config else RobotSection(source="--robot")
    if args.robot:
        section = replace(section, model=os.path.abspath(args.robot))
    return section


def drill_robot(args: argparse.Namespace):
    """The robot the command line names, as the drills run it (gait.drills.DrillRobot)."""
    from gait.drills import DrillRobot

    section = robot_section(args)
    return DrillRobot(section.robot(), section.manager_config(), section.label())


def add_tuning_arguments(p: argparse.ArgumentParser, rounds: str) -> None:
    add_robot_arguments(p, "the robot to tune")
    p.add_argument("--rounds", type=int, default=8, help=f"cross-entropy rounds{rounds} (default 8)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the search (same seed, same result)")
    p.add_argument("--json", metavar="FILE", help="also write the search's figures to FILE (atomically)")


def tuning_robot(args: argparse.Namespace):
    """A tune-* command's robot, once its flags are checked and its --json can be written."""
    from matches.recording.output_dir import prepare_file

    if not (args.robot or args.robot_config):
        raise ValueError("give --robot FILE (and optionally --robot-config ROBOT.toml): the robot to tune")
    if args.rounds < 1:
        raise ValueError(f"--rounds must be 1 or more, got {args.rounds}")
    if args.json:
        prepare_file(args.json, flag="--json")
    return drill_robot(args)


def write_tuning_json(path: str | None, summary: dict[str, Any]) -> None:
    if path:
        from matches.play.results import write_json_atomic

        write_json_atomic(path, json.loads(json.dumps(summary, default=float)), sort_keys=True)
