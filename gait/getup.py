"""Get-up motions from lying on the front and on the back, as whole-body keyframes.

Why keyframes, not the IK: on the ground the robot is supported by hands, knees and feet at
once, which placo's walk model does not describe; a posture script is what works on real
kid-size robots too. The sequence for both sides:
1. arms out sideways (shoulder roll ~75 deg): the pitch joints can then turn without sweeping
   the arms through the ground;
2. arms turned overhead (front: pitch -2.5, back: +2.5) and brought in: hands on the ground;
3. legs tucked (hips and knees fully bent, ankles flexed) while the arms push the chest up
   (front) or sit the trunk up (back);
4. the arms push the trunk over the feet, then the robot rises from the squat into the stand.

STATUS (measured, docs/gait.md): steps 1-3 work from both sides (the trunk reaches ~40-55 deg
from vertical); step 4 does not yet bring the CoM over the feet, so these motions do NOT yet
get the robot up. The manager retries them; the drills report `success: false`.
"""

from __future__ import annotations

import math

import numpy as np

from robot_models import RobotDescription

from .motion import Keyframe, KeyframeMotion, pose_array
from .proprioception import JOINTS, Proprioception

_MIRRORED = ("roll", "yaw")


def _both(pose: dict[str, float]) -> dict[str, float]:
    """A pose written once for the left side, mirrored onto the right (roll and yaw flip sign)."""
    out: dict[str, float] = {}
    for kind, value in pose.items():
        if kind.startswith("head_"):
            out[kind] = value
            continue
        out[f"left_{kind}"] = value
        out[f"right_{kind}"] = -value if kind.split("_")[-1] in _MIRRORED else value
    return out


def _script(arm_over: float, arm_push: float, arm_over_feet: float) -> list[tuple[float, dict[str, float]]]:
    flat = dict(shoulder_pitch=0.0, shoulder_roll=1.3, elbow=0.0, hip_pitch=0.0, knee=0.0,
                ankle_pitch=0.0, hip_roll=0.0, ankle_roll=0.0, hip_yaw=0.0, head_pitch=0.0, head_yaw=0.0)
    return [
        (0.4, flat),
        (0.9, dict(shoulder_pitch=arm_over)),
        (1.3, dict(shoulder_roll=0.1)),
        (2.0, dict(hip_pitch=-1.7, knee=2.27, ankle_pitch=-1.2, shoulder_pitch=arm_push)),
        (2.8, dict(shoulder_pitch=arm_over_feet)),
        (3.4, dict(shoulder_pitch=0.0)),
        (4.2, dict(hip_pitch=-0.9, knee=1.8, ankle_pitch=-0.9)),
    ]


GETUP_SCRIPTS = {
    "front": _script(-2.5, -1.6, -2.5),
    "back": _script(2.5, 1.2, 2.3),
}


class Brace:
    """The pose held while falling: knees bent, arms forward and elbows soft, head tucked."""

    def __init__(self, desc: RobotDescription):
        pose = dict(desc.standing_pose())
        pose.update(_both(dict(shoulder_pitch=-0.8, elbow=-0.6)))
        pose["head_pitch"] = math.radians(30.0)
        self.pose = pose_array(pose)

    def brace_pose(self, p: Proprioception) -> np.ndarray:
        return self.pose.copy()


def make_getup(side: str, desc: RobotDescription, stand_pose: np.ndarray | None = None):
    """The get-up for `side` ('front' or 'back'; lying on a flank uses 'front'), or the Brace.

    The last keyframe is the walk's stand pose (`stand_pose`) or the description's.
    """
    if side == "brace":
        return Brace(desc)
    script = GETUP_SCRIPTS["back" if side == "back" else "front"]
    frames = [Keyframe(t, _both(p)) for t, p in script]
    final = dict(zip(JOINTS, stand_pose)) if stand_pose is not None else desc.standing_pose()
    frames.append(Keyframe(script[-1][0] + 1.0, final))
    return KeyframeMotion(f"getup_{side}", frames)
