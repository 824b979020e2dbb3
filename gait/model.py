"""Loads the placo model of a robot (a `RobotModel`: the built-in description or a model file).

placo reads the same MJCF that MuJoCo simulates (robot_placo.xml: no floor, no free joint), so the
kinematics the gait plans with are the kinematics the simulator runs. The file is written once per
distinct robot into a cache folder keyed by the robot's `model_key`.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

import numpy as np
import placo

from robot_models import joint_names
from robot_models.mjcf import REQUIRED_FRAMES, atomic_write
from robot_models.robot_model import RobotModel

_CACHE_ENV = "HSM_SOCCER_GAIT_CACHE"


def placo_model_path(robot: RobotModel) -> str:
    """Path of robot_placo.xml for `robot`, written on first use (atomic, so parallel runs are safe)."""
    root = os.environ.get(_CACHE_ENV) or os.path.join(tempfile.gettempdir(), "hsm_soccer_gait")
    folder = os.path.join(root, robot.model_key())
    path = os.path.join(folder, "robot_placo.xml")
    if not os.path.exists(path):
        os.makedirs(folder, exist_ok=True)
        atomic_write(path, robot.placo_xml())
    return path


@contextlib.contextmanager
def _quiet_stdout():
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def load_placo_robot(desc: RobotModel) -> placo.HumanoidRobot:
    """A placo HumanoidRobot for `desc`, checked for the frames and joints the gait needs.

    Velocity limits are set to the servo's no-load speed: placo reads none from the MJCF (they
    would be infinite) and a reference the servos cannot follow is a fall.
    """
    path = placo_model_path(desc)
    with _quiet_stdout():  # placo prints "Loading model" on stdout, which drills keep for JSON
        robot = placo.HumanoidRobot(path, placo.Flags.mjcf)
    frames = set(robot.frame_names())
    missing = [f for f in (*REQUIRED_FRAMES, "left_hip_yaw") if f not in frames]
    joints = set(robot.joint_names())
    missing += [j for j in joint_names() if j not in joints]
    if missing:
        raise ValueError(f"placo model lacks frames/joints the gait needs: {missing}")
    robot.set_velocity_limits(desc.actuator.no_load_speed)
    return robot


def reset_placo_robot(robot: placo.HumanoidRobot) -> None:
    """Puts a placo model back in the state `load_placo_robot` returns it in, so a model can be
    reused instead of loaded again (every load keeps ~0.9 MB of native memory for good).

    placo's `reset()` puts q back to neutral only: the velocities and accelerations of the last
    solve, the support side and the support frame (which `ensure_on_floor` places the robot by)
    stay as the last walk or kick left them.
    """
    robot.reset()
    robot.state.qd = np.zeros_like(robot.state.qd)
    robot.state.qdd = np.zeros_like(robot.state.qdd)
    robot.update_kinematics()
    robot.update_support_side("left")  # a loaded model's, which sets the support frame too
    robot.set_T_world_support(np.eye(4))
