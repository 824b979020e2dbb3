"""The field as perception needs it: landmark positions in the field frame.

Read from the one pitch description (robot_models.pitch: FieldSpec, BallSpec), so perception and
the world it looks at always agree. Field frame: origin at the centre spot, x towards the away
goal, y left, z up.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robot_models.pitch import BallSpec, FieldSpec

#: A goal's posts as seen from the field: 'left' is the post on the viewer's left when facing it.
GOAL_SIDES = (1.0, -1.0)


@dataclass(frozen=True)
class FieldLandmarks:
    """The pitch's landmarks: the field's lines and goal posts, and the ball's size."""

    pitch: FieldSpec = field(default_factory=FieldSpec)
    ball: BallSpec = field(default_factory=BallSpec)

    @property
    def half_length(self) -> float:
        return self.pitch.half_length

    @property
    def half_width(self) -> float:
        return self.pitch.half_width

    @property
    def goal_inner_width(self) -> float:
        return self.pitch.goal_width

    @property
    def post_diameter(self) -> float:
        return self.pitch.post_diameter

    @property
    def line_width(self) -> float:
        return self.pitch.line_width

    @property
    def ball_radius(self) -> float:
        return self.ball.radius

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
        """Centre lines of the straight field markings (the centre circle is `centre_circle`)."""
        hl, hw, c = self.half_length, self.half_width, self.line_width / 2
        segs = [
            ((-hl + c, hw - c), (hl - c, hw - c)),
            ((-hl + c, -hw + c), (hl - c, -hw + c)),
            ((0.0, -hw + c), (0.0, hw - c)),
        ]
        for side in GOAL_SIDES:
            x = side * (hl - c)
            segs.append(((x, -hw + c), (x, hw - c)))
            for depth, width in (
                (self.pitch.goal_area_depth, self.pitch.goal_area_width),
                (self.pitch.penalty_area_depth, self.pitch.penalty_area_width),
            ):
                xi = side * (hl - depth + c)
                segs.append(((xi, -width / 2 + c), (xi, width / 2 - c)))
                for s in (1.0, -1.0):
                    segs.append(((x, s * (width / 2 - c)), (xi, s * (width / 2 - c))))
        return segs

    @property
    def centre_circle_radius(self) -> float:
        return self.pitch.centre_circle_diameter / 2 - self.line_width / 2
