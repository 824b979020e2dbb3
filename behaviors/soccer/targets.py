"""Field poses the positioning roles walk to, as functions of the sensors (field frame, +x attacks).

Each ``*_pose(s, ctx)`` returns (x, y, yaw) or None; ``ctx.params`` holds the team parameters.
Every pose faces the ball when the ball is known.
"""
from __future__ import annotations

import math
from typing import Any, Optional, Tuple

from .geometry import clamp
from .sensors import SoccerSensors
from .world import ball_field

Pose2 = Tuple[float, float, float]


def _facing(s: SoccerSensors, x: float, y: float, ball) -> Pose2:
    yaw = math.atan2(ball[1] - y, ball[0] - x) if ball is not None else 0.0
    return (x, y, yaw)


def _inside(s: SoccerSensors, x: float, y: float, margin: float = 0.3) -> Tuple[float, float]:
    f = s.field
    return (clamp(x, -f.half_length + margin, f.half_length - margin),
            clamp(y, -f.half_width + margin, f.half_width - margin))


def formation_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """READY: the kick-off position for this player number (ours / theirs kick-off)."""
    p = ctx.params
    table = p["ours"] if s.game.kicking_team_is_us else p["theirs"]
    i = clamp(s.me.number - 1, 0, len(table) - 1)
    x, y = table[int(i)]
    return (x, y, 0.0)


def support_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """Behind and beside the ball, toward the middle of the field, ready for a rebound."""
    p = ctx.params
    b = ball_field(s, p)
    if b is None:
        return (-1.0, 0.0, 0.0)
    side = -1.0 if b[1] > 0 else 1.0
    x, y = _inside(s, b[0] - p["offset_back"], b[1] + side * p["offset_side"])
    return _facing(s, x, y, b)


def defend_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """On the own-goal->ball line, ``distance_from_goal`` out (half way if the ball is nearer)."""
    p = ctx.params
    gx, gy = s.field.own_goal_field
    b = ball_field(s, p)
    if b is None:
        return (gx + p["distance_from_goal"], 0.0, 0.0)
    dx, dy = b[0] - gx, b[1] - gy
    L = math.hypot(dx, dy)
    r = min(p["distance_from_goal"], 0.5 * L) if L > 1e-6 else 0.0
    x = gx + (dx / L * r if L > 1e-6 else r)
    y = gy + (dy / L * r if L > 1e-6 else 0.0)
    x, y = _inside(s, min(x, p["max_x"]), y)
    return _facing(s, x, y, b)


def guard_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """Goalie: in front of the goal line, shifted toward the ball's side (between ball and goal)."""
    p = ctx.params
    f = s.field
    gx = -f.half_length
    b = ball_field(s, p)
    if b is None:
        return (gx + p["guard_offset"], 0.0, 0.0)
    x = gx + p["guard_offset"]
    # Slide along the goal mouth in proportion to the ball's side: covers the near post early.
    y = clamp(b[1] * f.goal_half_width / f.half_width * 1.2, -(f.goal_half_width - 0.25), f.goal_half_width - 0.25)
    return _facing(s, x, y, b)


def block_pose(s: SoccerSensors, ctx: Any) -> Optional[Pose2]:
    """Goalie: where the rolling ball will cross the guard line (None if it is not coming)."""
    p = ctx.params
    f = s.field
    b = ball_field(s, p)
    vx, vy = s.ball.velocity_field
    if b is None or vx >= -1e-3:
        return None
    x = -f.half_length + p["guard_offset"]
    y = b[1] + vy * (x - b[0]) / vx
    y = clamp(y, -(f.goal_half_width - 0.15), f.goal_half_width - 0.15)
    return (x, y, 0.0)
