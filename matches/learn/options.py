"""The options of the learning environments, checked once with errors that name the fix.

    parallel_env(perception="oracle", seconds=60, controlled=("home_2",), seed=3)

Every option has a default; an unknown option, robot or perception mode is a ValueError that
lists the choices. The match itself is an ordinary `MatchSetup` (`LearnOptions.match_setup`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable

from matches.play.match import PERCEPTION_MODES, MatchSetup
from matches.play.runner import RunnerConfig
from matches.play.team_file import TeamFile, load_team_file


@dataclass(frozen=True)
class LearnOptions:
    #: "camera" (what the head cameras see, the platform's default), "oracle" or "noisy-oracle"
    #: (simulator truth fed to the world model: several times faster, named so everywhere).
    perception: str = "camera"
    #: Match length, simulated seconds (READY and SET included); the episode ends with the match.
    seconds: float = 60.0
    #: Robots the environment controls ("home_2", ...); None: every robot of the match (a
    #: Gymnasium env: "home_2"). The others play their team's HSM.
    controlled: tuple[str, ...] | None = None
    #: The first episode's match seed (reset(seed=...) overrides it).
    seed: int = 0
    #: Decisions per simulated second; None: the brains' rate (MatchSetup.behavior_hz, 50 Hz).
    #: Rounded to a whole number of 100 Hz control ticks.
    decision_hz: float | None = None
    #: End the episode when a goal is scored (terminated); False: play on to the match's end.
    end_on_goal: bool = True
    #: Reward function (matches.learn.rewards); None: sparse, +1 per goal for, -1 per goal against.
    reward: Callable[[Any], float] | None = None
    #: Weight of the ball-progress term added to the reward (m the ball moved toward the
    #: opponent goal, per step); 0: none.
    ball_progress: float = 0.0
    #: Team files (a TOML path or a TeamFile); None: the default team of three.
    home: str | TeamFile | None = None
    away: str | TeamFile | None = None
    ready_seconds: float = 1.0
    set_seconds: float = 1.0
    #: Outside PLAYING (READY, SET, a penalty) a controlled robot is played by its team's HSM and
    #: the environment asks for no decision; False: the policy plays every phase.
    hsm_outside_play: bool = True
    #: Broadcast frame size of render(), pixels.
    render_size: tuple[int, int] = (960, 540)

    def __post_init__(self) -> None:
        if self.perception not in PERCEPTION_MODES:
            raise ValueError(
                f"unknown perception mode {self.perception!r}: pass perception= one of "
                f"{', '.join(map(repr, PERCEPTION_MODES))}"
            )
        if (
            isinstance(self.seconds, bool)
            or not isinstance(self.seconds, (int, float))
            or not (math.isfinite(self.seconds) and self.seconds > 0)
        ):
            raise ValueError(
                f"seconds is the match length in simulated seconds and must be a positive number "
                f"(e.g. seconds=60), got {self.seconds!r}"
            )
        if self.seconds <= self.ready_seconds + self.set_seconds:
            raise ValueError(
                f"seconds={self.seconds} leaves no play after READY ({self.ready_seconds} s) and SET "
                f"({self.set_seconds} s): pass a longer match or shorter ready_seconds/set_seconds"
            )
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        control_hz = RunnerConfig().control_hz
        if self.decision_hz is not None and not (
            math.isfinite(self.decision_hz) and 0 < self.decision_hz <= control_hz
        ):
            raise ValueError(f"decision_hz must be in (0, {control_hz:g}] (the control rate), got {self.decision_hz!r}")
        if not math.isfinite(self.ball_progress):
            raise ValueError(f"ball_progress must be a finite weight, got {self.ball_progress!r}")
        if self.reward is not None and not callable(self.reward):
            raise ValueError(
                f"reward must be a callable StepOutcome -> float (matches.learn.rewards), got {self.reward!r}"
            )
        w, h = self.render_size
        if not (isinstance(w, int) and isinstance(h, int) and 16 <= w <= 4096 and 16 <= h <= 4096):
            raise ValueError(f"render_size must be (width, height) in pixels, got {self.render_size!r}")
        object.__setattr__(self, "home", _team(self.home, "home"))
        object.__setattr__(self, "away", _team(self.away, "away"))
        robots = self.robots
        if self.controlled is not None:
            names = (self.controlled,) if isinstance(self.controlled, str) else tuple(self.controlled)
            if not names:
                raise ValueError(
                    f"controlled names no robot: pass robot names such as ('home_2',) or None for all "
                    f"of {', '.join(robots)}"
                )
            for name in names:
                if name not in robots:
                    raise ValueError(f"unknown robot {name!r} in controlled: this match has {', '.join(robots)}")
            if len(set(names)) != len(names):
                raise ValueError(f"controlled names a robot twice: {names}")
            object.__setattr__(self, "controlled", names)
        for name in self.controlled_robots:
            team = self.team_file("home" if name.startswith("home_") else "away")
            if team.brain != "soccer":
                raise ValueError(
                    f"robot {name!r} is on a team with brain = {team.brain!r}: a controlled robot "
                    "needs the soccer brain's perception (use another robot or team file)"
                )

    @classmethod
    def from_kwargs(cls, defaults: dict[str, Any] | None = None, **options: Any) -> LearnOptions:
        """From keyword options; an unknown one is a ValueError listing the known ones."""
        known = [f.name for f in dataclasses.fields(cls)]
        for key in options:
            if key not in known:
                raise ValueError(f"unknown option {key!r}; options: {', '.join(known)}")
        return cls(**{**(defaults or {}), **options})

    def team_file(self, side: str) -> TeamFile:
        """The team file of ``side`` ("home"; anything else: "away"), as ``__post_init__`` loaded it."""
        team = self.home if side == "home" else self.away
        assert isinstance(team, TeamFile)  # __post_init__ loads a path and fills in None
        return team

    @property
    def robots(self) -> tuple[str, ...]:
        """Every robot of the match, home first."""
        return tuple(
            f"{side}_{n}"
            for side, team in (("home", self.team_file("home")), ("away", self.team_file("away")))
            for n in range(1, team.robots + 1)
        )

    @property
    def controlled_robots(self) -> tuple[str, ...]:
        return self.controlled if self.controlled is not None else self.robots

    def match_setup(self, seed: int) -> MatchSetup:
        """The match one episode plays (no outputs written: the environment is the output)."""
        return MatchSetup(
            seconds=float(self.seconds),
            seed=seed,
            perception=self.perception,
            rerun=False,
            home=self.team_file("home"),
            away=self.team_file("away"),
            ready_seconds=self.ready_seconds,
            set_seconds=self.set_seconds,
        )


def _team(team: str | TeamFile | None, side: str) -> TeamFile:
    if team is None:
        return TeamFile()
    if isinstance(team, TeamFile):
        return team
    if isinstance(team, str):
        return load_team_file(team)
    raise ValueError(f"{side} must be a team TOML path or a TeamFile, got {team!r}")
