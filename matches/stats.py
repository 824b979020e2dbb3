"""Per-robot match statistics: what result.json reports about each player.

Fed once per control tick by the runner from the robot's own outputs (role, active states, motion
state) and from the truth only where a statistic is about the truth (distance walked, ball touches).
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field

#: A -> B -> A within this many seconds counts as a flip-flop.
FLIP_FLOP_WINDOW_S = 1.0


@dataclass
class _BehaviorTrack:
    state: str | None = None
    previous: str | None = None
    entered_at: float = 0.0
    left_previous_at: float = -math.inf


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
    _tracks: dict[str, _BehaviorTrack] = field(default_factory=dict)
    _touching: bool = False

    def on_tick(self, t: float, dt: float, xy: tuple[float, float], role: str | None,
                states: dict[str, str], touching_ball: bool, kick_started: bool) -> None:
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
            track = self._tracks.setdefault(behavior, _BehaviorTrack(state=state, entered_at=t))
            if track.state != state:
                self.transitions[behavior] += 1
                if state == track.previous and t - track.left_previous_at <= FLIP_FLOP_WINDOW_S:
                    self.flip_flops[behavior] += 1
                track.previous, track.left_previous_at = track.state, t
                track.state, track.entered_at = state, t
        if touching_ball and not self._touching:
            self.ball_touches += 1
        self._touching = touching_ball
        if kick_started:
            self.kicks += 1

    def as_dict(self, minutes: float) -> dict:
        per_min = (lambda n: round(n / minutes, 3)) if minutes > 0 else (lambda n: 0.0)
        return {
            "team": self.team,
            "falls": self.falls,
            "distance_walked_m": round(self.distance_walked_m, 3),
            "kicks": self.kicks,
            "ball_touches": self.ball_touches,
            "robot_contacts": self.robot_contacts,
            "role_changes": self.role_changes,
            "role_changes_per_minute": per_min(self.role_changes),
            "time_per_role_s": {k: round(v, 2) for k, v in sorted(self.time_per_role.items())},
            "time_per_state_s": {k: round(v, 2) for k, v in sorted(self.time_per_state.items())},
            "state_transitions": dict(sorted(self.transitions.items())),
            "flip_flops": dict(sorted(self.flip_flops.items())),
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
