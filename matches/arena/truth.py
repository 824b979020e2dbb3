"""Simulator truth: what the world knows and no robot does.

Read once per control tick by the runner for the referee, the statistics, the timeline and, only in
the perception modes named oracle, the perceivers. Camera-mode robots never see it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import mujoco


@dataclass(frozen=True)
class RobotPose:
    """One robot's trunk in the world frame."""

    x: float
    y: float
    yaw: float
    up: float  # the trunk's z axis' world-z component: 1 upright, 0 lying (the referee's fall test)


@dataclass(frozen=True)
class WorldTruth:
    """The ball and every robot at one instant, world frame (m, rad, m/s)."""

    ball: tuple[float, float, float]
    ball_velocity: tuple[float, float]
    ball_spin: tuple[float, float, float]  # angular velocity, world frame
    robots: Mapping[str, RobotPose]

    @property
    def ball_xy(self) -> tuple[float, float]:
        return (self.ball[0], self.ball[1])


def read_truth(data: mujoco.MjData, trunk_bodies: Mapping[str, int], ball_body: int, ball_qvel: int) -> WorldTruth:
    """The truth in `data` now; `trunk_bodies` maps robot names to their trunk body ids."""
    robots = {}
    for name, body in trunk_bodies.items():
        pos = data.xpos[body]
        R = data.xmat[body].reshape(3, 3)
        robots[name] = RobotPose(float(pos[0]), float(pos[1]), math.atan2(R[1, 0], R[0, 0]), float(R[2, 2]))
    ball = data.xpos[ball_body]
    vel = data.qvel[ball_qvel : ball_qvel + 2]
    spin = data.cvel[ball_body][:3]  # a free joint's qvel holds it in the ball's own frame
    return WorldTruth(
        ball=(float(ball[0]), float(ball[1]), float(ball[2])),
        ball_velocity=(float(vel[0]), float(vel[1])),
        ball_spin=(float(spin[0]), float(spin[1]), float(spin[2])),
        robots=robots,
    )
