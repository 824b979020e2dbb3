"""How long the ball has lain still: a robot's own estimate, from its ball belief in the field frame.

A ball that stays within `radius` of one spot is at rest; a ball that leaves it fast has moved and
starts a new rest, one that leaves it slowly is the robot's pose estimate drifting and keeps its
rest; an unknown ball ends the rest. Behaviours read it as a virtual sensor
(`BallBelief.seconds_still`): an opponent at a ball that has lain still for many seconds is not
playing it.
"""

from __future__ import annotations

import math

#: m: the estimate's jitter at rest (camera: a few centimetres; a kicked ball leaves it at once).
REST_RADIUS_M = 0.15


#: m/s: a ball estimate faster than this is moving; slower, a change of spot is the robot's own pose
#: estimate drifting (it carries the ball's field position with it: 0.3 m in 20 s beside a goalie).
MOVING_SPEED = 0.3


class BallRest:
    def __init__(self, radius: float = REST_RADIUS_M, moving_speed: float = MOVING_SPEED) -> None:
        self.radius = radius
        self.moving_speed = moving_speed
        self._spot: tuple[float, float, float] | None = None  # x, y, since

    def reset(self) -> None:
        self._spot = None

    def update(
        self, ball_xy: tuple[float, float] | None, now: float, velocity: tuple[float, float] = (0.0, 0.0)
    ) -> float:
        """Seconds the ball has rested, given this tick's estimate (None: unknown) and its velocity.
        Off its spot and fast, the ball has moved: the rest starts again; off it and slow, the spot
        follows the estimate and the rest goes on."""
        if ball_xy is None:
            self._spot = None
            return 0.0
        spot = self._spot
        if spot is None:
            self._spot = spot = (ball_xy[0], ball_xy[1], now)
        elif math.hypot(ball_xy[0] - spot[0], ball_xy[1] - spot[1]) > self.radius:
            since = now if math.hypot(*velocity) > self.moving_speed else spot[2]
            self._spot = spot = (ball_xy[0], ball_xy[1], since)
        return now - spot[2]
