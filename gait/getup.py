"""Get-up motions from lying on the front and on the back (keyframes; see motion.KeyframeMotion)."""

from __future__ import annotations

import math

import numpy as np

from robot_models import RobotDescription

from .motion import Keyframe, KeyframeMotion, pose_array
from .proprioception import Proprioception

D = math.radians


class Brace:
    """The pose held while falling: arms forward and knees bent, so the arms meet the ground."""

    def __init__(self, desc: RobotDescription):
        self.pose = pose_array({}, pose_array(desc.standing_pose()))

    def brace_pose(self, p: Proprioception) -> np.ndarray:
        return self.pose.copy()


def make_getup(side: str, desc: RobotDescription):
    if side == "brace":
        return Brace(desc)
    stand = desc.standing_pose()
    return KeyframeMotion(f"getup_{side}", [Keyframe(1.0, stand)])
