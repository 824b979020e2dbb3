"""The soccer hierarchy built on behaviors.engine: sensors, VAs, skills, roles, team, game.

Pure Python: no simulator, motion or vision import.  Entry point for a match runner:
``build_soccer_robot(config)`` (see ``robot.py``); sensors in ``sensors.py``, outputs in
``commands.py``.
"""

from .actuators import VA_NAMES, actuator_set
from .commands import HeadTarget, SoccerCommands, TeamMessageOut
from .policy import PolicyBehavior
from .robot import SoccerRobot, build_hierarchy, build_soccer_robot
from .sensors import (
    DEFAULT_KICKS,
    MOTION_STATES,
    PHASES,
    ROLES,
    BallBelief,
    FieldDims,
    GameInfo,
    GoalBelief,
    KickRegion,
    MotionInfo,
    Obstacle,
    PoseBelief,
    RobotId,
    SoccerSensors,
    TeammateInfo,
)
from .team_config import TeamConfig

__all__ = [
    "DEFAULT_KICKS",
    "MOTION_STATES",
    "PHASES",
    "ROLES",
    "BallBelief",
    "FieldDims",
    "GameInfo",
    "GoalBelief",
    "HeadTarget",
    "KickRegion",
    "MotionInfo",
    "Obstacle",
    "PoseBelief",
    "RobotId",
    "SoccerCommands",
    "SoccerSensors",
    "TeamMessageOut",
    "TeammateInfo",
    "VA_NAMES",
    "actuator_set",
    "SoccerRobot",
    "build_hierarchy",
    "build_soccer_robot",
    "TeamConfig",
    "PolicyBehavior",
]
