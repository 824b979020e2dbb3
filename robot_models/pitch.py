"""The pitch a robot plays on, as data: the field's and the ball's dimensions (KidSize rules).

The one description of them: the arena builds the world from it, the referee judges by it,
perception's field model and detectors read it, and matches/ fills the behaviours' field
dimensions (behaviors.soccer.FieldDims) from it. tests/robot_models/test_pitch_numbers.py fails if a field or
ball number is written anywhere else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FieldSpec:
    """Field geometry in metres. Lines are measured to their outer edges."""

    length: float = 9.0
    width: float = 6.0
    border: float = 1.0
    line_width: float = 0.05
    centre_circle_diameter: float = 1.5
    penalty_mark_distance: float = 1.5
    goal_area_depth: float = 1.0
    goal_area_width: float = 3.0
    penalty_area_depth: float = 2.0
    penalty_area_width: float = 5.0
    goal_width: float = 2.6  # between the inner faces of the posts
    goal_height: float = 1.2  # ground to the underside of the crossbar
    goal_depth: float = 0.6  # goal line to the back of the net
    post_diameter: float = 0.10

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"FieldSpec.{name} must be a positive number of metres, got {value!r}")
        if self.goal_width >= self.width:
            raise ValueError("FieldSpec.goal_width must be smaller than the field width")

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    def penalty_reentry_spots(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """Where a robot comes back from a removal penalty, in its team's frame (own goal at -x):
        on either touch line level with its own penalty mark, facing into the field (x, y, yaw).
        A real robot knows it is at one of these two, not which: the referee chooses."""
        x = -(self.half_length - self.penalty_mark_distance)
        return (x, self.half_width, -math.pi / 2), (x, -self.half_width, math.pi / 2)

    def goal_post_centres(self, side: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """(x, y) of the two post centres of the goal at x = side * half_length (side = +1 or -1)."""
        r = self.post_diameter / 2
        x = side * (self.half_length + r)
        y = self.goal_width / 2 + r
        return (x, y), (x, -y)


def mirror_pose(pose: tuple[float, float, float], sign: float) -> tuple[float, float, float]:
    """World frame <-> a team's field frame (x toward its opponent goal): a half turn for away."""
    x, y, yaw = pose
    if sign > 0:
        return (x, y, yaw)
    return (-x, -y, math.atan2(math.sin(yaw + math.pi), math.cos(yaw + math.pi)))


#: A thin hollow shell's moment of inertia in units of m r^2 (the ball's; the shot test in
#: matches/play/play_figures.py reads it to know how fast a struck ball rolls once it stops sliding).
SHELL_INERTIA_RATIO = 2.0 / 3.0


@dataclass(frozen=True)
class BallSpec:
    """A FIFA size-1 ball: a hollow 0.2 kg shell. Friction is (sliding, torsional, rolling)."""

    diameter: float = 0.145
    mass: float = 0.20
    sliding_friction: float = 0.8
    torsional_friction: float = 0.005
    rolling_friction: float = 0.0068

    def __post_init__(self) -> None:
        if not 0.14 <= self.diameter <= 0.15:
            raise ValueError(f"BallSpec.diameter must be 0.14-0.15 m (FIFA size 1), got {self.diameter}")
        if not 0.15 <= self.mass <= 0.30:
            raise ValueError(f"BallSpec.mass must be 0.15-0.30 kg, got {self.mass}")
        for name in ("sliding_friction", "torsional_friction", "rolling_friction"):
            if getattr(self, name) < 0:
                raise ValueError(f"BallSpec.{name} must not be negative")

    @property
    def radius(self) -> float:
        return self.diameter / 2

    def shell_inertia(self) -> float:
        return SHELL_INERTIA_RATIO * self.mass * self.radius**2
