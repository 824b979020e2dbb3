"""Two reference policies (observation -> action): a random one and a scripted walk to the ball.

They read the observation by entry name (`behaviors.soccer.observation.INDEX`), so they run in the
environments (numpy arrays) and in `PolicyBehavior` (tuples) alike. A team TOML names the
scripted one as `"matches.learn.policies:walk_to_ball"`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any
from collections.abc import Sequence

from behaviors.soccer.observation import INDEX
from robot_models.pitch import BallSpec


@dataclass(frozen=True)
class WalkToBallPolicy:
    """Walk straight at the ball estimate, turning to face it and looking at it; turn in place
    while there is none. Never kicks: touching the ball is walking into it."""

    max_forward: float = 0.2  # m/s
    min_forward: float = 0.08  # m/s: keeps walking into the ball rather than stopping at it
    speed_gain: float = 0.8  # m/s per m to the ball
    turn_gain: float = 1.5  # rad/s per rad of bearing
    max_turn: float = 0.8  # rad/s
    walk_within_deg: float = 60.0  # the ball this far off the heading: turn on the spot first
    search_turn: float = 0.5  # rad/s
    camera_height: float = 0.42  # m: for the head pitch that centres the ball
    ball_radius: float = BallSpec().radius

    def __call__(self, obs: Sequence[float]) -> dict[str, Any]:
        if obs[INDEX["ball_known"]] < 0.5:
            return {"gait": (0.0, 0.0, self.search_turn), "kick": 0, "head": (0.0, 0.5)}
        x, y = float(obs[INDEX["ball_x_robot"]]), float(obs[INDEX["ball_y_robot"]])
        distance = math.hypot(x, y)
        bearing = math.atan2(y, x)
        wz = max(-self.max_turn, min(self.max_turn, self.turn_gain * bearing))
        ahead = abs(bearing) < math.radians(self.walk_within_deg)
        vx = (
            max(self.min_forward, min(self.max_forward, self.speed_gain * distance)) * math.cos(bearing)
            if ahead
            else 0.0
        )
        pitch = math.atan2(self.camera_height - self.ball_radius, max(distance, 0.05))
        return {"gait": (vx, 0.0, wz), "kick": 0, "head": (bearing, pitch)}


#: The scripted policy with its defaults (what team TOMLs name).
walk_to_ball = WalkToBallPolicy()


class RandomPolicy:
    """Samples the action space (seeded, so a run repeats)."""

    def __init__(self, action_space: Any, seed: int = 0):
        self.space = action_space
        self.space.seed(seed)

    def __call__(self, obs: Any) -> Any:
        return self.space.sample()
