"""Leaf and small decision behaviors a role is built from (paper Fig. 3's sub-behaviors).

Each skill is a factory ``make_*(params) -> Behavior`` so a team's parameters become the
behavior's ``params`` (visible in introspection).  Policies are module-level functions of
``(sensors, ctx)`` reading only ``SoccerSensors``; kick geometry comes from ``sensors.kicks``.

Gait requests are robot-frame (vx, vy, wz); the gait VA superposes them, so WalkToBall and
AvoidObstacle running side by side produce a detour.  Head requests carry a priority: TrackBall
(2) beats the common sweep (0) defined once at the top of the tree (``game.py``).
"""

from __future__ import annotations

import math
from typing import Any
from collections.abc import Callable, Mapping

from behaviors.engine.behavior import Behavior, Command, ControlState, Policy, Transition
from behaviors.engine.conditions import after, condition
from behaviors.engine.hysteresis import Hysteresis

from .commands import HeadTarget
from .aim import Aim, ShotAim, aim_of, fresh_aim
from .geometry import Vec2, bearing, clamp, field_to_robot, norm, robot_to_field, wrap
from .sensors import KickRegion, Obstacle, SoccerSensors
from .team_config import pick
from .world import (
    ball_pinned_at_goal,
    ball_robot,
    goal_target_robot,
    open_aim_robot,
    own_ball_ok,
    own_line_clearance,
    robots_around,
)

HEAD_TRACK_PRIORITY = 2.0
HEAD_LOOK_PRIORITY = 1.0
HEAD_SCAN_PRIORITY = 0.0


# --- gait helpers ----------------------------------------------------------------------------
def limit_gait(p: Mapping[str, float], vx: float, vy: float, wz: float) -> tuple:
    """Clip to the walk limits (the fusion clips too; a priority fusion would not), and scale a
    combined command so that its components, each as a share of its limit, add up (in norm) to at
    most 1: a full side-step while turning at full rate tipped the robot over in the drills."""
    vx = clamp(vx, -p["max_backward"], p["max_forward"])
    vy = clamp(vy, -p["max_side"], p["max_side"])
    wz = clamp(wz, -p["max_turn"], p["max_turn"])
    n = math.sqrt(
        (vx / (p["max_forward"] if vx >= 0 else p["max_backward"])) ** 2
        + (vy / p["max_side"]) ** 2
        + (wz / p["max_turn"]) ** 2
    )
    if n > 1.0:
        vx, vy, wz = vx / n, vy / n, wz / n
    return (vx, vy, wz)


def walk_to_point(p: Mapping[str, float], target: Vec2, face: float, gain: float) -> tuple:
    """Walk toward a robot-frame point while turning to heading ``face`` (rad, robot frame).

    Forward speed fades with the angle to the target so the robot turns first, then walks.
    """
    d = norm(target)
    b = bearing(target) if d > 1e-6 else 0.0
    speed = min(p["max_forward"], gain * d)
    vx = speed * max(0.0, math.cos(b)) ** 2
    vy = clamp(speed * math.sin(b), -p["max_side"], p["max_side"]) if d < 1.0 else 0.0
    return limit_gait(p, vx, vy, p["turn_gain"] * wrap(face))


# --- head ------------------------------------------------------------------------------------
def head_scan(s: SoccerSensors, ctx: Any) -> Command:
    """A left-right sweep alternating near and far tilt: the common search policy."""
    p = ctx.params
    phase = 2.0 * math.pi * ctx.now / p["scan_period"]
    yaw = p["scan_yaw"] * math.sin(phase)
    pitch = p["scan_pitch_far"] + (p["scan_pitch_near"] - p["scan_pitch_far"]) * 0.5 * (1.0 - math.cos(2 * phase))
    return Command(HeadTarget(yaw, pitch), priority=HEAD_SCAN_PRIORITY)


def look_at(p: Mapping[str, float], point: Vec2, ground_height: float = 0.075) -> HeadTarget:
    """Head angles to centre a robot-frame ground point (pitch positive looks down)."""
    d = max(norm(point), 0.05)
    yaw = clamp(bearing(point), -p["max_yaw"], p["max_yaw"])
    pitch = clamp(math.atan2(p["camera_height"] - ground_height, d), p["min_pitch"], p["max_pitch"])
    return HeadTarget(yaw, pitch)


def track_ball(s: SoccerSensors, ctx: Any) -> Command | None:
    """Keep the ball centred; look where it was for a while after losing it; else abstain."""
    p = ctx.params
    b = s.ball
    if b.position_robot is not None and b.seconds_since_seen <= p["track_memory_s"]:
        return Command(look_at(p, b.position_robot), priority=HEAD_TRACK_PRIORITY)
    tb = ball_robot(s, p)
    if tb is not None:  # the team ball: look there, but below tracking priority
        return Command(look_at(p, tb), priority=HEAD_LOOK_PRIORITY)
    return None


# --- ball approach ---------------------------------------------------------------------------
def approach_target(s: SoccerSensors, p: Mapping[str, float], ball: Vec2) -> Vec2:
    """A point behind the ball on the goal->ball line, so the robot arrives facing the goal.

    If the robot is between the ball and the goal the target swings to the side so it walks around
    the ball instead of pushing it toward its own goal.
    """
    if norm(ball) < p["close_enter"]:
        return ball
    out = own_line_clearance(s, p, ball)
    if out is not None:  # a ball on our own goal line: from where it is played out along the line
        ux, uy = math.cos(out), math.sin(out)
    else:
        goal = goal_target_robot(s)
        if goal is None:
            return ball
        ux, uy = goal[0] - ball[0], goal[1] - ball[1]
        L = math.hypot(ux, uy)
        if L < 1e-6:
            return ball
        ux, uy = ux / L, uy / L
    off = p["approach_offset"]
    tx, ty = ball[0] - off * ux, ball[1] - off * uy
    ahead = -(ball[0] * ux + ball[1] * uy)  # >0: robot is nearer the goal than the ball
    if ahead > -off:
        # Beside or ahead of the ball: walk around it to a point beside and *further back* than
        # the approach point, so the swing ends clearly behind the ball (a swing point on the
        # boundary itself was a resting point: the robot stood beside the ball for minutes).
        side = 1.0 if (-uy * -ball[0] + ux * -ball[1]) >= 0 else -1.0  # the robot's side of the line
        back = SWING_BACK_M
        tx, ty = tx - back * ux + side * 0.5 * -uy, ty - back * uy + side * 0.5 * ux
    return (tx, ty)


#: m: how much further back than the approach point the swing around the ball aims.
SWING_BACK_M = 0.25


def walk_to_ball(s: SoccerSensors, ctx: Any) -> tuple | None:
    p = ctx.params
    ball = ball_robot(s, p)
    if ball is None:
        return None
    target = approach_target(s, p, ball)
    return walk_to_point(p, target, bearing(ball), p["walk_gain"])


def avoid_obstacle(s: SoccerSensors, ctx: Any) -> tuple | None:
    """Potential field: push away from nearby robots plus a sideways push to go around them, and a
    brake for a robot right in the walking lane (stop rather than walk into it).

    Teammates count in front and right behind (seen, or known from their messages); other robots
    behind, and opponents at the ball or clearly beyond it (the contest for it), only brake a walk
    that would push into them, so a robot standing at the ball does not stop the approach forever.
    """
    p = ctx.params
    ball = ball_robot(s, p)
    ball_d = norm(ball) if ball is not None else math.inf
    vx = vy = 0.0
    for ob in robots_around(s, p["stale_s"]):
        x, y = ob.position_robot
        centre = math.hypot(x, y)
        d = max(centre - ob.radius, 0.05)
        behind = x < -0.1
        if d > p["radius"] or (behind and not (ob.team_is_mine and d < p["teammate_behind_m"])):
            continue  # (a teammate right behind still pushes: it may be the Attacker at work)
        in_lane = x > 0 and abs(y) < ob.radius + p["lane_half_width"]
        at_ball = ball is not None and math.hypot(x - ball[0], y - ball[1]) < p["contest_radius"] + ob.radius
        if not ob.team_is_mine and (at_ball or centre > ball_d + p["behind_ball_margin"]):
            # Contesting the ball: walk up to it, but do not push into the robot at or beyond it.
            if in_lane and d < p["contest_brake_distance"]:
                vx -= p["max_forward"] * (1.0 - d / p["contest_brake_distance"])
            continue
        k = p["gain"] * (1.0 / d - 1.0 / p["radius"]) * 0.4
        ux, uy = x / centre, y / centre
        side = -1.0 if y >= 0 else 1.0  # go around on the far side of the obstacle
        t = p["tangential"] * (1.0 - d / p["radius"])
        # A robot beside the lane ahead only pushes sideways: two of them either side of the way
        # to the ball held an Attacker 0.5 m short of them for 35 s, their pushes back adding up.
        if in_lane or x < 0 or d < BESIDE_TOUCH_M:
            vx += -k * ux
        vy += -k * uy + side * t
        if in_lane and d < p["brake_distance"]:
            vx -= p["max_forward"] * (1.0 - d / p["brake_distance"])
    if vx == 0.0 and vy == 0.0:
        return None
    return (vx, vy, 0.0)


#: m between footprints: a robot beside the walking lane this near pushes back too.
BESIDE_TOUCH_M = 0.1


def opponent_near_ball(s: SoccerSensors, ball: Vec2, radius: float, ahead_only: bool = False) -> bool:
    """A robot that is not known to be a teammate stands within ``radius`` of the ball (robot frame);
    ``ahead_only``: only one beside or beyond the ball (a robot chasing from behind does not count)."""
    for ob in s.obstacles:
        x, y = ob.position_robot
        if ob.team_is_mine is True or (ahead_only and x < ball[0] - ob.radius):
            continue
        if math.hypot(x - ball[0], y - ball[1]) < radius + ob.radius:
            return True
    return False


# --- dribble ---------------------------------------------------------------------------------
def dribble_geometry(s: SoccerSensors, p: Mapping[str, Any], ball: Vec2) -> tuple | None:
    """(ball bearing, dribble direction from the ball) in the robot frame, rad; None without a goal.

    The direction is toward the first goal aim point no seen robot blocks (the middle, else the
    side the goalie leaves open), else the goal's middle."""
    goal = open_aim_robot(s, ball, p["shot_corridor"], p["shot_check_range"]) or goal_target_robot(s)
    if goal is None:
        return None
    return bearing(ball), bearing((goal[0] - ball[0], goal[1] - ball[1]))


def dribble(s: SoccerSensors, ctx: Any) -> tuple | None:
    """Walk the ball toward the goal: through it, turning toward the goal, the ball kept centred
    between the feet (KidSize teams move the ball this way far more than by kicks)."""
    p = ctx.params
    ball = ball_robot(s, p)
    if ball is None:
        return None
    geo = dribble_geometry(s, p, ball)
    if geo is None:
        return None
    _, goal_dir = geo
    vy = clamp(p["dribble_lateral_gain"] * ball[1], -p["max_side"], p["max_side"])
    vx = p["dribble_speed"] * max(0.0, math.cos(goal_dir)) ** 2
    if abs(ball[1]) > 0.06:  # the ball is off the centre line: catch it up sideways before pushing on
        vx *= 0.5
    return limit_gait(p, vx, vy, p["turn_gain"] * wrap(goal_dir))


# --- line-up and kick ------------------------------------------------------------------------
def kick_by_name(s: SoccerSensors, name: str | None) -> KickRegion | None:
    for k in s.kicks:
        if k.name == name:
            return k
    return None


#: Cost (as metres of shuffling) per 1/m of a kick's expected travel: weak kicks are a last resort.
WEAK_KICK_COST = 0.3


def choose_kick(s: SoccerSensors, ball: Vec2, aim_dir: float) -> KickRegion | None:
    """The kick needing the least rotation and shuffling for this ball and shot direction.

    A kick that sends the ball less far (`KickRegion.distance`, measured by the motion layer) costs
    more, so a 1 m forward kick beats a 0.2 m side kick unless the side kick saves a big turn.
    """
    best, best_cost = None, math.inf
    for k in s.kicks:
        cx, cy = k.centre_robot
        cost = (
            0.6 * abs(wrap(aim_dir - k.direction_robot))
            + math.hypot(ball[0] - cx, ball[1] - cy)
            + WEAK_KICK_COST / max(k.distance, 0.1)
        )
        if cost < best_cost:
            best, best_cost = k, cost
    return best


def shot_aim(s: SoccerSensors, p: Mapping[str, Any], ball: Vec2) -> Aim:
    """Where the ball should go: the behavior's committed ShotAim (``p['aim']``) if it has one,
    else decided afresh from the robots seen now (``aim.fresh_aim``)."""
    keeper = aim_of(p)
    if keeper is not None:
        return keeper(s, ball)
    out = own_line_clearance(s, p, ball)
    if out is not None:
        return Aim(out)
    return fresh_aim(s, ball, p["shot_corridor"], p["shot_check_range"])


def shot_direction(s: SoccerSensors, p: Mapping[str, Any], ball: Vec2) -> float:
    """Desired ball travel direction (robot frame): a free aim point in the goal, else the free
    direction nearest the goal's (past the robot that blocks the shot), else the goal centre, else ahead."""
    return shot_aim(s, p, ball).direction


def lined_up_kick(s: SoccerSensors, ctx: Any, ball: Vec2) -> KickRegion | None:
    """The kick LineUp works toward: chosen once per activation (memory), so noise cannot flip feet."""
    k = kick_by_name(s, ctx.memory.get("kick"))
    if k is None:
        k = choose_kick(s, ball, shot_direction(s, ctx.params, ball))
        ctx.memory["kick"] = k.name if k is not None else None
    return k


def line_up(s: SoccerSensors, ctx: Any) -> tuple | None:
    """Orbit the ball to aim the chosen kick at the goal and shuffle the ball into its region."""
    p = ctx.params
    ball = ball_robot(s, p)
    if ball is None:
        return None
    if ctx.latch(BALL_BEHIND.name):
        return face_ball_behind(p, ball)
    if opponent_near_ball(s, ball, p["contest_radius"]):
        return contested_line_up(s, p, ball)
    k = lined_up_kick(s, ctx, ball)
    if k is None:
        return None
    err = wrap(shot_direction(s, p, ball) - k.direction_robot)
    wz = clamp(p["lineup_turn_gain"] * err, -p["max_turn"], p["max_turn"])
    cx, cy = k.centre_robot
    bx, by = ball
    vx = wz * by + p["lineup_gain"] * (bx - cx)
    vy = -wz * bx + p["lineup_gain"] * (by - cy)
    return yield_to_robots(s, limit_gait(p, vx, vy, wz), p["touch_gap"], p["stale_s"])


#: Share of a shuffle that may be lost to a robot in the way before LineUp turns instead.
BLOCKED_SHARE = 0.5


def contested_line_up(s: SoccerSensors, p: Mapping[str, Any], ball: Vec2) -> tuple:
    """An opponent at the ball: no time to turn the shot; put the ball in the nearest region of a
    kick that does not send it into the robot at the ball.

    A ball pinned at the opponents' goal (`world.ball_pinned_at_goal`: lain still there for
    `challenge_still_s`) where the opponent stands in the way of that shuffle, or a ball that no
    kick can take free of the robots at it, is swung instead: turn to put it before a kick that
    is free after the turn, stepping only along that kick's bearing. At a ball pinned between a
    standing goalie and the goal line the shuffle was cancelled step after step and the Attacker
    stood beside it for 80 s (a stand-still team, seed 2). At a ball an opponent plays, the robot
    yields and waits: swinging there put two robots into each other (falls 1.0 -> 8.3 per robot
    in 300 s default matches)."""
    k = nearest_kick(ball, free_kicks(s, ball))
    if k is not None:
        wanted = shuffle_into(p, ball, k)
        allowed = yield_to_robots(s, wanted, p["touch_gap"], p["stale_s"])
        blocked = math.hypot(allowed[0], allowed[1]) < BLOCKED_SHARE * math.hypot(wanted[0], wanted[1])
        if not (blocked and ball_pinned_at_goal(s, p)):
            return allowed
    swing = swing_onto_kick(s, ball)
    if swing is None:
        return (0.0, 0.0, 0.0)
    turn, kick = swing
    limit = p["face_turn_share"] * p["max_turn"]
    cx, cy = kick.centre_robot
    reach = math.hypot(cx, cy)
    step = p["lineup_gain"] * (norm(ball) - reach) / max(reach, 1e-6)  # along the kick's bearing
    gait = limit_gait(p, step * cx, step * cy, clamp(p["lineup_turn_gain"] * turn, -limit, limit))
    return yield_to_robots(s, gait, p["touch_gap"], p["stale_s"])


#: m: a ball this much nearer or farther than a kick region's centre can still be swung onto it
#: (the turn and a step along the kick's bearing at once).
SWING_REACH = 0.1


def swing_onto_kick(s: SoccerSensors, ball: Vec2) -> tuple[float, KickRegion] | None:
    """The smallest turn (rad, left positive) that puts the ball on the bearing of a kick
    region's centre, for a kick that the turn leaves free, and that kick; None for none."""
    best = None
    for k in s.kicks:
        cx, cy = k.centre_robot
        if abs(norm(ball) - math.hypot(cx, cy)) > SWING_REACH:
            continue
        turn = wrap(bearing(ball) - bearing(k.centre_robot))
        if direction_jammed(s, ball, k.direction_robot + turn):
            continue
        if best is None or abs(turn) < abs(best[0]):
            best = (turn, k)
    return best


#: m: a ball behind the robot this near it is at its heels: turning there kicks it, so the robot
#: steps forward while it turns.
HEELS_M = 0.2


def _ball_behind_enter(s: SoccerSensors, ctx: Any) -> bool:
    ball = ball_robot(s, ctx.params)
    return ball is not None and ball[0] < ctx.params["face_enter_x"]


def _ball_behind_leave(s: SoccerSensors, ctx: Any) -> bool:
    p = ctx.params
    ball = ball_robot(s, p)
    return ball is not None and ball[0] >= p["face_leave_x"] and abs(bearing(ball)) <= math.radians(p["face_leave_deg"])


#: LineUp's latch: a ball behind the robot (robot-frame x < `face_enter_x`) until it is
#: `face_leave_x` in front and within `face_leave_deg` of straight ahead.
BALL_BEHIND = Hysteresis("Ball Behind", enter=_ball_behind_enter, leave=_ball_behind_leave)


def face_ball_behind(p: Mapping[str, Any], ball: Vec2) -> tuple:
    """Turn on the spot toward a ball behind the robot (LineUp, from `face_enter_x` until
    `face_leave_x` / `face_leave_deg`: orbiting for the kick sooner swung it behind again).
    Shuffling it into a kick region walked backward into it: robots pushed the ball with their
    heels toward their own goal for up to a minute (118 of 186 s of LineUp in a 300 s match)."""
    vx = 0.3 * p["max_forward"] if norm(ball) < HEELS_M else 0.0
    turn = p["face_turn_share"] * p["max_turn"]
    return limit_gait(p, vx, 0.0, clamp(p["lineup_turn_gain"] * bearing(ball), -turn, turn))


#: m: this robot's own footprint radius: the same as every other robot's (`Obstacle.radius`).
OWN_RADIUS = Obstacle.radius


def yield_to_robots(s: SoccerSensors, gait: tuple, gap: float, stale_s: float) -> tuple:
    """The gait without the part that walks into a robot whose footprint is within ``gap`` of
    this one's: lining up at a ball an opponent also plays, both robots shuffled into each other
    and one tipped over (a third of the falls in 600 s matches). Turning and moving away stay.
    Every robot it knows of counts (`robots_around`): with camera perception an Attacker lined up
    beside a teammate lying at the ball, which its camera did not show as a robot, and both fell."""
    vx, vy, wz = gait
    for ob in robots_around(s, stale_s):
        x, y = ob.position_robot
        centre = math.hypot(x, y)
        if centre < 1e-6 or centre - ob.radius - OWN_RADIUS > gap:
            continue
        ux, uy = x / centre, y / centre
        into = vx * ux + vy * uy
        if into > 0.0:
            vx, vy = vx - into * ux, vy - into * uy
    return (vx, vy, wz)


#: m: a robot whose footprint is this near the ball, ...
JAM_RADIUS = 0.35
#: ... within this angle of a kick's direction, jams the ball: the foot meets a ball that cannot
#: move and the kicker tips over (most kicks that fell in the drills against a goalie did).
JAM_ANGLE = math.radians(50.0)


def free_kicks(s: SoccerSensors, ball: Vec2) -> list:
    """The kicks that do not drive the ball into a robot standing at it, nor into our own goal."""
    return [k for k in s.kicks if not kick_jammed(s, ball, k) and not into_own_goal(s, ball, k)]


def into_own_goal(s: SoccerSensors, ball: Vec2, kick: KickRegion) -> bool:
    """The kick, from where this robot believes it stands, would send the ball across our own goal
    line between the posts (``OWN_GOAL_REACH`` times its measured distance, for the spread)."""
    if s.pose.confidence <= 0:
        return False
    f = s.field
    bx, by = robot_to_field(s.pose.pose_field, ball)
    a = s.pose.yaw_field + kick.direction_robot
    ex, ey = bx + OWN_GOAL_REACH * kick.distance * math.cos(a), by + OWN_GOAL_REACH * kick.distance * math.sin(a)
    line = -f.half_length
    if ex >= line or bx <= line:
        return False
    y = by + (ey - by) * (line - bx) / (ex - bx)
    return abs(y) < f.goal_half_width + OWN_GOAL_MARGIN


#: A kick's reach is checked to this many times its measured distance ...
OWN_GOAL_REACH = 1.5
#: ... and a ball crossing the line this near a post counts as going in.
OWN_GOAL_MARGIN = 0.2


def nearest_kick(ball: Vec2, kicks) -> KickRegion | None:
    """The kick whose region centre is nearest the ball (None for no kicks)."""
    return min(kicks, key=lambda k: math.hypot(ball[0] - k.centre_robot[0], ball[1] - k.centre_robot[1]), default=None)


def shuffle_into(p: Mapping[str, Any], ball: Vec2, kick: KickRegion) -> tuple:
    """A gait that moves the robot (not turning) to bring the ball to the kick region's centre."""
    cx, cy = kick.centre_robot
    return limit_gait(p, p["lineup_gain"] * (ball[0] - cx), p["lineup_gain"] * (ball[1] - cy), 0.0)


def kick_jammed(s: SoccerSensors, ball: Vec2, kick: KickRegion) -> bool:
    """The kick would drive the ball into a robot standing at it."""
    return direction_jammed(s, ball, kick.direction_robot)


def direction_jammed(s: SoccerSensors, ball: Vec2, direction: float) -> bool:
    """A ball struck this way (robot frame) would be driven into a robot standing at it."""
    for ob in s.obstacles:
        dx, dy = ob.position_robot[0] - ball[0], ob.position_robot[1] - ball[1]
        if math.hypot(dx, dy) < JAM_RADIUS + ob.radius and abs(wrap(math.atan2(dy, dx) - direction)) < JAM_ANGLE:
            return True
    return False


def kick_votes(s: SoccerSensors, ctx: Any) -> dict[str, float] | None:
    """Vote for every kick whose region holds the ball; kicks aimed at the goal get more.

    The Kick state is entered and kept with lenient margins (the walk takes a step or two to stop),
    but a vote needs the ball inside the region by ``kick_vote_margin``: struck a centimetre or two
    nearer the support foot than the region, a kick tips the robot over (in 13 kicks of an
    attacking drill both falls had the ball that close, no other kick fell).
    """
    p = ctx.params
    if not own_ball_ok(s, p["lost_confidence"]) or s.motion.current_kick is not None:
        return None
    ball = s.ball.position_robot
    assert ball is not None  # own_ball_ok checks it
    want = shot_direction(s, p, ball)
    votes = {}
    for k in free_kicks(s, ball):
        if k.contains(ball, p["kick_vote_margin"]):
            votes[k.name] = (1.0 + max(0.0, math.cos(wrap(want - k.direction_robot)))) * min(1.0, k.distance)
    return votes or None


def settle_ball(s: SoccerSensors, ctx: Any) -> tuple | None:
    """Stopping at the ball takes a step or two, which can leave it a centimetre or two outside
    every kick region: then the robot, standing, shuffles it into the nearest region of a free
    kick; a ball inside one, or a robot still stopping, gets a zero gait (kicks start from a
    stable stand). Without it the robot stood through the kick timeout, and lined up again to
    the same spot."""
    p = ctx.params
    if not own_ball_ok(s, p["lost_confidence"]) or s.motion.current_kick is not None:
        return None
    ball = s.ball.position_robot
    assert ball is not None  # own_ball_ok checks it
    free = free_kicks(s, ball)
    k = nearest_kick(ball, free)
    if k is None or any(r.contains(ball, p["kick_vote_margin"]) for r in free) or s.motion.state != "standing":
        return (0.0, 0.0, 0.0)
    return yield_to_robots(s, shuffle_into(p, ball, k), p["touch_gap"], p["stale_s"])


@condition(name="Kick Started")
def kick_started(s: SoccerSensors, ctx: Any) -> bool:
    return s.motion.current_kick is not None or s.motion.state == "kicking"


@condition(name="Kick Over")
def kick_over(s: SoccerSensors, ctx: Any) -> bool:
    return s.motion.kick_done or s.motion.state != "kicking"


# --- search ----------------------------------------------------------------------------------
def turn_in_place(s: SoccerSensors, ctx: Any) -> tuple:
    """Turn toward the side the ball was last seen on (left if unknown)."""
    b = s.ball.bearing
    sign = -1.0 if (b is not None and b < 0) else 1.0
    return (0.0, 0.0, sign * ctx.params["search_turn_speed"])


@condition(name="Team Ball Known")
def team_ball_known(s: SoccerSensors, ctx: Any) -> bool:
    return ball_robot(s, ctx.params) is not None


# --- poses -----------------------------------------------------------------------------------
def walk_to_pose(s: SoccerSensors, ctx: Any) -> tuple | None:
    """Walk to ``params['target'](s, ctx)`` (field pose); face the target yaw when close.

    ``params['detour']`` (optional): ``(s, ctx, target_xy) -> xy``, the next point on the way
    there (detour.py: round the Attacker's lane), followed while the robot is not yet close."""
    p = ctx.params
    target = p["target"](s, ctx)
    if target is None or s.pose.confidence <= 0:
        return None
    tx, ty, tyaw = target
    rel = field_to_robot(s.pose.pose_field, (tx, ty))
    d = norm(rel)
    way = p.get("detour")
    if way is not None and d >= 0.6:
        via = field_to_robot(s.pose.pose_field, way(s, ctx, (tx, ty)))
        if norm((via[0] - rel[0], via[1] - rel[1])) > 1e-6:
            return walk_to_point(p, via, bearing(via), p["walk_gain"])
    if d < p["tolerance"]:
        err = wrap(tyaw - s.pose.yaw_field)
        return limit_gait(p, 0.0, 0.0, p["turn_gain"] * err) if abs(err) > 0.1 else (0.0, 0.0, 0.0)
    if d < 0.6:  # close: side-step and turn to the final heading at the same time
        err = wrap(tyaw - s.pose.yaw_field)
        return limit_gait(p, p["walk_gain"] * rel[0], p["walk_gain"] * rel[1], p["turn_gain"] * err)
    return walk_to_point(p, rel, bearing(rel), p["walk_gain"])


# --- factories -------------------------------------------------------------------------------
def make_track_ball(params: Mapping[str, Any]) -> Behavior:
    return Behavior.leaf(
        "TrackBall",
        {"head": track_ball},
        params=pick(params, "head", "ball"),
        doc="Keep the ball in the camera image (priority 2)",
    )


def make_walk_to_ball(params: Mapping[str, Any], name: str = "WalkToBall") -> Behavior:
    return Behavior.leaf(
        name,
        {"gait": walk_to_ball},
        params=pick(params, "gait", "ball", "attacker"),
        doc="Walk to a point behind the ball, facing it",
    )


def make_dribble(params: Mapping[str, Any]) -> Behavior:
    return Behavior.leaf(
        "DribbleBall",
        {"gait": dribble},
        params=pick(params, "gait", "ball", "attacker"),
        doc="Walk the ball toward the goal, turning it there",
    )


def make_avoid_obstacle(params: Mapping[str, Any]) -> Behavior:
    return Behavior.leaf(
        "AvoidObstacle",
        {"gait": Policy(avoid_obstacle, priority=1.0)},
        params={**pick(params, "avoid", "ball", "roles", "gait"), "contest_radius": params["contest_radius"]},
        doc="Potential field away from and around seen robots",
    )


def _with_aim(params: dict[str, Any], aim: ShotAim | None) -> dict[str, Any]:
    return {**params, "aim": aim} if aim is not None else params


def make_line_up(params: Mapping[str, Any], aim: ShotAim | None = None) -> Behavior:
    """``aim``: the robot's committed shot direction, shared with the kick vote and the role's
    transitions (None: each decides afresh every tick)."""
    return Behavior.leaf(
        "LineUpForKick",
        {"gait": line_up},
        latches=(BALL_BEHIND,),
        params=_with_aim(pick(params, "gait", "ball", "attacker", "roles"), aim),
        doc="Orbit the ball to aim a kick; put the ball in its region",
    )


def make_kick_ball(params: Mapping[str, Any], aim: ShotAim | None = None) -> Behavior:
    return Behavior(
        "KickBall",
        [
            ControlState(
                "Request",
                policies={"kick": kick_votes, "gait": settle_ball},
                transitions=[
                    Transition("Kicking", kick_started),
                    Transition("Done", after(params["kick_timeout"]), name="Kick Timeout"),
                ],
            ),
            ControlState(
                "Kicking",
                transitions=[
                    Transition("Done", kick_over, min_dwell=0.2),
                    Transition("Done", after(params["kick_timeout"]), name="Kick Timeout"),
                ],
            ),
            ControlState("Done", final=True),
        ],
        writes=("kick", "gait"),
        params=_with_aim(pick(params, "gait", "ball", "attacker", "roles"), aim),
        doc="Vote for the kicks whose region holds the ball",
    )


def make_stand(params: Mapping[str, Any] | None = None, name: str = "Stand") -> Behavior:
    return Behavior.leaf(name, {"gait": (0.0, 0.0, 0.0)}, params=dict(params or {}), doc="Stand still")


@condition(name="Searched Long")
def searched_long(s: SoccerSensors, ctx: Any) -> bool:
    """Looked and turned for a while from one spot: the ball may be hidden behind a robot."""
    return ctx.time_since_activation >= ctx.params["search_wander_after_s"]


def wander(s: SoccerSensors, ctx: Any) -> tuple:
    """Walk to a new vantage point.

    A robot nearby may hide the ball: walk to a point 0.6 m beside it, to look behind it (the side
    is chosen once per activation: its left as seen from here). Otherwise walk toward the field
    centre, or straight on when already near it.
    """
    p = ctx.params
    near = [o for o in s.obstacles if o.distance < 2.5]
    if near:
        ox, oy = min(near, key=lambda o: o.distance).position_robot
        d = math.hypot(ox, oy)
        side = ctx.memory.setdefault("side", 1.0)
        tx, ty = (ox - side * 0.6 * oy / d, oy + side * 0.6 * ox / d)
        # Omnidirectional: side-step and walk at once rather than turning to face the point first.
        return limit_gait(p, 0.5 * tx, 0.5 * ty, 0.5 * bearing((tx, ty)))
    if s.pose.confidence > 0.2:
        rel = field_to_robot(s.pose.pose_field, (0.0, 0.0))
        if norm(rel) > 1.0:
            return walk_to_point(p, rel, bearing(rel), p["search_wander_speed"] / 0.5)
    return (p["search_wander_speed"], 0.0, 0.0)


def make_search_ball(params: Mapping[str, Any], avoid: Behavior | None = None) -> Behavior:
    """Stand and let the common head sweep look; then turn in place; go to the team ball if known.

    After `search_wander_after_s` of looking and turning from one spot, the robot walks to a new
    vantage point for `search_wander_s` (with `avoid`, if given, in parallel), then looks again: a
    ball hidden behind a robot is found by moving, not by turning.

    The head sweep is not requested here: it is the common policy of the game behavior above, which
    applies whenever nothing below asks for the head (paper §5.1, behavior commonalities).
    """
    walk = make_walk_to_ball(params, name="WalkToTeamBall")
    wander_leaf = Behavior.leaf(
        "WalkToVantagePoint",
        {"gait": wander},
        params=pick(params, "gait", "attacker"),
        doc="Walk somewhere else to look for the ball",
    )
    return Behavior(
        "SearchBall",
        [
            ControlState(
                "Look",
                policies={"gait": (0.0, 0.0, 0.0)},
                transitions=[
                    Transition("GoToTeamBall", team_ball_known, hold=0.5),
                    Transition("Turn", after(params["search_look_s"]), name="Looked Around"),
                ],
            ),
            ControlState(
                "Turn",
                policies={"gait": turn_in_place},
                transitions=[
                    Transition("GoToTeamBall", team_ball_known, hold=0.5),
                    Transition("Wander", after(params["search_turn_s"]) & searched_long, name="Turned, Still Nothing"),
                    Transition("Look", after(params["search_turn_s"]), name="Turned"),
                ],
            ),
            ControlState(
                "Wander",
                activates=[wander_leaf] + ([avoid] if avoid is not None else []),
                transitions=[
                    Transition("GoToTeamBall", team_ball_known, hold=0.5),
                    Transition("Look", after(params["search_wander_s"]), name="Moved"),
                ],
            ),
            ControlState(
                "GoToTeamBall",
                activates=[walk],
                transitions=[Transition("Look", ~team_ball_known, name="Team Ball Gone", hold=1.0)],
            ),
        ],
        writes=("gait",),
        params=pick(params, "gait", "ball", "attacker"),
        doc="Find the ball: look, turn, move, or go where the team saw it",
    )


def make_walk_to_pose(
    params: Mapping[str, Any],
    name: str,
    target: Callable[[SoccerSensors, Any], Any],
    *sections: str,
    detour: Callable[[SoccerSensors, Any, Vec2], Vec2] | None = None,
) -> Behavior:
    """Walk to ``target(s, ctx)``; ``sections``: the config sections the target function reads;
    ``detour``: the way there (None: straight)."""
    extra = {"detour": detour} if detour is not None else {}
    return Behavior.leaf(
        name,
        {"gait": walk_to_pose},
        params={
            **pick(params, "gait", "ball", *sections),
            "tolerance": params["tolerance"],
            "target": target,
            **extra,
        },
        doc="Walk to a field pose",
    )
