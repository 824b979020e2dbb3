"""One-shot motions: the common shape of kicks, get-ups and the move into the stand pose.

A motion is started from the robot's measured joint angles, stepped once per control tick with
the latest proprioception, returns 20 joint targets per step and says when it is done.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .proprioception import JOINTS, Proprioception

_INDEX = {n: i for i, n in enumerate(JOINTS)}


class Motion:
    """Base class: subclasses implement `_targets(t, p)` and set `duration`."""

    name = "motion"
    duration = 0.0

    def __init__(self) -> None:
        self.t = 0.0
        self.done = False
        self.start_pose = np.zeros(len(JOINTS))

    def start(self, p: Proprioception) -> None:
        self.t = 0.0
        self.done = False
        self.start_pose = p.joint_pos.copy()

    def step(self, p: Proprioception, dt: float) -> np.ndarray:
        self.t += dt
        out = self._targets(min(self.t, self.duration), p)
        if self.t >= self.duration - 1e-9:
            self.done = True
        return out

    def _targets(self, t: float, p: Proprioception) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError


def pose_array(pose: dict[str, float], base: np.ndarray | None = None) -> np.ndarray:
    """A 20-vector from a {joint: angle} dict, unnamed joints taken from `base` (or zero)."""
    out = np.zeros(len(JOINTS)) if base is None else np.array(base, dtype=float)
    for name, value in pose.items():
        out[_INDEX[name]] = value
    return out


def _smooth(u: float) -> float:
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


@dataclass(frozen=True)
class Keyframe:
    """Reach `pose` (joint -> rad; others keep the previous keyframe's value) at time `t` (s)."""

    t: float
    pose: dict[str, float]


class KeyframeMotion(Motion):
    """Smoothstep interpolation through keyframes, starting from the measured pose.

    Keyframes suit get-ups: they are whole-body postures against the ground, where a task-space
    solver has no model of the contacts to lean on.
    """

    def __init__(self, name: str, keyframes: list[Keyframe]):
        super().__init__()
        self.name = name
        self.keyframes = sorted(keyframes, key=lambda k: k.t)
        self.duration = self.keyframes[-1].t
        self._poses: list[np.ndarray] = []

    def start(self, p: Proprioception) -> None:
        super().start(p)
        prev = self.start_pose
        self._poses = []
        for k in self.keyframes:
            prev = pose_array(k.pose, prev)
            self._poses.append(prev)

    def _targets(self, t: float, p: Proprioception) -> np.ndarray:
        t_prev, q_prev = 0.0, self.start_pose
        for k, q in zip(self.keyframes, self._poses):
            if t <= k.t:
                span = k.t - t_prev
                u = 1.0 if span <= 0 else (t - t_prev) / span
                return q_prev + _smooth(u) * (q - q_prev)
            t_prev, q_prev = k.t, q
        return self._poses[-1].copy()


class MoveTo(Motion):
    """Move smoothly from the measured pose to a fixed pose (e.g. into the walk's stand pose)."""

    def __init__(self, target: np.ndarray, duration: float = 0.6, name: str = "move_to"):
        super().__init__()
        self.name = name
        self.target = np.asarray(target, dtype=float)
        self.duration = duration

    def _targets(self, t: float, p: Proprioception) -> np.ndarray:
        return self.start_pose + _smooth(t / self.duration) * (self.target - self.start_pose)
