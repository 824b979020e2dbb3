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
    p.add_argument(
        "--robot-config",
        metavar="ROBOT.toml",
        help="a TOML with a [robot] table as a team file's (servo, camera, walk overrides): also print what "
        "the project derives for the robot (standing pose, walk)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.robot is None and args.out is None and args.robot_config is None:
        raise ValueError("give --out DIR (write the built-in robot's files) or --robot FILE (check a model file)")
    if args.robot is not None or args.robot_config is not None:
        from matches.commands.robot_args import robot_section

        section = robot_section(args)
        if section.model is not None:
            from robot_models.model_file import check_robot_file

            for line in check_robot_file(section.model).summary():
                print(line)
        for line in derived_summary(section):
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


def derived_summary(section) -> list[str]:
    """What the project derives for a robot: the standing pose and the walk's parameters."""
    from gait.derived import scale_of, standing_com_height

    robot = section.robot()
    walk = section.manager_config().walk
    pose = robot.standing_pose()
    scale = scale_of(robot)
    servo = robot.actuator
    return [
        f"servo: stall {servo.torque_limit:g} N*m, no-load {servo.no_load_speed:g} rad/s, kp {servo.kp:g}",
        f"standing: trunk {robot.standing_sole_height():.3f} m above the soles, "
        f"CoM {standing_com_height(robot):.3f} m, "
        f"feet {robot.stand_feet_spacing:.3f} m apart, knees {pose['left_knee']:.2f} rad",
        f"against the built-in robot: legs x{scale.length:.2f}, CoM height x{scale.com:.2f}",
        f"walk: CoM height {walk.com_height:.3f} m, single support {walk.single_support_duration:.3f} s, "
        f"foot lift {walk.foot_height:.3f} m",
    ]
