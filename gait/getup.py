"""Get-up motions from lying on the front and on the back, as whole-body keyframes.

Why keyframes, not the IK: on the ground the robot is supported by hands, knees and feet at
once, which placo's walk model does not describe; a posture script is what works on real
kid-size robots too. The sequence for both sides:
1. arms out sideways (shoulder roll ~65 deg): the pitch joints can then turn without sweeping
   the arms through the ground;
2. arms turned overhead (front: pitch -2.4, back: +2.9) and brought in: hands on the ground;
3. legs folded fully under the hips while the arms push the chest up (front) or sit the trunk
   up (back);
4. a throw: the arms swing through (their reaction pitches the trunk over the feet) while the
   knees spread (hip roll out, soles kept flat by the ankle roll), which lets the pelvis drop
   between the knees so the CoM can pass over the feet; from that squat, rise into the stand.

Measured (docs/gait.md): 20/20 from the front (5.8 s) and 20/20 from the back (5.4 s) in the
getup drill. Lying on a flank, the robot first rolls off it with the legs and upper arm swung
forward (`ROLL` with `ROLL_SWUNG_FORWARD`), and after a failed try with them swung back (`ROLL`),
in turn; then the front or back get-up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robot_models.robot_model import RobotModel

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


# Keyframes (t in s from the start; left-side values, mirrored onto the right by `_both`).
# Found by a cross-entropy search over 7 keyframes x (time + 7 sagittal/roll joints) in the drill
# simulation, starting from the hand-written script (docs/gait.md), then checked on 20 seeds.
# Joints not named keep the previous keyframe's value; hip_yaw and the head stay at zero.
_FRONT = [
    # Flat, arms out sideways so the shoulders can turn without sweeping the ground.
    (
        0.35,
        dict(
            shoulder_pitch=-0.07,
            shoulder_roll=1.10,
            elbow=0.47,
            hip_pitch=-0.31,
            knee=0.16,
            ankle_pitch=-0.04,
            hip_roll=-0.08,
            hip_yaw=0.0,
            head_pitch=0.0,
            head_yaw=0.0,
        ),
    ),
    # Arms turned overhead, then brought in: hands on the ground ahead of the head.
    (
        0.65,
        dict(
            shoulder_pitch=-2.38,
            shoulder_roll=1.09,
            elbow=-0.01,
            hip_pitch=0.02,
            knee=-0.10,
            ankle_pitch=-0.24,
            hip_roll=-0.30,
        ),
    ),
    (
        0.93,
        dict(
            shoulder_pitch=-2.46,
            shoulder_roll=0.21,
            elbow=0.33,
            hip_pitch=-0.10,
            knee=-0.09,
            ankle_pitch=-0.01,
            hip_roll=-0.05,
        ),
    ),
    # Arms push the chest up while the legs fold fully under the hips (hands and toes).
    (
        1.59,
        dict(
            shoulder_pitch=-1.41,
            shoulder_roll=-0.03,
            elbow=0.05,
            hip_pitch=-1.69,
            knee=2.11,
            ankle_pitch=-1.26,
            hip_roll=-0.16,
        ),
    ),
    # Arms back overhead (hands reach further ahead), hips opening a little.
    (
        2.33,
        dict(
            shoulder_pitch=-2.82,
            shoulder_roll=-0.13,
            elbow=-0.13,
            hip_pitch=-1.29,
            knee=2.27,
            ankle_pitch=-0.84,
            hip_roll=0.18,
        ),
    ),
    # The throw: arms swept from overhead down (0.6 s) while the hips close again and the knees
    # spread (hip roll out): the spread legs let the pelvis drop between the knees, so the CoM
    # passes back over the feet, and the arms' swing carries it there.
    (
        2.95,
        dict(
            shoulder_pitch=-0.44,
            shoulder_roll=0.05,
            elbow=0.01,
            hip_pitch=-1.74,
            knee=2.27,
            ankle_pitch=-1.26,
            hip_roll=0.34,
        ),
    ),
    # Squat with the arms behind (a counterweight), knees apart; then rise into the stand.
    (
        3.69,
        dict(
            shoulder_pitch=0.26,
            shoulder_roll=-0.20,
            elbow=0.01,
            hip_pitch=-1.00,
            knee=2.08,
            ankle_pitch=-1.07,
            hip_roll=0.43,
        ),
    ),
]
_BACK = [
    (
        0.39,
        dict(
            shoulder_pitch=0.25,
            shoulder_roll=1.14,
            elbow=0.11,
            hip_pitch=0.21,
            knee=-0.10,
            ankle_pitch=0.61,
            hip_roll=-0.31,
            hip_yaw=0.0,
            head_pitch=0.0,
            head_yaw=0.0,
        ),
    ),
    # Arms turned overhead past the head, then in: hands on the ground behind the shoulders.
    (
        0.83,
        dict(
            shoulder_pitch=2.92,
            shoulder_roll=1.31,
            elbow=-0.01,
            hip_pitch=-0.31,
            knee=-0.10,
            ankle_pitch=-0.06,
            hip_roll=0.40,
        ),
    ),
    (
        1.14,
        dict(
            shoulder_pitch=2.82,
            shoulder_roll=-0.05,
            elbow=-0.03,
            hip_pitch=-0.46,
            knee=0.34,
            ankle_pitch=-0.28,
            hip_roll=0.05,
        ),
    ),
    # Sit up: the arms push the trunk up from behind while the legs fold (feet by the hips).
    (
        1.76,
        dict(
            shoulder_pitch=1.54,
            shoulder_roll=0.07,
            elbow=-0.24,
            hip_pitch=-1.74,
            knee=2.16,
            ankle_pitch=-1.16,
            hip_roll=-0.14,
        ),
    ),
    (
        2.55,
        dict(
            shoulder_pitch=2.17,
            shoulder_roll=-0.09,
            elbow=-0.13,
            hip_pitch=-1.48,
            knee=2.27,
            ankle_pitch=-1.26,
            hip_roll=-0.18,
        ),
    ),
    # The rock forward: arms swung from behind to down (their reaction pitches the trunk forward)
    # with the knees spread wide (hip roll 45 deg, a frog squat): the pelvis passes between the
    # knees onto the feet.
    (
        3.17,
        dict(
            shoulder_pitch=0.13,
            shoulder_roll=0.02,
            elbow=0.28,
            hip_pitch=-1.74,
            knee=2.27,
            ankle_pitch=-0.22,
            hip_roll=0.78,
        ),
    ),
    (
        3.93,
        dict(
            shoulder_pitch=0.64,
            shoulder_roll=0.09,
            elbow=0.19,
            hip_pitch=-1.74,
            knee=2.27,
            ankle_pitch=-0.96,
            hip_roll=0.62,
        ),
    ),
]


def _with_ankle_roll(script):
    """Soles kept parallel to the ground: the ankle roll undoes the hip roll."""
    out = []
    for t, pose in script:
        pose = dict(pose)
        if "hip_roll" in pose:
            pose["ankle_roll"] = -pose["hip_roll"]
        out.append((t, pose))
    return out


GETUP_SCRIPTS = {
    "front": _with_ankle_roll(_FRONT),
    "back": _with_ankle_roll(_BACK),
}
#: Lying on a flank (written for the left flank down; the arm on top is set by `_ROLL_UPPER`):
#: legs stretched back and apart, knees a little bent, the upper arm swung back over the trunk:
#: the body tips onto its back, where the manager starts the back get-up. (A short search over
#: these values in the simulation, pushes from the left and the right; docs/gait.md.)
ROLL = [
    (
        0.4,
        dict(
            shoulder_pitch=0.07,
            shoulder_roll=0.47,
            elbow=0.37,
            hip_pitch=0.5,
            knee=0.61,
            ankle_pitch=0.0,
            hip_roll=0.32,
            ankle_roll=-0.32,
            hip_yaw=0.0,
            head_pitch=0.0,
            head_yaw=0.0,
        ),
    ),
    (1.0, dict()),
]
_ROLL_UPPER = dict(shoulder_pitch=1.43, shoulder_roll=0.49)
#: The roll's other way, tried first: hips flexed (legs forward) and the upper arm's pitch
#: mirrored (swung forward). With a ball 0.10-0.16 m behind the back, `ROLL` alone left the robot
#: on its flank for 25 s in 5 of 8 placements (both flanks), this one first stood it up in all 8
#: within 9.2 s (docs/gait.md, session 26). A 120 s match (seed 3) lost a robot to a "fallen for
#: 20 s" penalty that way: five rolls onto the back, each stopped by the ball and a robot beside it.
ROLL_SWUNG_FORWARD = dict(hip_pitch=-1.2)

#: Time from the last keyframe into the walk's stand pose (s).
GETUP_RISE = {"front": 1.13, "back": 1.04}


class Brace:
    """The pose held while falling: knees bent, arms forward and elbows soft, head tucked."""

    def __init__(self, desc: RobotModel):
        pose = dict(desc.standing_pose())
        pose.update(_both(dict(shoulder_pitch=-0.8, elbow=-0.6)))
        pose["head_pitch"] = math.radians(30.0)
        self.pose = pose_array(pose)

    def brace_pose(self, p: Proprioception) -> np.ndarray:
        return self.pose.copy()


#: Where the scripts' phases start (keyframe index): the legs fold under the hips, then the throw.
FOLD_FROM, THROW_FROM = 3, 5
FOLD_JOINTS = ("hip_pitch", "knee", "ankle_pitch", "shoulder_pitch", "hip_roll")
THROW_JOINTS = ("shoulder_pitch", "hip_pitch")


@dataclass(frozen=True)
class GetupTuning:
    """How a robot's get-up from one side differs from the built-in robot's script: slower or
    faster (`time_scale`, `rise_scale` for the last rise into the stand), the fold deeper or
    shallower (offsets, rad, on every keyframe from the fold on), the throw's arms and hips
    (offsets on the throw's keyframes). Found for a robot by `hsm-soccer tune-getup`
    (gait/drills/getup_search.py), kept in its `[robot.getup_front]` / `[robot.getup_back]`."""

    time_scale: float = 1.0
    rise_scale: float = 1.0
    fold_hip_pitch: float = 0.0
    fold_knee: float = 0.0
    fold_ankle_pitch: float = 0.0
    fold_shoulder_pitch: float = 0.0
    fold_hip_roll: float = 0.0
    throw_shoulder_pitch: float = 0.0
    throw_hip_pitch: float = 0.0

    def script(self, script: list[tuple[float, dict[str, float]]]) -> list[tuple[float, dict[str, float]]]:
        """`script` (left-side keyframes) with this tuning."""
        out = []
        for i, (t, pose) in enumerate(script):
            pose = dict(pose)
            if i >= FOLD_FROM:
                for joint in FOLD_JOINTS:
                    if joint in pose:
                        pose[joint] += getattr(self, f"fold_{joint}")
            if i >= THROW_FROM:
                for joint in THROW_JOINTS:
                    if joint in pose:
                        pose[joint] += getattr(self, f"throw_{joint}")
            out.append((t * self.time_scale, pose))
        return _with_ankle_roll(out)


def make_getup(
    side: str,
    desc: RobotModel,
    stand_pose: np.ndarray | None = None,
    tuning: GetupTuning = GetupTuning(),
    attempt: int = 0,
):
    """The get-up for `side` ('front' or 'back'), the roll off a flank ('left', 'right'), or
    the Brace.

    The last keyframe is the walk's stand pose (`stand_pose`) or the description's; `tuning` is
    the robot's for that side. `attempt`: the failed tries before this one; a flank roll swings
    the other way on every second try, so a roll blocked one way is not repeated until the
    penalty.
    """
    if side == "brace":
        return Brace(desc)
    if side in ("left", "right"):
        return _roll(side, swung_forward=attempt % 2 == 0)
    key = "back" if side == "back" else "front"
    script = tuning.script(GETUP_SCRIPTS[key])
    frames = [Keyframe(t, _both(p)) for t, p in script]
    final = dict(zip(JOINTS, stand_pose)) if stand_pose is not None else desc.standing_pose()
    frames.append(Keyframe(script[-1][0] + GETUP_RISE[key] * tuning.rise_scale, final))
    return KeyframeMotion(f"getup_{side}", frames)


def _roll(side: str, swung_forward: bool = False) -> KeyframeMotion:
    """Tip off the `side` flank (then the manager sees 'back' or 'front' and gets up):
    `ROLL`, or with `swung_forward` the legs and upper arm brought forward instead."""
    upper = "right" if side == "left" else "left"
    sign = 1.0 if upper == "left" else -1.0
    arm_pitch = -_ROLL_UPPER["shoulder_pitch"] if swung_forward else _ROLL_UPPER["shoulder_pitch"]
    frames = []
    for t, pose in ROLL:
        if pose and swung_forward:
            pose = {**pose, **ROLL_SWUNG_FORWARD}
        full = _both(pose)
        if pose:
            full[f"{upper}_shoulder_pitch"] = arm_pitch
            full[f"{upper}_shoulder_roll"] = sign * _ROLL_UPPER["shoulder_roll"]
        frames.append(Keyframe(t, full))
    return KeyframeMotion(f"roll_{side}_swung_forward" if swung_forward else f"roll_{side}", frames)
