"""What the referee tells the robots: the game-controller state as plain, immutable data.

Mirrors the fields of the RoboCup GameController (HL_RoboCupGameControlData.h) that behaviors need.
This is what reaches each robot as a virtual sensor; robots never see the referee's internals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum


class GamePhase(str, Enum):
    INITIAL = "INITIAL"
    READY = "READY"
    SET = "SET"
    PLAYING = "PLAYING"
    #: The break between the halves. The GameController has no such state (robots get INITIAL of
    #: the next half meanwhile, see matches/robot/perceiver.py); the referee names it for results.
    HALF_TIME = "HALF_TIME"
    FINISHED = "FINISHED"


class SetPlay(str, Enum):
    """Secondary state: which restart is being taken, if any."""

    NONE = "NONE"
    KICK_OFF = "KICK_OFF"
    THROW_IN = "THROW_IN"
    CORNER_KICK = "CORNER_KICK"
    GOAL_KICK = "GOAL_KICK"
    DROPPED_BALL = "DROPPED_BALL"


@dataclass(frozen=True)
class GameStateView:
    """The referee's broadcast, as a robot receives it."""

    phase: GamePhase
    set_play: SetPlay
    kicking_team: str | None  # team taking the kick-off or set play; None for a dropped ball
    score: tuple[tuple[str, int], ...]  # ((team, goals), ...) in team order
    half: int
    seconds_remaining: float  # in the half
    secondary_seconds_remaining: float  # of READY, SET, or the set play's protection time
    ball_in_play: bool
    penalized: tuple[tuple[str, float], ...] = field(default_factory=tuple)  # (robot, seconds left)

    def score_of(self, team: str) -> int:
        return dict(self.score).get(team, 0)

    def is_penalized(self, robot: str) -> bool:
        return any(name == robot for name, _ in self.penalized)
