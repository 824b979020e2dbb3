"""The motion layer: walk (placo), kicks, get-ups, fall detection and the per-robot motion manager.

Imports only robot_models (and placo, numpy). Takes proprioception as plain arrays
(`Proprioception`) and returns joint targets; it never reads simulator ground truth. Only its
drills (gait/drills) touch MuJoCo, through robot_models' one-robot bench, to score a motion.
"""

from .determinism import reset_placo_random
from .limits import Clip, GaitLimits, InvalidGaitVector
from .manager import ManagerConfig, MotionManager, MotionMode, MotionState
from .proprioception import JOINTS, Proprioception
from .walk import WalkConfig, WalkEngine
from robot_models.fall import FallConfig, FallDetector, FallStatus  # the robot's one fall detector

__all__ = [
    "FallConfig",
    "FallDetector",
    "FallStatus",
    "Clip",
    "GaitLimits",
    "InvalidGaitVector",
    "ManagerConfig",
    "MotionManager",
    "MotionMode",
    "MotionState",
    "JOINTS",
    "Proprioception",
    "WalkConfig",
    "WalkEngine",
    "reset_placo_random",
]
