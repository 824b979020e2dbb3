"""Beliefs derived from the virtual sensors: team ball, goal aim points, shot corridor, time to ball.

Pure functions of ``SoccerSensors`` (and parameters), shared by skills, roles and the team layer
so that every behavior interprets the snapshot the same way.  Nothing here reads ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from .geometry import Vec2, bearing, field_to_robot, norm, robot_to_field
from .sensors import Obstacle, SoccerSensors, TeammateInfo


def own_ball_ok(s: SoccerSensors, min_confidence: float) -> bool:
    """The robot itself sees the ball well enough to act on it."""
    b = s.ball
    return b.seen_recently and b.confidence >= min_confidence and b.position_robot is not None


def team_ball_field(s: SoccerSensors, min_confidence: float, max_age: float) -> Vec2 | None:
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


def ball_field(s: SoccerSensors, p: Mapping[str, float]) -> Vec2 | None:
    """Where the ball is on the field: own estimate if seen, else the team's."""
    if own_ball_ok(s, p["lost_confidence"]) and s.ball.position_field is not None:
        return s.ball.position_field
    if own_ball_ok(s, p["lost_confidence"]) and s.pose.confidence > 0:
        ball = s.ball.position_robot
        assert ball is not None  # own_ball_ok checks it
        return robot_to_field(s.pose.pose_field, ball)
    return team_ball_field(s, p["team_min_confidence"], p["team_max_age"])


def ball_robot(s: SoccerSensors, p: Mapping[str, float]) -> Vec2 | None:
    """Where the ball is in the robot frame: own estimate if seen, else the team ball via the pose."""
    if own_ball_ok(s, p["lost_confidence"]):
        return s.ball.position_robot
    tb = team_ball_field(s, p["team_min_confidence"], p["team_max_age"])
    if tb is None or s.pose.confidence <= 0:
        return None
    return field_to_robot(s.pose.pose_field, tb)


def goal_centre_robot(s: SoccerSensors) -> Vec2 | None:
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


def _goal_line_robot(s: SoccerSensors, c: Vec2) -> tuple[Vec2, float]:
    """The goal line's direction (field +y) in the robot frame, and half the mouth's width (m)."""
    g = s.goal
    if g.left_post_robot is not None and g.right_post_robot is not None:
        (lx, ly), (rx, ry) = g.left_post_robot, g.right_post_robot
        w = math.hypot(lx - rx, ly - ry)
        if w > 1e-6:
            return ((lx - rx) / w, (ly - ry) / w), 0.5 * w
    # Field +y rotated by -yaw (or square to the goal ray).
    yaw = s.pose.yaw_field if s.pose.confidence > 0 else -bearing(c)
    return (math.sin(yaw), math.cos(yaw)), s.field.goal_half_width


def goal_aim_points_robot(s: SoccerSensors, inset: float = 0.35) -> tuple[Vec2, ...]:
    """Points in the opponent goal to aim at (robot frame): centre first, then near each post.

    They lie half the goal's depth behind the line, not on it: from a ball near the line, the
    direction to the mouth's centre runs along the line, the direction to a point in the net into it.
    """
    c = goal_centre_robot(s)
    if c is None:
        return ()
    (ux, uy), half = _goal_line_robot(s, c)
    d = 0.5 * s.field.goal_depth
    bx, by = c[0] + d * uy, c[1] - d * ux  # the line's normal, into the goal
    h = max(0.0, half - inset)
    return ((bx, by), (bx + h * ux, by + h * uy), (bx - h * ux, by - h * uy))


def goal_target_robot(s: SoccerSensors) -> Vec2 | None:
    """The first aim point: the middle of the goal, half its depth behind the line (robot frame)."""
    points = goal_aim_points_robot(s)
    return points[0] if points else None


#: Clearance (m) a rolling ball needs past a robot's footprint just after the kick: the ball's
#: radius and a little; it widens to the shot corridor one metre out (kick direction error grows).
NEAR_CLEARANCE = 0.1


def own_line_clearance(s: SoccerSensors, p: Mapping[str, float], ball: Vec2) -> float | None:
    """Where to play a ball lying on our own goal line (robot-frame direction, rad), or None.

    A ball within ``own_line_m`` of our goal line, in front of the goal (``own_line_side_m`` past
    either post), is played out along the line, away from the goal's middle and tilted
    ``own_line_out_deg`` up-field. Lined up toward the opponents' goal, the robot had to get
    between the ball and the line: it walked round the ball and pushed it in (both goals of ten
    600 s default matches were the home goalie's, clearing a ball 0.1-0.2 m from its line).
    """
    if s.pose.confidence <= 0:
        return None
    bx, by = robot_to_field(s.pose.pose_field, ball)
    f = s.field
    if bx > -f.half_length + p["own_line_m"] or abs(by) > f.goal_half_width + p["own_line_side_m"]:
        return None
    if abs(by) >= OWN_LINE_MIDDLE_M:
        side = 1.0 if by > 0 else -1.0
    else:  # near the middle: away from the side the robot stands on, so it need not walk round
        side = 1.0 if by >= s.pose.y_field else -1.0
    out = side * (0.5 * math.pi - math.radians(p["own_line_out_deg"]))
    return math.remainder(out - s.pose.yaw_field, math.tau)


#: m: a ball this near the middle of our goal is cleared to the side away from the robot.
OWN_LINE_MIDDLE_M = 0.15


def shot_blocked(s: SoccerSensors, ball: Vec2, aim: Vec2, corridor: float, check_range: float) -> bool:
    """A seen robot stands in the ball's path to ``aim`` (robot frame), within ``check_range`` of the ball.

    The path is a cone: ``NEAR_CLEARANCE`` wide beside the ball, ``corridor`` wide from 1 m on, each
    side plus the robot's radius. A robot behind the ball's start (the ball rolls away from it) does
    not block, so a ball lying at a robot's feet can be kicked out sideways.
    """
    d = norm((aim[0] - ball[0], aim[1] - ball[1]))
    if d < 1e-6:
        return False
    ux, uy = (aim[0] - ball[0]) / d, (aim[1] - ball[1]) / d
    length = min(d, check_range)
    for ob in s.obstacles:
        rx, ry = ob.position_robot[0] - ball[0], ob.position_robot[1] - ball[1]
        along = rx * ux + ry * uy
        if along <= 0.0:
            continue
        width = NEAR_CLEARANCE + (corridor - NEAR_CLEARANCE) * min(1.0, along)
        gap = abs(rx * uy - ry * ux) if along <= length else math.hypot(rx - length * ux, ry - length * uy)
        if gap < width + ob.radius:
            return True
    return False


def open_aim_robot(s: SoccerSensors, ball: Vec2, corridor: float, check_range: float) -> Vec2 | None:
    """The first goal aim point with a free shot from the ball, or None (all blocked / goal unknown)."""
    for aim in goal_aim_points_robot(s):
        if not shot_blocked(s, ball, aim, corridor, check_range):
            return aim
    return None


#: Directions tried, relative to the goal, when every shot at the goal is blocked (rad, nearest first).
ESCAPE_ANGLES = tuple(sign * math.radians(a) for a in (25, 50, 75, 100) for sign in (1.0, -1.0))


def escape_aim_robot(
    s: SoccerSensors, ball: Vec2, corridor: float, check_range: float, margin: float = 0.3
) -> Vec2 | None:
    """With the goal blocked: the free direction nearest the goal's, as an aim point 1.5 m out.

    Kicking into the robot that blocks the shot only jams the ball against its feet; a ball passed
    past it can be shot from there. Directions that leave the field (by the robot's own pose) are
    not taken.
    """
    c = goal_target_robot(s)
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


def time_to_ball(s: SoccerSensors, p: Mapping[str, float]) -> float | None:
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


def fresh_teammates(s: SoccerSensors, stale_s: float) -> tuple[TeammateInfo, ...]:
    """The teammates on the field whose last message is fresh: where they are and what they do."""
    return tuple(m for m in s.team if not m.penalized and m.age_s <= stale_s and m.number != s.me.number)


#: m: a teammate's reported position this close to a seen robot is that robot.
SAME_ROBOT_M = 0.35


def robots_around(s: SoccerSensors, stale_s: float = 2.5) -> tuple[Obstacle, ...]:
    """Every robot this one knows of nearby (robot frame): the ones it sees, and the teammates
    that report where they are (behind it, or hidden from the camera) but are not seen.

    A teammate that reports itself fallen lies at full length, so its footprint is
    ``FALLEN_RADIUS`` (seen or not): walking up to a lying robot's trunk kicked its legs and
    tangled both (most teammate contacts in 600 s matches were robots on the ground)."""
    if s.pose.confidence <= 0:
        return tuple(s.obstacles)
    out = list(s.obstacles)
    for m in fresh_teammates(s, stale_s):
        rel = field_to_robot(s.pose.pose_field, (m.pose_field[0], m.pose_field[1]))
        radius = FALLEN_RADIUS if m.fallen else Obstacle.radius
        seen = next(
            (
                i
                for i, o in enumerate(s.obstacles)
                if o.team_is_mine is not False
                and math.hypot(rel[0] - o.position_robot[0], rel[1] - o.position_robot[1]) < SAME_ROBOT_M
            ),
            None,
        )
        if seen is None:
            out.append(Obstacle(rel, team_is_mine=True, radius=radius))
        elif m.fallen:
            out[seen] = Obstacle(out[seen].position_robot, team_is_mine=True, radius=max(radius, out[seen].radius))
    return tuple(out)


#: m: the footprint of a robot lying on the ground (a 0.45 m tall robot, measured from its trunk).
FALLEN_RADIUS = 0.3


def nearest(points: Sequence[Vec2]) -> Vec2 | None:
    return min(points, key=norm) if points else None


#: m: how far outside the opponents' goal area a pinned ball still counts (localization error).
GOAL_AREA_MARGIN = 0.25


def ball_pinned_at_goal(s: SoccerSensors, p: Mapping[str, float]) -> bool:
    """The ball has lain still for `challenge_still_s` in (or at) the opponents' goal area: the
    goalie, or whoever stands there, holds it without playing it. Elsewhere a still ball with
    robots at it is a pile-up, which another robot only makes worse."""
    if not own_ball_ok(s, p["lost_confidence"]) or s.ball.seconds_still < p["challenge_still_s"]:
        return False
    b = ball_field(s, p)
    f = s.field
    return (
        b is not None
        and b[0] > f.half_length - f.goal_area_length - GOAL_AREA_MARGIN
        and abs(b[1]) < f.goal_area_half_width + GOAL_AREA_MARGIN
    )
