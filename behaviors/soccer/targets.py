"""Field poses the positioning roles walk to, as functions of the sensors (field frame, +x attacks).

Each ``*_pose(s, ctx)`` returns (x, y, yaw) or None; ``ctx.params`` holds the team parameters.
Every pose faces the ball when the ball is known.
"""

from __future__ import annotations

import math
from typing import Any

from .geometry import Vec2, clamp, closest_on_segment
from .sensors import SoccerSensors
from .world import ball_field, fresh_teammates

Pose2 = tuple[float, float, float]


def _facing(s: SoccerSensors, x: float, y: float, ball) -> Pose2:
    yaw = math.atan2(ball[1] - y, ball[0] - x) if ball is not None else 0.0
    return (x, y, yaw)


def _inside(s: SoccerSensors, x: float, y: float, margin: float = 0.3) -> tuple[float, float]:
    f = s.field
    return (
        clamp(x, -f.half_length + margin, f.half_length - margin),
        clamp(y, -f.half_width + margin, f.half_width - margin),
    )


def formation_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """READY: the kick-off position for this player number (ours / theirs kick-off)."""
    p = ctx.params
    table = p["ours"] if s.game.kicking_team_is_us else p["theirs"]
    i = clamp(s.me.number - 1, 0, len(table) - 1)
    x, y = table[int(i)]
    return (x, y, 0.0)


def _at_least(x: float, y: float, c: Vec2, r: float, away: Vec2) -> Vec2:
    """(x, y) pushed straight out from ``c`` to distance ``r`` (unchanged if it is that far);
    ``away``: the direction to push in when (x, y) is ``c`` itself."""
    dx, dy = x - c[0], y - c[1]
    d = math.hypot(dx, dy)
    if d >= r:
        return (x, y)
    if d < 1e-6:
        (dx, dy), d = away, 1.0
    return (c[0] + dx / d * r, c[1] + dy / d * r)


def away_from_segment(x: float, y: float, a: Vec2, b: Vec2, clearance: float, prefer: float) -> Vec2:
    """(x, y) moved straight out from the segment a-b until it is ``clearance`` from it (unchanged
    if it is).

    ``prefer``: +1 or -1, the side of a->b to move to when the point lies on the line itself.
    """
    dx, dy = b[0] - a[0], b[1] - a[1]
    L2 = dx * dx + dy * dy
    if L2 < 1e-9:
        return (x, y)
    cx, cy = closest_on_segment((x, y), a, b)
    ox, oy = x - cx, y - cy
    d = math.hypot(ox, oy)
    if d >= clearance:
        return (x, y)
    if d < 1e-6:
        L = math.sqrt(L2)
        ox, oy, d = prefer * -dy / L, prefer * dx / L, 1.0
    return (cx + ox / d * clearance, cy + oy / d * clearance)


def keep_clear(s: SoccerSensors, ctx: Any, x: float, y: float, ball: Vec2 | None) -> Vec2:
    """A position for a robot that is not the Attacker: out of the lane from the Attacker to the
    ball, ``ball_clearance`` from the ball and ``teammate_spacing`` from every teammate.

    KidSize teams keep one robot at the ball and the others apart; two teammates converging on
    one spot (or on the ball) is what piles them up.
    """
    p = ctx.params
    mates = fresh_teammates(s, p["stale_s"])
    side = 1.0 if s.pose.y_field >= y else -1.0
    if ball is not None:
        for m in mates:
            if m.role == "Attacker":
                x, y = away_from_segment(x, y, m.pose_field[:2], ball, p["lane_clearance"], side)
        x, y = _at_least(x, y, ball, p["ball_clearance"], (-1.0, 0.0))
    for m in mates:
        x, y = _at_least(x, y, m.pose_field[:2], p["teammate_spacing"], (0.0, side))
    return _inside(s, x, y)


def support_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """Behind the ball and to the middle of the field, ready for a rebound, clear of the Attacker."""
    p = ctx.params
    b = ball_field(s, p)
    if b is None:
        return (-1.0, 0.0, 0.0)
    if abs(b[1]) > 0.5:
        side = -1.0 if b[1] > 0 else 1.0  # toward the middle
    else:
        side = 1.0 if s.pose.y_field >= b[1] else -1.0  # stay on the side it is on: never cross the ball
    x = min(b[0] - p["offset_back"], p["max_x_support"])
    x, y = keep_clear(s, ctx, x, b[1] + side * p["offset_side"], b)
    return _facing(s, x, y, b)


def defend_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """On the own-goal->ball line, ``distance_from_goal`` out (nearer the goal if the ball is), but
    outside the goal area and clear of the Attacker, the ball and the other teammates."""
    p = ctx.params
    gx, gy = s.field.own_goal_field
    b = ball_field(s, p)
    if b is None:
        return (gx + p["distance_from_goal"], 0.0, 0.0)
    dx, dy = b[0] - gx, b[1] - gy
    L = math.hypot(dx, dy)
    r = clamp(
        min(p["distance_from_goal"], L - p["ball_clearance"]), p["min_distance_from_goal"], p["distance_from_goal"]
    )
    ux, uy = (dx / L, dy / L) if L > 1e-6 else (1.0, 0.0)
    x, y = gx + ux * r, gy + uy * r
    x, y = keep_clear(s, ctx, min(x, p["max_x"]), y, b)
    return _facing(s, x, y, b)


def give_way_pose(s: SoccerSensors, ctx: Any) -> Pose2:
    """The opponents' set play: ``set_play_distance`` from the ball (the rules ask 0.75 m), moving
    straight out from it; a robot already that far stays where it is, facing the ball."""
    p = ctx.params
    b = ball_field(s, p)
    x, y = s.pose.x_field, s.pose.y_field
    if b is None:
        return (x, y, s.pose.yaw_field)
    if math.hypot(x - b[0], y - b[1]) < p["set_play_distance"]:  # on the ball: back off toward the own goal
        x, y = _inside(s, *_at_least(x, y, b, p["set_play_distance"], (-1.0, 0.0)))
    return _facing(s, x, y, b)


def mark_pose(s: SoccerSensors, ctx: Any) -> Pose2 | None:
    """An opponent plays the ball: ``mark_distance`` from it on the line to the own goal, facing
    it: in the way of its shot, clear of its feet, and first at the ball once it is kicked."""
    p = ctx.params
    b = ball_field(s, p)
    if b is None:
        return None
    gx, gy = s.field.own_goal_field
    dx, dy = gx - b[0], gy - b[1]
    L = math.hypot(dx, dy)
    ux, uy = (dx / L, dy / L) if L > 1e-6 else (-1.0, 0.0)
    x, y = _inside(s, b[0] + ux * p["mark_distance"], b[1] + uy * p["mark_distance"])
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


def block_pose(s: SoccerSensors, ctx: Any) -> Pose2 | None:
    """Goalie: where the rolling ball will cross the guard line (None if it is not coming, or
    would stop before it: a far ball's velocity estimate is mostly range noise)."""
    p = ctx.params
    f = s.field
    b = ball_field(s, p)
    vx, vy = s.ball.velocity_field
    if b is None or vx >= -1e-3:
        return None
    x = -f.half_length + p["guard_offset"]
    roll = (vx * vx + vy * vy) / (2.0 * p["ball_deceleration"])  # how far it rolls before it stops
    if (b[0] - x) * math.hypot(vx, vy) / -vx > roll + p["block_reach_margin"]:
        return None
    y = b[1] + vy * (x - b[0]) / vx
    y = clamp(y, -(f.goal_half_width - 0.15), f.goal_half_width - 0.15)
    return (x, y, 0.0)
