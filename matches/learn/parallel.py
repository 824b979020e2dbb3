"""The PettingZoo ParallelEnv over the 3v3 match: `matches.learn.parallel_env(**options)`.

Agents are the controlled robots (all six by default); every agent acts at every decision and
all finish together (a goal: terminated; the match's end: truncated).
"""

from __future__ import annotations

from typing import Any

from pettingzoo import ParallelEnv

from .core import MatchEpisodes
from .options import LearnOptions
from .seeds import EpisodeSeeds
from .spaces import action_space, observation_space


class SoccerParallelEnv(ParallelEnv):
    metadata = {"name": "hsm_soccer_3v3_v0", "render_modes": ["rgb_array"], "render_fps": 10, "is_parallelizable": True}

    def __init__(self, options: LearnOptions, render_mode: str | None = "rgb_array"):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        self.render_mode = render_mode
        self.core = MatchEpisodes(options)
        self.possible_agents = list(self.core.robots)
        self.agents: list[str] = []
        # One space object per agent, the same one every call (seeding an agent's space sticks).
        self._observation_spaces = {a: observation_space() for a in self.possible_agents}
        self._action_spaces = {a: action_space(self.core.limits) for a in self.possible_agents}
        self._seeds = EpisodeSeeds(options.seed)

    def observation_space(self, agent: str):
        return self._observation_spaces[agent]

    def action_space(self, agent: str):
        return self._action_spaces[agent]

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        """A new match (`options` is accepted for the API and not used: configure at construction)."""
        obs, infos = self.core.reset(self._seeds.next(seed))
        self.agents = list(self.core.live)
        return obs, infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        out = self.core.step(actions)
        self.agents = list(self.core.live)
        return out

    def render(self) -> Any:
        return self.core.render()

    def close(self) -> None:
        self.core.close()
