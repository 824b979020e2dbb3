"""Rewards: functions of what one step did for one agent's team, swappable per environment.

    parallel_env(reward=my_reward)               # my_reward(outcome: StepOutcome) -> float
    parallel_env(ball_progress=0.1)              # sparse goals plus 0.1 per metre of ball progress

Rewards may read simulator truth (the ball's true position): they judge the play, they are not
something a robot observes.
"""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Callable


@dataclass(frozen=True)
class StepOutcome:
    """One decision step, seen from one controlled robot's team."""

    agent: str
    team: str
    attack_sign: float  # +1: the team attacks +x (world frame)
    goals_for: int
    goals_against: int
    ball_before: tuple[float, float]  # world frame, m (truth)
    ball_after: tuple[float, float]
    ball_placed: bool  # the referee moved the ball (restart, kick-off) during the step
    touches: int  # this robot's new ball touches during the step
    dt: float  # simulated seconds the step lasted

    @property
    def ball_progress_m(self) -> float:
        """How far the ball moved toward the opponent goal (0 when the referee moved it)."""
        if self.ball_placed:
            return 0.0
        return self.attack_sign * (self.ball_after[0] - self.ball_before[0])


Reward = Callable[[StepOutcome], float]


def sparse_goals(outcome: StepOutcome) -> float:
    """+1 per goal for the robot's team, -1 per goal against it."""
    return float(outcome.goals_for - outcome.goals_against)


@dataclass(frozen=True)
class WithBallProgress:
    """`base` plus `weight` per metre the ball moved toward the opponent goal."""

    weight: float
    base: Reward = sparse_goals

    def __call__(self, outcome: StepOutcome) -> float:
        return self.base(outcome) + self.weight * outcome.ball_progress_m


def make_reward(reward: Reward | None, ball_progress: float) -> Reward:
    """The environment's reward from its options."""
    base = reward if reward is not None else sparse_goals
    return WithBallProgress(ball_progress, base) if ball_progress else base
