"""A way to a field pose that keeps out of the Attacker's way (field frame, +x attacks).

``keep_clear`` (targets.py) puts the Supporter's and the Defender's poses out of the lane from the
Attacker to the ball, but the straight walk there may cross it. Two matches with the robots' own
sensors (session 23) showed both ways: a Defender that got up next to the ball walked to its pose
behind the Attacker straight through the Attacker coming in, and one coming back from midfield to
a ball near its own goal walked into the Attacker lining up there and stood between it and the
ball. Each time the two stood 0.2 m apart for seconds and fell.

The Attacker's *lane* is the capsule around the segment Attacker -> ball, ``lane_clearance`` wide.
A walk whose straight path would enter it (or go deeper into it) heads instead along the smallest
turn of the direct heading whose next stretch stays out (a tangent-bug step, taken afresh every
tick, so the robot curves round the capsule); a robot inside the lane first steps out of it.
"""

from __future__ import annotations

import math
from typing import Any

from .geometry import Vec2, distance_to_segment
from .sensors import SoccerSensors
from .targets import away_from_segment
from .world import ball_field, fresh_teammates

#: m: how far ahead the heading is checked (and where the waypoint is put along it).
LOOK_AHEAD_M = 1.2
#: rad: heading candidates either side of the direct one, in this step, up to DETOUR_MAX_RAD.
DETOUR_STEP_RAD = math.radians(10.0)
DETOUR_MAX_RAD = math.radians(130.0)
#: m between checked points along a heading.
CHECK_STEP_M = 0.1


def _stays_out(me: Vec2, heading: float, length: float, a: Vec2, b: Vec2, clearance: float) -> bool:
    c, s = math.cos(heading), math.sin(heading)
    n = max(1, int(length / CHECK_STEP_M))
    return all(
        distance_to_segment((me[0] + c * length * i / n, me[1] + s * length * i / n), a, b) >= clearance
        for i in range(1, n + 1)
    )


def around_lane(me: Vec2, target: Vec2, attacker: Vec2, ball: Vec2, clearance: float) -> Vec2:
    """Where to walk next on the way from ``me`` to ``target`` without entering the capsule of
    radius ``clearance`` around the segment attacker -> ball: ``target`` itself when the straight
    way is clear (or when the target lies in the capsule: keep_clear's business, not the path's),
    else a point ``LOOK_AHEAD_M`` ahead on the least-turned clear heading."""
    if distance_to_segment(target, attacker, ball) < clearance:
        return target
    d = math.hypot(target[0] - me[0], target[1] - me[1])
    if d < 1e-6:
        return target
    here = distance_to_segment(me, attacker, ball)
    direct = math.atan2(target[1] - me[1], target[0] - me[0])
    if here < clearance:
        # Inside the lane: no point of the way may be deeper in than here; step out if it would be.
        if _stays_out(me, direct, min(d, LOOK_AHEAD_M), attacker, ball, here - 1e-6):
            return target
        return away_from_segment(*me, attacker, ball, clearance + 0.1, prefer=1.0)
    if _stays_out(me, direct, min(d, LOOK_AHEAD_M), attacker, ball, clearance):
        return target
    length = min(d, LOOK_AHEAD_M)
    k = 1
    while k * DETOUR_STEP_RAD <= DETOUR_MAX_RAD + 1e-9:
        clear = [
            h
            for h in (direct + k * DETOUR_STEP_RAD, direct - k * DETOUR_STEP_RAD)
            if _stays_out(me, h, length, attacker, ball, clearance)
        ]
        if clear:
            # Both sides clear: pass on the side away from the ball (behind the Attacker).
            h = max(clear, key=lambda h: math.hypot(me[0] + math.cos(h) - ball[0], me[1] + math.sin(h) - ball[1]))
            return (me[0] + math.cos(h) * LOOK_AHEAD_M, me[1] + math.sin(h) * LOOK_AHEAD_M)
        k += 1
    return target  # boxed in: AvoidObstacle and the brake are all there is


def clear_of_attacker(s: SoccerSensors, ctx: Any, target: Vec2) -> Vec2:
    """The next point on this robot's way to ``target`` (field frame) that keeps out of the
    Attacker's lane, from the Attacker's message and the ball this robot believes in."""
    p = ctx.params
    ball = ball_field(s, p)
    if ball is None:
        return target
    for m in fresh_teammates(s, p["stale_s"]):
        if m.role == "Attacker" and not m.fallen:
            me = (s.pose.x_field, s.pose.y_field)
            return around_lane(me, target, m.pose_field[:2], ball, p["lane_clearance"])
    return target
