"""How long the ball has lain still: a robot's own estimate, from its ball belief in the field frame.

A ball that stays within `radius` of one spot is at rest; the spot moves on whenever the belief
leaves it, and an unknown ball ends the rest. Behaviours read it as a virtual sensor
(`BallBelief.seconds_still`): an opponent at a ball that has lain still for many seconds is not
playing it.
"""

from __future__ import annotations

import math

#: m: the estimate's jitter at rest (camera: a few centimetres; a kicked ball leaves it at once). The
#: robot's own pose estimate drifts and carries the ball's field position with it, which can end a
#: rest early (0.3 m in 20 s beside a goalie); 0.35 m did not score more against a standing team.
REST_RADIUS_M = 0.15


class BallRest:
    def __init__(self, radius: float = REST_RADIUS_M) -> None:
        self.radius = radius
        self._spot: tuple[float, float, float] | None = None  # x, y, since

    def reset(self) -> None:
        self._spot = None

    def update(self, ball_xy: tuple[float, float] | None, now: float) -> float:
        """Seconds the ball has rested at its spot, given this tick's estimate (None: unknown)."""
        if ball_xy is None:
            self._spot = None
            return 0.0
        spot = self._spot
        if spot is None or math.hypot(ball_xy[0] - spot[0], ball_xy[1] - spot[1]) > self.radius:
            self._spot = spot = (ball_xy[0], ball_xy[1], now)
        return now - spot[2]
