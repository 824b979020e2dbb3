"""`hsm-soccer model --out DIR`: write the robot MJCF, the file placo loads, and the 3v3 world."""

from __future__ import annotations

import argparse
import os


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("model", help="write the robot and 3v3 world MJCF files")
    p.add_argument("--out", required=True, help="output folder")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.arena import build_world, default_3v3
    from robot_models import DARWIN_OP, write_robot_files
    from robot_models.mjcf import _atomic_write

    paths = write_robot_files(DARWIN_OP, args.out)
    world_path = os.path.join(args.out, "world_3v3.xml")
    _atomic_write(world_path, build_world(default_3v3()).to_xml())
    paths["world_3v3"] = world_path
    for key, path in paths.items():
        print(f"{key}: {path}")
    return 0
