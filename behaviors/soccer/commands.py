"""What a soccer robot's behaviors output: one command per virtual actuator (VA) per tick.

VAs (configured in ``behaviors.soccer.actuators``; each has its own fusion, paper §3.3):

* ``gait``    (vx m/s, vy m/s, wz rad/s), robot frame.  **Superposition**: walk-to-ball plus
  avoid-obstacle sum into a detour; clipped to the gait limits.
* ``head``    ``HeadTarget(yaw, pitch)`` radians (pitch positive looks down).  **Priority**:
  tracking the ball outranks the common search sweep defined higher in the tree.
* ``kick``    a kick name from ``SoccerSensors.kicks`` or None.  **Voting**: behaviors vote for kick
  types; the winner goes to the motion layer.
* ``message`` ``TeamMessageOut`` the robot broadcasts to teammates.  **Priority**.
* ``role``    the role this robot plays this tick (one of ``sensors.ROLES``) or None.  **Priority**;
  written by the team layer and copied into the message.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

from .sensors import Pose2, Vec2


class HeadTarget(NamedTuple):
    """Head joint targets (rad): pan left positive, tilt positive looks down."""

    yaw: float = 0.0
    pitch: float = 0.3


@dataclass(frozen=True)
class TeamMessageOut:
    """The payload a robot broadcasts; the runner turns received ones into ``TeammateInfo``."""

    name: str
    number: int
    pose_field: Pose2
    pose_confidence: float
    ball_field: Vec2 | None
    ball_confidence: float
    time_to_ball_s: float | None
    role: str | None
    fallen: bool
    penalized: bool


@dataclass(frozen=True)
class SoccerCommands:
    """One robot's fused commands for one tick, plus the engine's TickResult for introspection."""

    gait: tuple[float, float, float]
    head: HeadTarget
    kick: str | None
    message: TeamMessageOut | None
    role: str | None
    result: Any = None  # behaviors.TickResult (path, transitions, fusion traces)

    @property
    def path(self) -> tuple[str, ...]:
        """Names of the active behaviors (pre-order), handy for logs and tests."""
        return tuple(r.behavior for r in self.result.path) if self.result is not None else ()
