"""Motion parameters for any robot, derived from its geometry and the built-in robot's tuning.

The walk, kicks and get-ups were tuned on the built-in DARwIn-like robot (docs/gait.md). Another
robot gets the same tuning rescaled: lengths by the ratio of leg lengths, times by its square
root (a pendulum's period grows with the square root of its length), and the CoM height the walk
holds by the ratio of the robots' CoM heights in their standing poses (the mass distribution
counts, not only the legs). For the built-in robot every ratio is 1 and the parameters are the
tuned ones, unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel

from .kicks import KickTuning
from .manager import ManagerConfig
from .model import load_placo_robot
from .walk import WalkConfig


@dataclass(frozen=True)
class Scale:
    """How a robot compares to the built-in one."""

    length: float  # leg length ratio
    com: float  # standing CoM height ratio

    @property
    def time(self) -> float:
        return math.sqrt(self.length)


_COM_HEIGHTS: dict[str, float] = {}


def _standing_com_height(robot: RobotModel) -> float:
    placo_robot = load_placo_robot(robot)
    for name, angle in robot.standing_pose().items():
        placo_robot.set_joint(name, angle)
    placo_robot.update_kinematics()
    placo_robot.update_support_side("both")
    placo_robot.ensure_on_floor()
    placo_robot.update_kinematics()
    return float(placo_robot.com_world()[2])


def standing_com_height(robot: RobotModel) -> float:
    """m: the CoM above the soles in the robot's standing pose."""
    key = robot.model_key()
    if key not in _COM_HEIGHTS:
        _COM_HEIGHTS[key] = _standing_com_height(robot)
    return _COM_HEIGHTS[key]


def scale_of(robot: RobotModel) -> Scale:
    if robot.model_key() == DARWIN_OP.model_key():
        return Scale(1.0, 1.0)
    return Scale(
        length=robot.leg_length() / DARWIN_OP.leg_length(),
        com=standing_com_height(robot) / standing_com_height(DARWIN_OP),
    )


def walk_config_for(robot: RobotModel, base: WalkConfig = WalkConfig()) -> WalkConfig:
    """`base` (the built-in robot's walk) rescaled to `robot`."""
    s = scale_of(robot)
    if s == Scale(1.0, 1.0):
        return base
    return replace(
        base,
        com_height=base.com_height * s.com,
        foot_height=base.foot_height * s.length,
        single_support_duration=base.single_support_duration * s.time,
    )


def kick_tuning_for(robot: RobotModel, base: KickTuning = KickTuning()) -> KickTuning:
    """The kicks' timing rescaled to `robot`; the lean and the ball's place are not derived (a
    search finds them: gait/drills/kick_search.py) and stay as `base` has them."""
    s = scale_of(robot)
    return base if s.length == 1.0 else replace(base, time_scale=base.time_scale * s.time)


def manager_config_for(robot: RobotModel, base: ManagerConfig = ManagerConfig()) -> ManagerConfig:
    """The motion manager's configuration for `robot`: its walk and kicks rescaled."""
    return replace(base, walk=walk_config_for(robot, base.walk), kick=kick_tuning_for(robot, base.kick))
