"""The referee / game controller (KidSize rules) and the game state it broadcasts."""

from .game_state import GamePhase, GameStateView, SetPlay
from .referee import (
    FALLEN_PENALTY_REASON,
    EndsChanged,
    FallCounted,
    Goal,
    Penalty,
    PhaseChange,
    PlaceBall,
    Referee,
    RefereeConfig,
    RefereeOutput,
    PlaceRobot,
    Restart,
    RobotTruth,
)

__all__ = [
    "FALLEN_PENALTY_REASON",
    "EndsChanged",
    "GamePhase",
    "GameStateView",
    "SetPlay",
    "FallCounted",
    "Goal",
    "Penalty",
    "PhaseChange",
    "PlaceBall",
    "PlaceRobot",
    "Referee",
    "RefereeConfig",
    "RefereeOutput",
    "Restart",
    "RobotTruth",
]
