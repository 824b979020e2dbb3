"""The field as perception needs it: landmark positions in the field frame, as plain data.

perception/ may not import matches/, so the match runner (or the eval) fills this from its own
field description. Field frame: origin at the centre spot, x towards the away goal, y left, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: A goal's posts as seen from the field: 'left' is the post on the viewer's left when facing it.
GOAL_SIDES = (1.0, -1.0)


@dataclass(frozen=True)
class FieldLandmarks:
    """Field dimensions (metres) that localization and the detectors rely on."""

    half_length: float = 4.5
    half_width: float = 3.0
    goal_inner_width: float = 2.6
    goal_height: float = 1.2
    post_diameter: float = 0.10
    line_width: float = 0.05
    center_circle_diameter: float = 1.5
    goal_area_depth: float = 1.0
    goal_area_width: float = 3.0
    penalty_area_depth: float = 2.0
    penalty_area_width: float = 5.0
    ball_radius: float = 0.0725

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"FieldLandmarks.{name} must be a positive number of metres, got {value!r}")
        if self.goal_inner_width >= 2 * self.half_width:
            raise ValueError("FieldLandmarks.goal_inner_width must be smaller than the field width")

    def post_xy(self, goal_side: float, label: str) -> tuple[float, float]:
        """Centre of a post. goal_side +1 is the goal at +x; label is 'left'/'right' as seen from the field."""
        if label not in ("left", "right"):
            raise ValueError(f"post label must be 'left' or 'right', got {label!r}")
        r = self.post_diameter / 2
        x = goal_side * (self.half_length + r)
        y = self.goal_inner_width / 2 + r
        # Facing the +x goal from the field, +y is on the left; facing the -x goal, -y is.
        sign = 1.0 if label == "left" else -1.0
        return x, goal_side * sign * y

    def all_posts(self) -> list[tuple[float, str, tuple[float, float]]]:
        """(goal_side, label, (x, y)) for the four posts."""
        return [(s, lab, self.post_xy(s, lab)) for s in GOAL_SIDES for lab in ("left", "right")]

    def line_segments(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """Centre lines of the straight field markings (the centre circle is `center_circle`)."""
        hl, hw, c = self.half_length, self.half_width, self.line_width / 2
        segs = [((-hl + c, hw - c), (hl - c, hw - c)), ((-hl + c, -hw + c), (hl - c, -hw + c)),
                ((0.0, -hw + c), (0.0, hw - c))]
        for side in GOAL_SIDES:
            x = side * (hl - c)
            segs.append(((x, -hw + c), (x, hw - c)))
            for depth, width in ((self.goal_area_depth, self.goal_area_width),
                                 (self.penalty_area_depth, self.penalty_area_width)):
                xi = side * (hl - depth + c)
                segs.append(((xi, -width / 2 + c), (xi, width / 2 - c)))
                for s in (1.0, -1.0):
                    segs.append(((x, s * (width / 2 - c)), (xi, s * (width / 2 - c))))
        return segs

    @property
    def center_circle_radius(self) -> float:
        return self.center_circle_diameter / 2 - self.line_width / 2
