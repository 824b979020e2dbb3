"""Beliefs derived from the virtual sensors: team ball, goal aim points, shot corridor, time to ball.

Pure functions of ``SoccerSensors`` (and parameters), shared by skills, roles and the team layer
so that every behavior interprets the snapshot the same way.  Nothing here reads ground truth.
"""
from __future__ import annotations

import math
from typing import Mapping, Optional, Sequence, Tuple

from .geometry import Vec2, bearing, field_to_robot, norm, robot_to_field, segment_distance
from .sensors import SoccerSensors


def own_ball_ok(s: SoccerSensors, min_confidence: float) -> bool:
    """The robot itself sees the ball well enough to act on it."""
    b = s.ball
    return b.seen_recently and b.confidence >= min_confidence and b.position_robot is not None


def team_ball_field(s: SoccerSensors, min_confidence: float, max_age: float) -> Optional[Vec2]:
    """The best teammate ball estimate (field frame): the most confident fresh, standing teammate."""
    best, best_score = None, -math.inf
    for m in s.team:
        if m.ball_field is None or m.penalized or m.fallen or m.age_s > max_age:
            continue
        if m.ball_confidence < min_confidence:
            continue
        score = m.ball_confidence - 0.1 * m.age_s
        if score > best_score or (score == best_score and best is not None and m.number < best[1]):
            best, best_score = (m.ball_field, m.number), score
    return None if best is None else best[0]


def ball_field(s: SoccerSensors, p: Mapping[str, float]) -> Optional[Vec2]:
    """Where the ball is on the field: own estimate if seen, else the team's."""
    if own_ball_ok(s, p["lost_confidence"]) and s.ball.position_field is not None:
        return s.ball.position_field
    if own_ball_ok(s, p["lost_confidence"]) and s.pose.confidence > 0:
        return robot_to_field(s.pose.pose_field, s.ball.position_robot)
    return team_ball_field(s, p["team_min_confidence"], p["team_max_age"])


def ball_robot(s: SoccerSensors, p: Mapping[str, float]) -> Optional[Vec2]:
    """Where the ball is in the robot frame: own estimate if seen, else the team ball via the pose."""
    if own_ball_ok(s, p["lost_confidence"]):
        return s.ball.position_robot
    tb = team_ball_field(s, p["team_min_confidence"], p["team_max_age"])
    if tb is None or s.pose.confidence <= 0:
        return None
    return field_to_robot(s.pose.pose_field, tb)


def goal_centre_robot(s: SoccerSensors) -> Optional[Vec2]:
    """The opponent goal centre in the robot frame (posts first, else the goal belief)."""
    g = s.goal
    if g.left_post_robot is not None and g.right_post_robot is not None:
        (lx, ly), (rx, ry) = g.left_post_robot, g.right_post_robot
        return (0.5 * (lx + rx), 0.5 * (ly + ry))
    if g.bearing_robot is not None and g.distance is not None:
        return (g.distance * math.cos(g.bearing_robot), g.distance * math.sin(g.bearing_robot))
    if s.pose.confidence > 0:
        return field_to_robot(s.pose.pose_field, s.field.opponent_goal_field)
    return None


def goal_aim_points_robot(s: SoccerSensors, inset: float = 0.35) -> Tuple[Vec2, ...]:
    """Points inside the opponent goal to aim at (robot frame): centre first, then near each post."""
    c = goal_centre_robot(s)
    if c is None:
        return ()
    g = s.goal
    if g.left_post_robot is not None and g.right_post_robot is not None:
        (lx, ly), (rx, ry) = g.left_post_robot, g.right_post_robot
        w = math.hypot(lx - rx, ly - ry)
        if w < 1e-6:
            return (c,)
        k = max(0.0, 0.5 - inset / w)
        return (c, (c[0] + k * (lx - rx), c[1] + k * (ly - ry)), (c[0] - k * (lx - rx), c[1] - k * (ly - ry)))
    # Goal line direction in the robot frame: field +y rotated by -yaw (or square to the goal ray).
    yaw = s.pose.yaw_field if s.pose.confidence > 0 else -bearing(c)
    ux, uy = math.sin(yaw), math.cos(yaw)
    h = max(0.0, s.field.goal_half_width - inset)
    return (c, (c[0] + h * ux, c[1] + h * uy), (c[0] - h * ux, c[1] - h * uy))


def shot_blocked(s: SoccerSensors, ball: Vec2, aim: Vec2, corridor: float, check_range: float) -> bool:
    """A seen robot stands within ``corridor`` of the ball->aim line, within ``check_range`` of the ball."""
    d = norm((aim[0] - ball[0], aim[1] - ball[1]))
    if d < 1e-6:
        return False
    end = ball if d == 0 else (ball[0] + (aim[0] - ball[0]) * min(1.0, check_range / d),
                               ball[1] + (aim[1] - ball[1]) * min(1.0, check_range / d))
    for ob in s.obstacles:
        if segment_distance(ob.position_robot, ball, end) < corridor + ob.radius:
            return True
    return False


def open_aim_robot(s: SoccerSensors, ball: Vec2, corridor: float, check_range: float) -> Optional[Vec2]:
    """The first goal aim point with a free shot from the ball, or None (all blocked / goal unknown)."""
    for aim in goal_aim_points_robot(s):
        if not shot_blocked(s, ball, aim, corridor, check_range):
            return aim
    return None


#: Directions tried, relative to the goal, when every shot at the goal is blocked (rad, nearest first).
ESCAPE_ANGLES = tuple(sign * math.radians(a) for a in (25, 50, 75, 100) for sign in (1.0, -1.0))


def escape_aim_robot(s: SoccerSensors, ball: Vec2, corridor: float, check_range: float,
                     margin: float = 0.3) -> Optional[Vec2]:
    """With the goal blocked: the free direction nearest the goal's, as an aim point 1.5 m out.

    Kicking into the robot that blocks the shot only jams the ball against its feet; a ball passed
    past it can be shot from there. Directions that leave the field (by the robot's own pose) are
    not taken.
    """
    c = goal_centre_robot(s)
    if c is None:
        return None
    base = math.atan2(c[1] - ball[1], c[0] - ball[0])
    for delta in ESCAPE_ANGLES:
        a = base + delta
        aim = (ball[0] + 1.5 * math.cos(a), ball[1] + 1.5 * math.sin(a))
        if shot_blocked(s, ball, aim, corridor, min(check_range, 1.5)):
            continue
        if s.pose.confidence > 0.2:
            x, y, yaw = s.pose.pose_field
            fx = x + math.cos(yaw) * aim[0] - math.sin(yaw) * aim[1]
            fy = y + math.sin(yaw) * aim[0] + math.cos(yaw) * aim[1]
            if abs(fx) > s.field.half_length - margin or abs(fy) > s.field.half_width - margin:
                continue
        return aim
    return None


def time_to_ball(s: SoccerSensors, p: Mapping[str, float]) -> Optional[float]:
    """This robot's time to reach the ball (s): walk + turn + a no-view cost; None if no ball."""
    b = ball_robot(s, p)
    if b is None:
        return None
    t = norm(b) / p["walk_speed"] + abs(bearing(b)) / p["turn_speed"]
    if not own_ball_ok(s, p["lost_confidence"]):
        t += p["no_view_cap"]
    else:
        t += min(p["no_view_cap"], p["no_view_cost"] * s.ball.seconds_since_seen)
    if s.motion.fallen:
        t += p["fallen_cost_s"]
    return t


def angle_between(a: float, b: float) -> float:
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


def nearest(points: Sequence[Vec2]) -> Optional[Vec2]:
    return min(points, key=norm) if points else None
