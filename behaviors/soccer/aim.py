"""The shot direction a robot commits to while it lines up and kicks.

``skills.shot_direction`` is recomputed every tick from the robots seen *now*. Two things make that
a moving target: the head follows the ball, so a robot that blocks the shot drops out of view (and
after a while out of the obstacle memory) as the attacker turns to line up a pass past it; and
noise in the blocker's position flips the pass between its left and its right. LineUp then chases
a direction that changes under it, and the kick vote picks another kick than the one lined up.

``ShotAim`` keeps one decision per robot: once the shot at the goal was blocked, the pass past the
blocker (an angle relative to the goal's direction, so it survives the robot's turning) stays the
aim while it is free of the robots seen now, for up to ``aim_memory_s`` after a blocker was last
seen. LineUp, the Attacker's transitions and the kick vote all ask the same object, once per tick,
so they agree. A decision unused for ``aim_memory_s`` (the robot went back to approaching) lapses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from collections.abc import Mapping

from .geometry import Vec2, bearing
from .sensors import SoccerSensors
from .world import escape_aim_robot, goal_target_robot, open_aim_robot, own_line_clearance, shot_blocked

#: s: how long a pass decision outlives the last sight of the robot that blocked the shot.
AIM_MEMORY_S = 4.0
#: m: how far out the committed pass direction is checked for robots in the way.
PASS_CHECK_M = 1.5


@dataclass
class _Decision:
    offset: float  # rad, pass direction minus the goal's direction (from the ball)
    blocked_seen: float  # when the shot at the goal was last seen blocked
    used: float  # when the decision was last asked for


@dataclass(frozen=True)
class Aim:
    """One tick's answer: the wanted ball direction (robot frame, rad) and what it is.

    ``kind``: "goal" (a free shot at the goal, or the goal unknown: straight ahead), "pass" (the
    goal is blocked: past the blocker), "blocked" (nothing is free: at the goal centre anyway).
    """

    direction: float
    kind: str = "goal"

    @property
    def free(self) -> bool:
        return self.kind != "blocked"


def fresh_aim(s: SoccerSensors, ball: Vec2, corridor: float, reach: float) -> Aim:
    """The aim from the robots seen now: a free aim point in the goal, else the free direction
    nearest the goal's (past the robot that blocks the shot), else the goal centre; no goal: ahead."""
    goal = goal_target_robot(s)
    if goal is None:
        return Aim(0.0)
    point = open_aim_robot(s, ball, corridor, reach)
    if point is not None:
        return Aim(bearing((point[0] - ball[0], point[1] - ball[1])))
    point = escape_aim_robot(s, ball, corridor, reach)
    if point is not None:
        return Aim(bearing((point[0] - ball[0], point[1] - ball[1])), "pass")
    return Aim(bearing((goal[0] - ball[0], goal[1] - ball[1])), "blocked")


class ShotAim:
    """Per-robot shot direction with a committed pass past a blocker (see the module docstring)."""

    def __init__(self, p: Mapping[str, float], memory_s: float = AIM_MEMORY_S) -> None:
        self.corridor, self.reach = p["shot_corridor"], p["shot_check_range"]
        self.own_line = {k: p[k] for k in ("own_line_m", "own_line_side_m", "own_line_out_deg")}
        self.memory_s = memory_s
        self._decisions: dict[str, _Decision] = {}
        self._tick: dict[str, tuple[float, Vec2, Aim]] = {}

    def __repr__(self) -> str:
        return f"ShotAim(memory_s={self.memory_s})"

    def __call__(self, s: SoccerSensors, ball: Vec2) -> Aim:
        key = s.me.name
        memo = self._tick.get(key)
        if memo is not None and memo[0] == s.now and memo[1] == ball:
            return memo[2]
        aim = self._decide(s, ball, key)
        self._tick[key] = (s.now, ball, aim)
        return aim

    def _decide(self, s: SoccerSensors, ball: Vec2, key: str) -> Aim:
        out = own_line_clearance(s, self.own_line, ball)
        if out is not None:  # a ball on our own goal line: out along it, whatever else is about
            self._decisions.pop(key, None)
            return Aim(out)
        fresh = fresh_aim(s, ball, self.corridor, self.reach)
        goal = goal_target_robot(s)
        now = s.now
        kept = self._decisions.get(key)
        if goal is None or (
            kept is not None and (now - kept.used > self.memory_s or now - kept.blocked_seen > self.memory_s)
        ):
            kept = None
        if kept is not None:
            assert goal is not None  # no goal: kept was dropped above
            a = bearing((goal[0] - ball[0], goal[1] - ball[1])) + kept.offset
            far = (ball[0] + PASS_CHECK_M * math.cos(a), ball[1] + PASS_CHECK_M * math.sin(a))
            if not shot_blocked(s, ball, far, self.corridor, PASS_CHECK_M):
                kept.used = now
                if fresh.kind != "goal":
                    kept.blocked_seen = now
                return Aim(a, "pass")
        self._decisions.pop(key, None)
        if fresh.kind == "pass":
            assert goal is not None  # fresh_aim passes only at a goal it sees (the same one)
            base = bearing((goal[0] - ball[0], goal[1] - ball[1]))
            self._decisions[key] = _Decision(math.remainder(fresh.direction - base, math.tau), now, now)
        return fresh


def aim_of(params: Mapping[str, object]) -> ShotAim | None:
    """The ShotAim a behavior's parameters carry (None: decide afresh every tick)."""
    aim = params.get("aim")
    return aim if isinstance(aim, ShotAim) else None
