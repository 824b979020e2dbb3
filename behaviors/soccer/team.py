"""The team level: which role this robot plays, and what it tells its teammates.

``Team`` is a decision behavior with one control state per role (plus ``Assign``, where it
starts).  Its transitions fire on "Assigned <Role>", computed by ``assignment.assign_roles`` from
this robot's own estimate and the teammates' messages, so every robot reaches the same answer.
Each role state requests two VAs: ``role`` (the role name) and ``message`` (the broadcast, which
carries the role claim the assignment's switching cost relies on).  A role change must hold for
``ROLE_HOLD`` seconds, so a one-tick glitch in a message does not switch roles; giving up the
Attacker role is immediate, so two claimants resolve within one message round.
"""

from __future__ import annotations

from typing import Any
from collections.abc import Mapping

from behaviors.engine.behavior import Behavior, ControlState, Policy, Transition
from behaviors.engine.conditions import Condition

from .assignment import Candidate, assign_roles
from .commands import TeamMessageOut
from .sensors import ROLES, SoccerSensors
from .targets import defend_pose
from .team_config import pick
from .world import ball_field, time_to_ball

ROLE_HOLD = 0.3


def candidates(s: SoccerSensors, p: Mapping[str, Any], my_role: str | None) -> list[Candidate]:
    """This robot plus every fresh, standing, unpenalized teammate."""
    out = [Candidate(s.me.number, (s.pose.x_field, s.pose.y_field), time_to_ball(s, p), my_role, is_me=True)]
    for m in s.team:
        if m.age_s > p["stale_s"] or m.fallen or m.penalized or m.number == s.me.number:
            continue
        out.append(Candidate(m.number, (m.pose_field[0], m.pose_field[1]), m.time_to_ball_s, m.role))
    return out


def assigned_roles(s: SoccerSensors, ctx: Any) -> dict[int, str]:
    """The team's assignment as this robot computes it, cached for the tick."""
    memo = ctx.memory.get("assignment")
    if memo is not None and memo[0] == s.now and memo[1] == ctx.state:
        return memo[2]
    p = ctx.params
    mine = ctx.state if ctx.state in ROLES else None
    spot = defend_pose(s, ctx)
    roles = assign_roles(candidates(s, p, mine), p, (spot[0], spot[1]), s.field.own_goal_field)
    ctx.memory["assignment"] = (s.now, ctx.state, roles)
    return roles


def my_assigned_role(s: SoccerSensors, ctx: Any) -> str:
    fixed = ctx.params["fixed_role"]
    if fixed:
        return fixed
    return assigned_roles(s, ctx).get(s.me.number, "Supporter")


def assigned(role: str) -> Condition:
    return Condition(f"Assigned {role}", lambda s, ctx: my_assigned_role(s, ctx) == role)


def team_message(s: SoccerSensors, ctx: Any, role: str | None) -> TeamMessageOut:
    """What this robot broadcasts: pose, ball, time to ball, role claim, fallen/penalized."""
    p = ctx.params
    b = ball_field(s, p) if s.ball.seen_recently else None
    return TeamMessageOut(
        name=s.me.name,
        number=s.me.number,
        pose_field=s.pose.pose_field,
        pose_confidence=s.pose.confidence,
        ball_field=b,
        ball_confidence=s.ball.confidence if b is not None else 0.0,
        time_to_ball_s=time_to_ball(s, p),
        role=role,
        fallen=s.motion.fallen,
        penalized=s.game.penalized,
    )


def _message_policy(role: str | None, priority: float) -> Policy:
    return Policy(lambda s, ctx: team_message(s, ctx, role), priority=priority)


def make_team(p: Mapping[str, Any], roles: Mapping[str, Any], hold: float = ROLE_HOLD) -> Behavior:
    """The Team behavior over the given role behaviors (a mapping role name -> Behavior)."""
    if p["fixed_role"] and p["fixed_role"] not in ROLES:
        raise ValueError(f"[roles] fixed_role {p['fixed_role']!r} is not one of {', '.join(ROLES)}")
    missing = [r for r in ROLES if r not in roles]
    if missing:
        raise ValueError(f"make_team: no behavior for roles {missing}")

    def to_roles(current: str | None) -> list[Transition]:
        # Giving the Attacker role up is immediate (a conflict must end fast); taking any role
        # must hold, so one glitchy message does not switch.
        h = 0.0 if current in (None, "Attacker") else hold
        return [Transition(r, assigned(r), hold=h) for r in ROLES if r != current]

    states = [
        ControlState("Assign", transitions=to_roles(None), doc="Not yet assigned (just activated): decide this tick")
    ]
    for r in ROLES:
        states.append(
            ControlState(
                r,
                activates=[roles[r]],
                policies={"role": r, "message": _message_policy(r, 1.0)},
                transitions=to_roles(r),
            )
        )
    return Behavior(
        "Team",
        states,
        initial="Assign",
        writes=("role", "message"),
        params=pick(p, "roles", "ball", "defender", "spacing"),
        doc="Assign roles from shared information; broadcast the claim",
    )
