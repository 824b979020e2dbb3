"""The four roles: Attacker (the paper's Fig. 3), Supporter, Defender, Goalie.

Roles are *decision behaviors*: their control states pick sub-behaviors from ``skills.py`` and
carry no VA policy of their own.  Transitions read only virtual sensors and are directional with
hysteresis (paper §5.1): "Ball Close" enters at ``close_enter`` and leaves at ``close_leave``,
"Ball Lost" must hold for ``lost_hold`` seconds, "Goal In Front" enters within ``align_enter_deg``
and leaves beyond ``align_leave_deg``.

``make_roles(params)`` returns ``{"Attacker": ..., "Supporter": ..., "Defender": ..., "Goalie": ...}``;
a team plugin may replace or edit any of them (see docs/researcher-guide.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any
from collections.abc import Mapping

from behaviors.engine.behavior import Behavior, ControlState, Transition
from behaviors.engine.conditions import Condition, after, child_finished, condition
from behaviors.engine.hysteresis import Hysteresis, Threshold

from . import skills as sk
from . import targets
from .detour import clear_of_attacker
from .geometry import norm, wrap
from .sensors import SoccerSensors
from .team_config import pick
from .aim import ShotAim
from .world import ball_field, ball_pinned_at_goal, fresh_teammates, open_aim_robot, own_ball_ok, time_to_ball


# --- conditions (named: the names label the transitions in logs and graphs) -----------------
class Conditions:
    """The perceptual conditions of the roles, bound to one team's parameters."""

    def __init__(self, p: Mapping[str, Any], aim: ShotAim | None = None) -> None:
        self.p = p
        self.aim = aim if aim is not None else ShotAim(p)
        ap = {**p, "aim": self.aim}
        team_ctx = _ParamsOnly(p)

        @condition(name="Ball Found")
        def ball_found(s: SoccerSensors, ctx: Any) -> bool:
            return own_ball_ok(s, p["found_confidence"])

        @condition(name="Ball Lost")
        def ball_lost(s: SoccerSensors, ctx: Any) -> bool:
            return not own_ball_ok(s, p["lost_confidence"])

        def own_distance(s: SoccerSensors, ctx: Any) -> float | None:
            return s.ball.distance if own_ball_ok(s, p["lost_confidence"]) else None

        @condition(name="Ball Pinned At Goal")
        def ball_pinned(s: SoccerSensors, ctx: Any) -> bool:
            return ball_pinned_at_goal(s, p)

        self.ball_found = ball_found
        self.ball_lost = ball_lost
        self.ball_pinned = ball_pinned
        self.ball_close = Threshold(
            "Ball Close", own_distance, enter_below=p["close_enter"], leave_above=p["close_leave"]
        )

        def in_region(margin: float):
            def test(s: SoccerSensors, ctx: Any) -> bool:
                if not own_ball_ok(s, p["lost_confidence"]):
                    return False
                ball = s.ball.position_robot
                assert ball is not None  # own_ball_ok checks it
                return any(k.contains(ball, margin) for k in s.kicks)

            return test

        enter_in, stay_in = in_region(p["kick_margin"]), in_region(p["kick_stay_margin"])
        self.ball_in_region = Hysteresis("Ball In Kick Region", enter=enter_in, leave=lambda s, c: not stay_in(s, c))

        def aim_error(s: SoccerSensors, ctx: Any) -> float | None:
            """Degrees between the wanted shot direction and the best kick holding the ball."""
            if not own_ball_ok(s, p["lost_confidence"]):
                return None
            ball = s.ball.position_robot
            assert ball is not None  # own_ball_ok checks it
            want = sk.shot_direction(s, ap, ball)
            errs = [abs(wrap(want - k.direction_robot)) for k in s.kicks if k.contains(ball, p["kick_stay_margin"])]
            return math.degrees(min(errs)) if errs else None

        self.goal_in_front = Threshold(
            "Goal In Front", aim_error, enter_below=p["align_enter_deg"], leave_above=p["align_leave_deg"]
        )

        @condition(name="Robot In Way")
        def robot_in_way(s: SoccerSensors, ctx: Any) -> bool:
            """No free direction: neither a shot at the goal nor a pass past the robot that blocks it."""
            if not own_ball_ok(s, p["lost_confidence"]):
                return False
            ball = s.ball.position_robot
            assert ball is not None  # own_ball_ok checks it
            return not self.aim(s, ball).free

        self.robot_in_way = robot_in_way
        both = self.goal_in_front & ~robot_in_way
        self.open_shot = Condition("Open Shot", both, both.latches)  # goal in front, nobody in the way

        def box_ball_distance(s: SoccerSensors, ctx: Any) -> float | None:
            """Distance to a ball in (or just outside) our penalty area; farther balls are infinitely far."""
            if not own_ball_ok(s, p["lost_confidence"]):
                return None
            bf = ball_field(s, p)
            if bf is not None and not _in_own_penalty_area(s, bf, 0.3):
                return math.inf
            return s.ball.distance

        self.goalie_clear = Threshold(
            "Ball In Box", box_ball_distance, enter_below=p["clear_enter"], leave_above=p["clear_leave"]
        )

        def goalie_lead(s: SoccerSensors, ctx: Any) -> float | None:
            """Seconds by which this robot reaches the ball before every field teammate (from their
            messages; a fallen one reports itself slow). None without a ball."""
            mine = time_to_ball(s, p)
            if mine is None:
                return None
            theirs = [m.time_to_ball_s for m in fresh_teammates(s, p["stale_s"]) if m.time_to_ball_s is not None]
            return (min(theirs) - mine) if theirs else math.inf

        # A goalie and an Attacker running at the same ball in the box met there and fell over each
        # other (the most teammate contacts in 600 s matches): the goalie clears only when it is
        # clearly first, and leaves the ball to a teammate that gets there first.
        self.goalie_first = Threshold(
            "Goalie First", goalie_lead, enter_above=p["first_enter_s"], leave_below=p["first_leave_s"]
        )
        self.goalie_may_clear = self.goalie_clear & self.goalie_first

        @condition(name="Shot On Goal")
        def shot_on_goal(s: SoccerSensors, ctx: Any) -> bool:
            pose = targets.block_pose(s, team_ctx)  # the team's parameters, not the role's
            return pose is not None and -s.ball.velocity_field[0] > p["block_speed"]

        self.shot_on_goal = shot_on_goal

        @condition(name="Ball Contested")
        def contested(s: SoccerSensors, ctx: Any) -> bool:
            """An opponent at the ball: whoever kicks first has it, so no time to line up."""
            if not own_ball_ok(s, p["lost_confidence"]):
                return False
            ball = s.ball.position_robot
            assert ball is not None  # own_ball_ok checks it
            return sk.opponent_near_ball(s, ball, p["contest_radius"])

        self.contested = contested

        @condition(name="Their Set Play")
        def their_set_play(s: SoccerSensors, ctx: Any) -> bool:
            """A kick-off, throw-in, corner or goal kick of the other team: keep away from the ball."""
            return s.game.set_play not in ("NONE", "DROPPED_BALL") and s.game.kicking_team_is_us is False

        self.their_set_play = their_set_play

        def dribble_lane(max_deg: float, max_goal_deg: float, max_m: float, clear: float):
            def test(s: SoccerSensors, ctx: Any) -> bool:
                if not own_ball_ok(s, p["lost_confidence"]):
                    return False
                ball, distance = s.ball.position_robot, s.ball.distance
                assert ball is not None and distance is not None  # own_ball_ok checks the ball's position
                if distance > max_m:
                    return False
                geo = sk.dribble_geometry(s, p, ball)
                if geo is None or abs(geo[0]) > math.radians(max_deg) or abs(geo[1]) > math.radians(max_goal_deg):
                    return False
                return not sk.opponent_near_ball(s, ball, clear, ahead_only=True)

            return test

        def opponent_on_ball(near_m: float, margin_m: float):
            def test(s: SoccerSensors, ctx: Any) -> bool:
                if not own_ball_ok(s, p["lost_confidence"]):
                    return False
                ball = s.ball.position_robot
                assert ball is not None  # own_ball_ok checks it
                mine = norm(ball)
                for ob in s.obstacles:
                    if ob.team_is_mine is True:
                        continue
                    d = math.hypot(ob.position_robot[0] - ball[0], ob.position_robot[1] - ball[1])
                    if d < near_m and d < mine - margin_m:
                        return True
                return False

            return test

        enter_on, stay_on = (
            opponent_on_ball(p["mark_enter_m"], p["mark_margin_m"]),
            opponent_on_ball(p["mark_leave_m"], 0.0),
        )
        self.opponent_on_ball = Hysteresis("Opponent On Ball", enter=enter_on, leave=lambda s, c: not stay_on(s, c))

        enter_lane = dribble_lane(
            p["dribble_enter_deg"], p["dribble_enter_deg"], p["dribble_enter_m"], p["dribble_clear_enter"]
        )
        # Leaving, the goal's direction has its own, wider limit: near the goal the goalie blocks the
        # middle and the aim moves to the far post, 50 deg and more off the line. Dropping the dribble
        # there kicked a 1 m ball at the goalie from 1.6 m out; the dribble turns to the open side.
        stay_lane = dribble_lane(
            p["dribble_leave_deg"], p["dribble_leave_goal_deg"], p["dribble_leave_m"], p["dribble_clear_leave"]
        )

        @condition(name="In Shot Range")
        def in_shot_range(s: SoccerSensors, ctx: Any) -> bool:
            """An open aim point in the goal near enough for the kick to reach it: shoot, before the
            goalie comes out to the dribbled ball."""
            if not own_ball_ok(s, p["lost_confidence"]):
                return False
            ball = s.ball.position_robot
            assert ball is not None  # own_ball_ok checks it
            aim = open_aim_robot(s, ball, p["shot_corridor"], p["shot_check_range"])
            return aim is not None and norm((aim[0] - ball[0], aim[1] - ball[1])) < p["shot_range_m"]

        self.in_shot_range = in_shot_range
        self.dribble_lane = Hysteresis("Dribble Lane", enter=enter_lane, leave=lambda s, c: not stay_lane(s, c))


def _in_own_penalty_area(s: SoccerSensors, b, margin: float) -> bool:
    f = s.field
    return b[0] < -f.half_length + f.penalty_area_length + margin and abs(b[1]) < f.penalty_area_half_width + margin


class _ParamsOnly:
    """Stands in for a ctx where a condition calls a target function with the team parameters."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.params = params


# --- roles -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Skills:
    """One team's skill definitions (shared by all roles, so each exists once in the tree)."""

    search: Behavior
    walk_to_ball: Behavior
    track_ball: Behavior
    avoid: Behavior
    line_up: Behavior
    kick: Behavior
    dribble: Behavior
    stand: Behavior
    aim: ShotAim  # the committed shot direction LineUp, KickBall and the transitions share


def make_skills(p: Mapping[str, Any]) -> Skills:
    avoid = sk.make_avoid_obstacle(p)
    aim = ShotAim(p)
    return Skills(
        search=sk.make_search_ball(p, avoid),
        walk_to_ball=sk.make_walk_to_ball(p),
        track_ball=sk.make_track_ball(p),
        avoid=avoid,
        line_up=sk.make_line_up(p, aim),
        kick=sk.make_kick_ball(p, aim),
        dribble=sk.make_dribble(p),
        stand=sk.make_stand(),
        aim=aim,
    )


def make_attacker(p: Mapping[str, Any], k: Skills, c: Conditions) -> Behavior:
    """Fig. 3: SearchBall -> ApproachBall -> LineUp -> Kick, on perceived ball and goal, plus
    Dribble: from ApproachBall, a ball at the feet with the goal ahead and no opponent near is
    walked toward the goal; an opponent closing in (or the ball lost from the feet) ends it; and
    MarkBall: an opponent already at the ball is not pushed into (two robots lining up at one
    ball fell over each other more than anything else) but marked from the goal side until the
    ball is free, or for at most ``mark_max_s``; and
    ChallengeBall: marked that long with the ball lying still for ``challenge_still_s`` in the
    opponents' goal area, the goalie there is not playing it (a stand-still team's goalie with
    the ball at its feet), so the Attacker plays it as a clearance does: approach, line up
    goal-ward and kick as soon as the ball is in a kick region, with no marking in between,
    until one kick is done (or ``challenge_max_s``). Anywhere on the field, or after the 5 s of
    marking alone, taking the ball on put two robots at one ball in default matches (falls per
    robot 1.4 -> 2.7, opponent contacts 21 -> 100 per 10 min, 300 s, seeds 0-3)."""
    kick_done = child_finished("KickBall")
    challenge = make_clear_ball(
        p, k, c, name="ChallengeBall", doc="Play a ball an opponent holds but does not play: kick it, contested"
    )
    give_way = Transition("GiveWay", c.their_set_play)
    walk_off = sk.make_walk_to_pose(p, "WalkClearOfSetPlay", targets.give_way_pose, "spacing")
    mark = sk.make_walk_to_pose(p, "WalkToMarkPose", targets.mark_pose, "attacker")
    return Behavior(
        "Attacker",
        [
            ControlState("SearchBall", activates=[k.search], transitions=[Transition("ApproachBall", c.ball_found)]),
            ControlState(
                "ApproachBall",
                activates=[k.walk_to_ball, k.track_ball, k.avoid],
                transitions=[
                    give_way,
                    Transition("SearchBall", c.ball_lost, hold=p["lost_hold"]),
                    Transition("MarkBall", c.opponent_on_ball, min_dwell=p["mark_again_after"]),
                    Transition("Dribble", c.dribble_lane),
                    Transition("LineUp", c.ball_close),
                ],
            ),
            ControlState(
                "MarkBall",
                activates=[mark, k.track_ball, k.avoid],
                transitions=[
                    give_way,
                    Transition("SearchBall", c.ball_lost, hold=p["lost_hold"]),
                    Transition("ApproachBall", ~c.opponent_on_ball, name="Ball Free"),
                    Transition("Challenge", after(p["mark_max_s"]) & c.ball_pinned, name="Held, Not Played"),
                    Transition("ApproachBall", after(p["mark_max_s"]), name="Marked Long"),
                ],
                doc="An opponent is at the ball first: stand goal-side of it rather than push into it",
            ),
            ControlState(
                "Challenge",
                activates=[challenge],
                transitions=[
                    give_way,
                    Transition("SearchBall", c.ball_lost, hold=p["lost_hold"]),
                    Transition("ApproachBall", kick_done, name="Challenged"),
                    Transition("ApproachBall", after(p["challenge_max_s"]), name="Challenged Long"),
                ],
                doc="The opponent at the ball has not played it: take it on",
            ),
            ControlState(
                "Dribble",
                activates=[k.dribble, k.track_ball, k.avoid],
                transitions=[
                    give_way,
                    Transition("SearchBall", c.ball_lost, hold=p["lost_hold"]),
                    Transition("LineUp", ~c.dribble_lane & c.ball_close, name="Lane Closed"),
                    Transition("LineUp", c.in_shot_range & c.ball_close, name="Shot Range"),
                    Transition("ApproachBall", ~c.dribble_lane, name="Lane Lost"),
                ],
            ),
            ControlState(
                "LineUp",
                activates=[k.line_up, k.track_ball],
                transitions=[
                    give_way,
                    Transition("SearchBall", c.ball_lost, hold=p["lost_hold"]),
                    Transition("ApproachBall", ~c.ball_close, name="Ball Far"),
                    Transition("Kick", c.ball_in_region & c.open_shot, name="Open Shot"),
                    Transition(
                        "Kick",
                        c.ball_in_region & c.goal_in_front,
                        name="Blocked Too Long",
                        hold=p["blocked_kick_after"],
                    ),
                    Transition("Kick", c.ball_in_region & c.contested, name="Contested", hold=p["contest_kick_after"]),
                    Transition("MarkBall", c.opponent_on_ball, hold=p["mark_lineup_hold"]),
                ],
            ),
            ControlState(
                "Kick",
                activates=[k.kick, k.track_ball],
                transitions=[
                    Transition("ApproachBall", kick_done & c.ball_found, name="Kick Done"),
                    Transition("SearchBall", kick_done, name="Kick Done, Ball Lost"),
                ],
            ),
            ControlState(
                "GiveWay",
                activates=[walk_off, k.track_ball, k.avoid],
                transitions=[Transition("ApproachBall", ~c.their_set_play, name="Set Play Over")],
                doc="The opponents' set play: stand clear of the ball until it is over",
            ),
        ],
        initial="SearchBall",
        params=pick(p, "attacker"),
        doc="Field Player - Attacker (Hurdus & Hong 2009, Fig. 3)",
    )


def make_clear_ball(
    p: Mapping[str, Any], k: Skills, c: Conditions, name: str = "ClearBall", doc: str = "Clear the ball upfield"
) -> Behavior:
    """Approach, line up toward the opponent goal and kick, open shot or not (a clearance)."""
    kick_done = child_finished("KickBall")
    return Behavior(
        name,
        [
            ControlState(
                "Approach",
                activates=[k.walk_to_ball, k.track_ball, k.avoid],
                transitions=[Transition("LineUp", c.ball_close)],
            ),
            ControlState(
                "LineUp",
                activates=[k.line_up, k.track_ball],
                transitions=[
                    Transition("Approach", ~c.ball_close, name="Ball Far"),
                    Transition("Kick", c.ball_in_region & c.goal_in_front, name="Lined Up"),
                    Transition("Kick", c.ball_in_region & c.contested, name="Contested", hold=p["contest_kick_after"]),
                ],
            ),
            ControlState(
                "Kick",
                activates=[k.kick, k.track_ball],
                transitions=[Transition("Approach", kick_done, name="Kick Done")],
            ),
        ],
        doc=doc,
    )


def make_supporter(p: Mapping[str, Any], k: Skills, c: Conditions) -> Behavior:
    walk = sk.make_walk_to_pose(
        p, "WalkToSupportPose", targets.support_pose, "supporter", "spacing", "roles", detour=clear_of_attacker
    )
    return Behavior(
        "Supporter",
        [
            ControlState("Support", activates=[walk, k.track_ball, k.avoid]),
        ],
        params=pick(p, "supporter"),
        doc="Stay behind and beside the ball for a rebound",
    )


def make_defender(p: Mapping[str, Any], k: Skills, c: Conditions) -> Behavior:
    """Holds the line from the ball to our goal; never goes for the ball (that is the Attacker's,
    and the role assignment makes the defender the Attacker when it is the nearest)."""
    walk = sk.make_walk_to_pose(
        p, "WalkToDefendPose", targets.defend_pose, "defender", "spacing", "roles", detour=clear_of_attacker
    )
    return Behavior(
        "Defender",
        [
            ControlState("Guard", activates=[walk, k.track_ball, k.avoid]),
        ],
        params=pick(p, "defender"),
        doc="Block the line from the ball to our goal, clear of the Attacker",
    )


def make_goalie(p: Mapping[str, Any], k: Skills, c: Conditions, clear: Behavior) -> Behavior:
    guard = sk.make_walk_to_pose(p, "WalkToGuardPose", targets.guard_pose, "goalie")
    block = sk.make_walk_to_pose({**p, "tolerance": 0.03}, "SideStepToBlock", targets.block_pose, "goalie")
    return Behavior(
        "Goalie",
        [
            ControlState(
                "Guard",
                activates=[guard, k.track_ball],
                transitions=[Transition("Block", c.shot_on_goal), Transition("Clear", c.goalie_may_clear)],
            ),
            ControlState(
                "Block",
                activates=[block, k.track_ball],
                transitions=[Transition("Guard", ~c.shot_on_goal, name="Shot Over", hold=0.5)],
            ),
            ControlState(
                "Clear",
                activates=[clear],
                transitions=[
                    Transition("Guard", ~c.goalie_clear, name="Ball Out Of Box"),
                    Transition("Guard", ~c.goalie_first, name="Teammate First"),
                ],
            ),
        ],
        params=pick(p, "goalie"),
        doc="Stay between ball and goal; block shots; clear balls in the box",
    )


def make_roles(p: Mapping[str, Any]) -> dict[str, Behavior]:
    """The default role behaviors for one team's parameters."""
    k = make_skills(p)
    c = Conditions(p, k.aim)
    clear = make_clear_ball(p, k, c)
    return {
        "Attacker": make_attacker(p, k, c),
        "Supporter": make_supporter(p, k, c),
        "Defender": make_defender(p, k, c),
        "Goalie": make_goalie(p, k, c, clear),
    }
