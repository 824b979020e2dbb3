"""The Gymnasium env: one controlled robot (default home_2), every other robot plays its HSM.

env = matches.learn.gym_env(perception="oracle", seconds=60)
env = gymnasium.make("hsm-soccer/OneRobot-v0", perception="oracle")   # after import matches.learn
"""

from __future__ import annotations

from typing import Any

import gymnasium

from .core import MatchEpisodes
from .options import LearnOptions
from .seeds import EpisodeSeeds
from .spaces import action_space, observation_space

DEFAULT_ROBOT = "home_2"


class SoccerGymEnv(gymnasium.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **options: Any):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        opts = LearnOptions.from_kwargs({"controlled": (DEFAULT_ROBOT,)}, **options)
        if len(opts.controlled_robots) != 1:
            raise ValueError(
                f"the Gymnasium env controls one robot, got controlled={opts.controlled_robots}: "
                "pass one name (controlled='home_2') or use matches.learn.parallel_env"
            )
        self.render_mode = render_mode
        self.core = MatchEpisodes(opts)
        self.robot = opts.controlled_robots[0]
        self.observation_space = observation_space()
        self.action_space = action_space(self.core.limits)
        self._seeds = EpisodeSeeds(opts.seed)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        """A new match (`options` is accepted for the API and not used: configure at construction)."""
        super().reset(seed=seed)
        obs, infos = self.core.reset(self._seeds.next(seed))
        return obs[self.robot], infos[self.robot]

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        obs, rewards, terminated, truncated, infos = self.core.step({self.robot: action})
        r = self.robot
        return obs[r], rewards[r], terminated[r], truncated[r], infos[r]

    def render(self) -> Any:
        return self.core.render()

    def close(self) -> None:
        self.core.close()
