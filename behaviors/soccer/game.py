"""The root behavior: follow the game controller (INITIAL, READY, SET, PLAYING, FINISHED).

* INITIAL / FINISHED: stand.   READY: walk to the kick-off formation.   SET: stand, watch the ball.
* PLAYING: the Team behavior (role assignment, then the role).
* Penalized (any phase): wait standing.   Fallen while playing: request nothing; the motion layer
  gets up, and the message tells teammates so they take over the role.

Two policies are *common* (paper §5.1, behavior commonalities): defined here once, they are the
default for the whole subtree and are overridden whenever a behavior below requests that VA:
the head sweep (``skills.head_scan``: whenever nobody tracks the ball, the head searches) and the
team message without a role (the Team behavior sends one with its role).
"""

from __future__ import annotations

from typing import Any
from collections.abc import Mapping

from behaviors.engine.behavior import Behavior, ControlState, Policy, Transition
from behaviors.engine.conditions import Condition

from . import skills as sk
from .targets import formation_pose
from .team import team_message
from .team_config import pick

PHASE_STATES = {"INITIAL": "Initial", "READY": "Ready", "SET": "Set", "PLAYING": "Playing", "FINISHED": "Finished"}

penalized = Condition("Penalized", lambda s, ctx: s.game.penalized)
fallen = Condition("Fallen", lambda s, ctx: s.motion.fallen)


def in_phase(phase: str) -> Condition:
    return Condition(phase, lambda s, ctx: s.game.phase == phase)


def make_game(p: Mapping[str, Any], team: Behavior, track_ball: Behavior) -> Behavior:
    """The game-state root above ``team``; ``track_ball`` is reused (one definition) in SET."""
    scan = Policy(sk.head_scan, priority=sk.HEAD_SCAN_PRIORITY)  # the common head policy
    message = Policy(lambda s, ctx: team_message(s, ctx, None), priority=0.0)
    stand = sk.make_stand(name="Stand")
    wait = sk.make_stand(name="Wait")
    formation = sk.make_walk_to_pose(p, "WalkToFormation", formation_pose, "formation")

    def to_phase(current: str, can_fall: bool) -> list:
        out = []
        if current != "Penalized":
            out.append(Transition("Penalized", penalized))
        if can_fall:
            out.append(Transition("Fallen", fallen))
        for phase, state in PHASE_STATES.items():
            if state == current:
                continue
            cond = in_phase(phase) & ~penalized
            if state in ("Initial", "Ready", "Set", "Playing"):
                cond = cond & ~fallen
            out.append(Transition(state, cond, name=f"{phase}"))
        return out

    states = [
        ControlState(
            "Initial", activates=[stand], policies={"message": message}, transitions=to_phase("Initial", True)
        ),
        ControlState(
            "Ready",
            activates=[formation],
            policies={"head": scan, "message": message},
            transitions=to_phase("Ready", True),
        ),
        ControlState(
            "Set",
            activates=[stand, track_ball],
            policies={"head": scan, "message": message},
            transitions=to_phase("Set", True),
        ),
        ControlState(
            "Playing",
            activates=[team],
            policies={"head": scan, "message": message},
            transitions=to_phase("Playing", True),
        ),
        ControlState(
            "Penalized", activates=[wait], policies={"message": message}, transitions=to_phase("Penalized", False)
        ),
        ControlState(
            "Fallen",
            policies={"message": message},
            transitions=[Transition("Penalized", penalized)]
            + [Transition(st, in_phase(ph) & ~fallen, name=f"Got Up ({ph})") for ph, st in PHASE_STATES.items()],
        ),
        ControlState(
            "Finished", activates=[stand], policies={"message": message}, transitions=to_phase("Finished", False)
        ),
    ]
    return Behavior(
        "Game",
        states,
        initial="Initial",
        writes=("head", "message"),
        params=pick(p, "head", "ball", "roles"),
        doc="Follow the game controller; common head sweep and message",
    )
