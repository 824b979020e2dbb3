"""`hsm-soccer model`: write the built-in robot's MJCF, the file placo loads and the 3v3 world
(`--out DIR`), or check a robot model file of your own and print what it holds (`--robot FILE`)."""

from __future__ import annotations

import argparse
import os


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("model", help="write the robot and 3v3 world MJCF files, or check a robot model file")
    p.add_argument("--out", help="output folder for the built-in robot's and the 3v3 world's MJCF files")
    p.add_argument(
        "--robot",
        metavar="FILE",
        help="a robot model (.urdf, or MJCF .xml) to check: the joints and frames a humanoid needs, its mass, "
        "height, leg length, foot size and camera height",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.robot is None and args.out is None:
        raise ValueError("give --out DIR (write the built-in robot's files) or --robot FILE (check a model file)")
    if args.robot is not None:
        from robot_models.model_file import check_robot_file

        for line in check_robot_file(args.robot).summary():
            print(line)
    if args.out is not None:
        _write_builtin(args.out)
    return 0


def _write_builtin(out: str) -> None:
    from matches.arena import build_world, default_3v3
    from robot_models import DARWIN_OP, write_robot_files
    from robot_models.mjcf import atomic_write

    paths = write_robot_files(DARWIN_OP, out)
    world_path = os.path.join(out, "world_3v3.xml")
    atomic_write(world_path, build_world(default_3v3()).to_xml())
    paths["world_3v3"] = world_path
    for key, path in paths.items():
        print(f"{key}: {path}")
