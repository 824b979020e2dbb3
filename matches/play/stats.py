"""Per-robot match statistics: what result.json reports about each player.

Fed once per control tick by the runner from the robot's own outputs (role, active states, motion
state) and from the truth only where a statistic is about the truth (distance walked, ball touches).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

#: A -> B -> A within this many seconds counts as a flip-flop.
FLIP_FLOP_WINDOW_S = 1.0


def per_minute(count: float, minutes: float) -> float:
    """A count as a rate per simulated minute (0 for a match of no time)."""
    return round(count / minutes, 3) if minutes > 0 else 0.0


@dataclass
class _LastTransition:
    source: str
    target: str
    t: float


@dataclass
class RobotStats:
    robot: str
    team: str
    falls: int = 0
    distance_walked_m: float = 0.0
    kicks: int = 0
    ball_touches: int = 0
    robot_contacts: int = 0  # contact onsets with other robots
    faults: list[str] = field(default_factory=list)
    removed: bool = False
    role_changes: int = 0
    time_per_role: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    time_per_state: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    transitions: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    flip_flops: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    _last_xy: tuple[float, float] | None = None
    _role: str | None = None
    _last_fired: dict[str, _LastTransition] = field(default_factory=dict)
    _touching: bool = False
    behavior_ticks: int = 0
    behavior_cpu_s: float = 0.0
    active_behaviors_sum: int = 0
    total_behaviors: int = 0

    def on_behavior_tick(self, t: float, cpu_s: float, active: int, total: int, fired: Any = ()) -> None:
        """One brain tick: its CPU time, the behaviors it ran, the hierarchy's size, and the
        transitions its behaviors fired (records with behavior, source, target).

        Only fired transitions count as state changes: a behavior (re)started in its initial
        state by its parent, or by the flat engine, did not switch state itself.
        """
        self.behavior_ticks += 1
        self.behavior_cpu_s += cpu_s
        self.active_behaviors_sum += active
        self.total_behaviors = total
        for tr in fired:
            self.transitions[tr.behavior] += 1
            last = self._last_fired.get(tr.behavior)
            if (
                last is not None
                and last.source == tr.target
                and last.target == tr.source
                and t - last.t <= FLIP_FLOP_WINDOW_S
            ):
                self.flip_flops[tr.behavior] += 1
            self._last_fired[tr.behavior] = _LastTransition(tr.source, tr.target, t)

    def on_tick(
        self,
        t: float,
        dt: float,
        xy: tuple[float, float],
        role: str | None,
        states: dict[str, str],
        touching_ball: bool,
        kick_started: bool,
    ) -> None:
        """`states` maps each active behavior to its control state this tick."""
        if self._last_xy is not None:
            step = math.hypot(xy[0] - self._last_xy[0], xy[1] - self._last_xy[1])
            if step < 0.05:  # a teleport by the referee is not walking
                self.distance_walked_m += step
        self._last_xy = xy
        if role is not None:
            if self._role is not None and role != self._role:
                self.role_changes += 1
            self._role = role
            self.time_per_role[role] += dt
        for behavior, state in states.items():
            self.time_per_state[f"{behavior}.{state}"] += dt
        if touching_ball and not self._touching:
            self.ball_touches += 1
        self._touching = touching_ball
        if kick_started:
            self.kicks += 1

    def as_dict(self, minutes: float) -> dict:
        return {
            "team": self.team,
            "falls": self.falls,
            "distance_walked_m": round(self.distance_walked_m, 3),
            "kicks": self.kicks,
            "ball_touches": self.ball_touches,
            "robot_contacts": self.robot_contacts,
            "role_changes": self.role_changes,
            "role_changes_per_minute": per_minute(self.role_changes, minutes),
            "time_per_role_s": {k: round(v, 2) for k, v in sorted(self.time_per_role.items())},
            "time_per_state_s": {k: round(v, 2) for k, v in sorted(self.time_per_state.items())},
            "state_transitions": dict(sorted(self.transitions.items())),
            "flip_flops": dict(sorted(self.flip_flops.items())),
            "flip_flops_per_minute": per_minute(sum(self.flip_flops.values()), minutes),
            "behavior_ticks": self.behavior_ticks,
            "behavior_cpu_ms_per_tick": round(1000.0 * self.behavior_cpu_s / self.behavior_ticks, 4)
            if self.behavior_ticks
            else None,
            "active_behaviors_per_tick": round(self.active_behaviors_sum / self.behavior_ticks, 3)
            if self.behavior_ticks
            else None,
            "total_behaviors": self.total_behaviors,
            "faults": list(self.faults),
            "removed": self.removed,
        }


@dataclass
class TeamRoleMonitor:
    """Tracks the longest stretch during which a team had two or more attackers."""

    team: str
    longest_double_attacker_s: float = 0.0
    _since: float | None = None

    def on_tick(self, t: float, roles: list[str]) -> None:
        if sum(1 for r in roles if r == "Attacker") >= 2:
            if self._since is None:
                self._since = t
            self.longest_double_attacker_s = max(self.longest_double_attacker_s, t - self._since)
        else:
            self._since = None


@dataclass
class TeamContacts:
    """Contact onsets between robots that involve one team (a pair of teammates counts once)."""

    teammates: int = 0
    opponents: int = 0


def team_summary(robots: list[RobotStats], contacts: TeamContacts, minutes: float) -> dict:
    """One team's totals and per-robot means for result.json (what the ablation compares)."""
    ticks = sum(r.behavior_ticks for r in robots)
    return {
        "falls": sum(r.falls for r in robots),
        "robot_contacts": contacts.teammates + contacts.opponents,
        "robot_contacts_teammates": contacts.teammates,
        "robot_contacts_opponents": contacts.opponents,
        "flip_flops_per_minute": per_minute(sum(sum(r.flip_flops.values()) for r in robots), minutes),
        "role_changes_per_minute": per_minute(sum(r.role_changes for r in robots), minutes),
        # means over every tick of every robot of the team: per robot per tick
        "behavior_cpu_ms_per_tick": round(1000.0 * sum(r.behavior_cpu_s for r in robots) / ticks, 4) if ticks else None,
        "active_behaviors_per_tick": round(sum(r.active_behaviors_sum for r in robots) / ticks, 3) if ticks else None,
        "total_behaviors": max((r.total_behaviors for r in robots), default=0),
    }
