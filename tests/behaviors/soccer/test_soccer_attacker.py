"""The Fig. 3 attacker on fake sensors: its path, parallel sub-behaviors, fusion of gait and kick."""

import dataclasses
import math

from behaviors.soccer import (
    BallBelief,
    GoalBelief,
    MotionInfo,
    Obstacle,
    PoseBelief,
    RobotId,
    SoccerSensors,
    build_soccer_robot,
)
from behaviors.soccer.sensors import DEFAULT_KICKS

ME = RobotId("home_2", "home", 2)
POSE = PoseBelief(-1.0, 0.0, 0.0, 0.9)  # facing the opponent goal
BEFORE_GOAL = PoseBelief(3.3, 0.0, 0.0, 0.9)  # 1.2 m before it: a ball 0.3-0.5 m ahead is in its goal area


def ball_at(x, y, seen=True):
    return BallBelief(
        seen_recently=seen,
        confidence=1.0 if seen else 0.0,
        position_robot=(x, y),
        seconds_since_seen=0.0 if seen else 5.0,
    )


def snap(now, ball=None, obstacles=(), motion=MotionInfo()):
    return SoccerSensors(now=now, me=ME, pose=POSE, ball=ball or BallBelief(), obstacles=obstacles, motion=motion)


def test_attacker_path_search_approach_lineup_kick():
    robot = build_soccer_robot()
    t = 0.0
    states, cmd = [], None

    def tick(s):
        nonlocal t, cmd
        cmd = robot.tick(s, t)
        states.append(cmd.result.state_of("Attacker"))
        t += 0.05
        return cmd

    for _ in range(10):
        tick(snap(t))  # no ball: search, head sweeps
    assert states[-1] == "SearchBall"
    assert cmd.gait[2] == 0.0 or abs(cmd.gait[0]) < 1e-9
    tick(snap(t, ball_at(1.5, 0.3)))  # ball found
    cmd = tick(snap(t, ball_at(1.5, 0.3)))
    assert states[-1] == "ApproachBall"
    # WalkToBall, TrackBall and AvoidObstacle run in parallel under ApproachBall
    rec = cmd.result.record("Attacker")
    assert set(rec.children) >= {"WalkToBall", "TrackBall", "AvoidObstacle"}
    assert cmd.gait[0] > 0.1 and cmd.head.yaw > 0.1  # walking and looking at the ball
    # An opponent 0.9 m beyond the ball: too near to dribble past, too far to contest the ball
    near = (Obstacle((1.0, 0.6), team_is_mine=False),)
    tick(snap(t, ball_at(0.3, 0.04), obstacles=near))  # Ball Close
    assert states[-1] == "LineUp"
    for _ in range(3):
        cmd = tick(snap(t, ball_at(0.15, 0.05), obstacles=near))  # in forward_left's region, goal ahead
    assert states[-1] == "Kick"
    cmd = tick(snap(t, ball_at(0.15, 0.05), obstacles=near))
    assert cmd.kick == "forward_left"
    assert cmd.result.fusion["kick"].detail["tally"]["forward_left"] > 0


def test_a_ball_at_the_feet_with_the_goal_ahead_is_dribbled_until_an_opponent_closes_in():
    robot = build_soccer_robot()
    t, states, cmd = 0.0, [], None
    for ball in (ball_at(1.0, 0.0), ball_at(1.0, 0.0), ball_at(0.3, 0.02), ball_at(0.25, 0.02)):
        cmd = robot.tick(snap(t, ball), t)
        states.append(cmd.result.state_of("Attacker"))
        t += 0.05
    assert states[-1] == "Dribble"
    assert {"DribbleBall", "TrackBall", "AvoidObstacle"} <= set(cmd.result.record("Attacker").children)
    assert cmd.gait[0] > 0.1 and abs(cmd.gait[2]) < 0.1  # walking the ball straight at the goal
    # the ball off to the left: the dribble side-steps after it
    assert robot.tick(snap(t, ball_at(0.25, 0.05)), t).gait[1] > 0.03
    t += 0.05
    closing = (Obstacle((0.6, 0.1), team_is_mine=False),)  # 0.35 m beyond the ball
    for _ in range(3):
        cmd = robot.tick(snap(t, ball_at(0.25, 0.02), obstacles=closing), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "LineUp"


def test_ball_lost_needs_hold_before_searching():
    robot = build_soccer_robot()
    t = 0.0
    for _ in range(3):
        robot.tick(snap(t, ball_at(2.0, 0.0)), t)
        t += 0.05
    assert robot.tick(snap(t, ball_at(2.0, 0.0)), t).result.state_of("Attacker") == "ApproachBall"
    t += 0.05
    # half a second unseen: still approaching (noise-robust); more than lost_hold: search
    for _ in range(10):
        cmd = robot.tick(snap(t, ball_at(2.0, 0.0, seen=False)), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "ApproachBall"
    for _ in range(15):
        cmd = robot.tick(snap(t, ball_at(2.0, 0.0, seen=False)), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "SearchBall"


def test_walk_to_ball_plus_avoid_obstacle_is_a_detour():
    robot = build_soccer_robot()
    ball = ball_at(2.0, 0.0)
    free = [robot.tick(snap(i * 0.05, ball), i * 0.05) for i in range(4)][-1]
    robot = build_soccer_robot()
    blocked = [robot.tick(snap(i * 0.05, ball, obstacles=(Obstacle((0.5, 0.05)),)), i * 0.05) for i in range(4)][-1]
    assert blocked.result.state_of("Attacker") == "ApproachBall"
    trace = {c.behavior: c for c in blocked.result.fusion["gait"].trace}
    assert trace["WalkToBall"].outcome == "used" and trace["AvoidObstacle"].outcome == "used"
    assert abs(free.gait[1]) < 0.01
    assert blocked.gait[1] < -0.03  # obstacle slightly left: sidestep right around it
    assert blocked.gait[0] < free.gait[0]  # and slow down


def test_robots_either_side_of_the_way_do_not_hold_the_attacker_back():
    """Two robots ahead, one each side of the walking lane: their pushes back added up and held an
    Attacker 0.5 m short of them for 35 s. Beside the lane they only push sideways."""
    robot = build_soccer_robot()
    gate = (Obstacle((0.4, 0.34), team_is_mine=False), Obstacle((0.45, -0.32), team_is_mine=False))
    cmd = [robot.tick(snap(i * 0.05, ball_at(1.2, 0.0), obstacles=gate), i * 0.05) for i in range(4)][-1]
    assert cmd.result.state_of("Attacker") == "ApproachBall"
    trace = {c.behavior: c for c in cmd.result.fusion["gait"].trace}
    assert trace["AvoidObstacle"].outcome == "used"
    assert cmd.gait[0] > 0.1  # still walking on between them


def test_kick_vote_picks_the_kick_whose_region_holds_the_ball():
    for region in DEFAULT_KICKS:
        robot = build_soccer_robot()
        cx, cy = region.centre_robot
        # shooting in the kick's direction: put the goal there
        goal = GoalBelief(source="posts", bearing_robot=region.direction_robot, distance=3.0)
        s = SoccerSensors(now=0.0, me=ME, pose=PoseBelief(confidence=0.0), ball=ball_at(cx, cy), goal=goal)
        from behaviors.soccer.skills import kick_votes

        class Ctx:  # kick_votes is a plain policy: call it with the KickBall params
            params = robot.hsm.behaviors["KickBall"].params

        votes = kick_votes(s, Ctx)
        assert max(votes, key=votes.get) == region.name, (region.name, votes)


def test_no_kick_request_while_ball_outside_every_region():
    from behaviors.soccer.skills import kick_votes

    robot = build_soccer_robot()

    class Ctx:
        params = robot.hsm.behaviors["KickBall"].params

    assert kick_votes(snap(0.0, ball_at(0.5, 0.0)), Ctx) is None


def test_a_ball_stopped_just_beyond_the_regions_is_shuffled_in_before_the_kick():
    """The walk takes a step to stop: KickBall steps toward a ball left just outside every region,
    holds still once a kick can take it, and never walks while the robot is still stopping."""
    from behaviors.soccer.skills import settle_ball

    robot = build_soccer_robot()

    class Ctx:
        params = robot.hsm.behaviors["KickBall"].params

    far = max(r.x_max for r in DEFAULT_KICKS) + 0.02
    standing, walking = MotionInfo(state="standing"), MotionInfo(state="walking")
    vx, vy, wz = settle_ball(snap(0.0, ball_at(far, 0.0), motion=standing), Ctx)
    assert vx > 0.0 and wz == 0.0
    cx, cy = DEFAULT_KICKS[0].centre_robot
    assert settle_ball(snap(0.0, ball_at(cx, cy), motion=standing), Ctx) == (0.0, 0.0, 0.0)
    assert settle_ball(snap(0.0, ball_at(far, 0.0), motion=walking), Ctx) == (0.0, 0.0, 0.0)


def test_open_shot_blocked_by_robot_in_the_way_delays_the_kick():
    robot = build_soccer_robot()
    t = 0.0
    # Robots all round: no shot at the goal and no free direction to pass the ball into either.
    wall = tuple(
        Obstacle((0.15 + 0.9 * math.cos(a), 0.05 + 0.9 * math.sin(a)))
        for a in [math.radians(d) for d in range(-180, 180, 15)]
    )
    for _ in range(30):
        cmd = robot.tick(snap(t, ball_at(0.15, 0.05), obstacles=wall), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "LineUp"  # no Open Shot: wait
    for _ in range(100):  # but not forever
        cmd = robot.tick(snap(t, ball_at(0.15, 0.05), obstacles=wall), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "Kick"


def test_lineup_tolerates_range_and_bearing_noise():
    import random

    rng = random.Random(3)
    robot = build_soccer_robot()
    t, flips, last = 0.0, 0, None
    for _ in range(200):
        d = 0.55 * (1 + rng.gauss(0, 0.05))
        b = math.radians(rng.gauss(0, 2.0))
        cmd = robot.tick(snap(t, ball_at(d * math.cos(b), d * math.sin(b))), t)
        st = cmd.result.state_of("Attacker")
        if last is not None and st != last:
            flips += 1
        last, t = st, t + 0.05
    assert flips <= 2  # search->approach at most once more: no ApproachBall/LineUp chatter


def test_a_blocked_shot_is_aimed_past_the_blocker_not_into_it():
    from behaviors.soccer.skills import shot_direction
    from behaviors.soccer.team_config import TeamConfig
    from behaviors.soccer.robot import flat_params

    blocker = (Obstacle((0.6, 0.05)),)
    s = snap(0.0, ball_at(0.15, 0.05), obstacles=blocker)
    p = flat_params(TeamConfig())
    free = shot_direction(s, p, (0.15, 0.05))
    assert abs(free) >= math.radians(20)  # not straight into the robot ahead
    assert abs(free) <= math.radians(80)  # but as near the goal's direction as is free
    assert abs(shot_direction(snap(0.0, ball_at(0.15, 0.05)), p, (0.15, 0.05))) < math.radians(5)


def _params():
    from behaviors.soccer.robot import flat_params
    from behaviors.soccer.team_config import TeamConfig

    return flat_params(TeamConfig())


def test_a_ball_at_a_robots_feet_is_kicked_out_sideways_with_a_side_kick():
    from behaviors.soccer.skills import choose_kick, shot_direction

    ball = (0.14, 0.05)
    feet = (Obstacle((0.36, 0.05)),)  # a robot standing just beyond the ball, toward the goal
    s = snap(0.0, ball_at(*ball), obstacles=feet)
    want = shot_direction(s, _params(), ball)
    assert math.radians(80) <= abs(want) <= math.radians(110)  # out past its feet, not into them
    assert choose_kick(s, ball, want).name.startswith("side_")


def test_a_robot_behind_the_ball_does_not_block_the_shot():
    from behaviors.soccer.world import shot_blocked

    s = snap(0.0, obstacles=(Obstacle((-0.1, 0.05)),))
    assert not shot_blocked(s, (0.15, 0.05), (3.0, 0.05), 0.25, 2.5)
    s = snap(0.0, obstacles=(Obstacle((1.0, 0.1)),))
    assert shot_blocked(s, (0.15, 0.05), (3.0, 0.05), 0.25, 2.5)


def test_the_pass_past_a_blocker_holds_while_the_blocker_is_out_of_view():
    from behaviors.soccer.aim import AIM_MEMORY_S, ShotAim

    aim = ShotAim(_params())
    ball = (0.15, 0.05)
    blocked = snap(0.0, ball_at(*ball), obstacles=(Obstacle((0.6, 0.05)),))
    first = aim(blocked, ball)
    assert first.kind == "pass" and abs(first.direction) >= math.radians(20)
    t = 0.05
    while t < AIM_MEMORY_S - 0.1:  # the head looks away: nobody seen
        later = aim(snap(t, ball_at(*ball)), ball)
        assert later.kind == "pass" and abs(later.direction - first.direction) < 1e-9
        t += 0.05
    assert aim(snap(AIM_MEMORY_S + 0.1, ball_at(*ball)), ball).kind == "goal"  # then it lapses


def test_the_pass_side_does_not_flip_with_noise_in_the_blockers_position():
    import random
    from behaviors.soccer.aim import ShotAim

    rng = random.Random(5)
    aim = ShotAim(_params())
    ball = (0.15, 0.0)
    sides = set()
    for i in range(100):
        blocker = Obstacle((0.9 + rng.gauss(0, 0.03), rng.gauss(0, 0.05)))
        a = aim(snap(0.05 * i, ball_at(*ball), obstacles=(blocker,)), ball)
        sides.add(math.copysign(1.0, a.direction))
    assert len(sides) == 1


def test_a_fresh_aim_flips_sides_with_that_noise():
    """The reason for ShotAim: decided afresh, the same noise flips the pass from side to side."""
    import random
    from behaviors.soccer.skills import shot_direction

    rng = random.Random(5)
    p, ball, sides = _params(), (0.15, 0.0), set()
    for i in range(100):
        blocker = Obstacle((0.9 + rng.gauss(0, 0.03), rng.gauss(0, 0.05)))
        sides.add(math.copysign(1.0, shot_direction(snap(0.05 * i, ball_at(*ball), obstacles=(blocker,)), p, ball)))
    assert len(sides) == 2


def test_a_ball_on_the_goal_line_is_aimed_into_the_net_not_along_the_line():
    from behaviors.soccer.skills import shot_direction

    ball = (0.15, -0.3)  # the robot at (4.3, 0.8) facing +x: the ball at (4.45, 0.5)
    s = SoccerSensors(now=0.0, me=ME, pose=PoseBelief(4.3, 0.8, 0.0, 0.9), ball=ball_at(*ball))
    want = shot_direction(s, _params(), ball)
    along_the_line = math.atan2(0.0 - 0.5, 4.5 - 4.45)  # toward the centre of the mouth
    assert abs(along_the_line) > math.radians(80)
    assert abs(want) < math.radians(60)


def test_lining_up_never_steps_into_a_touching_robot():
    """Both robots at one ball shuffled into each other and one tipped over: the line-up drops the
    part of its gait that walks into a robot it touches, and keeps the rest."""
    from behaviors.soccer.skills import OWN_RADIUS, yield_to_robots

    touching = Obstacle((OWN_RADIUS + 0.15, 0.0), team_is_mine=False)
    s = snap(0.0, ball_at(0.15, 0.0), obstacles=(touching,))
    assert yield_to_robots(s, (0.1, 0.05, 0.3), 0.03, 2.5) == (0.0, 0.05, 0.3)
    assert yield_to_robots(s, (-0.1, 0.0, 0.0), 0.03, 2.5) == (-0.1, 0.0, 0.0)  # backing off stays
    apart = snap(0.0, ball_at(0.15, 0.0), obstacles=(Obstacle((0.6, 0.0), team_is_mine=False),))
    assert yield_to_robots(apart, (0.1, 0.0, 0.0), 0.03, 2.5) == (0.1, 0.0, 0.0)


def test_a_contested_line_up_the_opponent_blocks_turns_a_pinned_ball_into_a_free_kick():
    """A ball pinned between a standing goalie and the goal line (stand-still team, seed 2): every
    forward kick needs a side-step into the goalie, which the yield cancels, and the Attacker stood
    beside the ball for 80 s. Once the ball has lain still that long it turns instead, to bring the
    ball before a forward kick that the turn leaves clear of the goalie; with room to shuffle, it
    shuffles; at a ball in play it yields and waits."""
    from behaviors.soccer.skills import contested_line_up

    robot = build_soccer_robot()
    params = robot.hsm.behaviors["LineUpForKick"].params
    ball = (0.147, -0.114)  # front right, at the foot
    goalie = Obstacle((0.08, -0.32), team_is_mine=False)  # touching, on that side

    def at_goal(ball_belief, *robots):
        return dataclasses.replace(snap(0.0, ball_belief, obstacles=robots), pose=BEFORE_GOAL)

    played = contested_line_up(at_goal(ball_at(*ball), goalie), params, ball)
    assert played[2] == 0.0  # a ball in play: yield and wait
    pinned = dataclasses.replace(ball_at(*ball), seconds_still=20.0)
    vx, vy, wz = contested_line_up(at_goal(pinned, goalie), params, ball)
    gx, gy = goalie.position_robot
    assert wz < -0.1 and vx * gx + vy * gy <= 1e-9  # turns right, never steps into it
    beyond = Obstacle((0.45, -0.2), team_is_mine=False)  # at the ball, but not in the way
    vx, vy, wz = contested_line_up(at_goal(pinned, beyond), params, ball)
    assert wz == 0.0 and vy < 0.0  # shuffles the ball into a region


def test_lining_up_yields_to_a_lying_teammate_the_camera_does_not_show():
    """With camera perception an Attacker lined up beside a teammate lying at the ball, which it
    did not see as a robot, and both fell: the yield counts the teammate from its message, with
    a lying robot's footprint."""
    from behaviors.soccer import TeammateInfo
    from behaviors.soccer.skills import yield_to_robots

    lying = TeammateInfo(
        "home_3", 3, pose_field=(-0.55, 0.0, 0.0), pose_confidence=0.9, fallen=True, age_s=0.2
    )  # 0.45 m ahead of the robot at (-1, 0)
    s = SoccerSensors(now=0.0, me=ME, pose=POSE, ball=ball_at(0.15, 0.0), team=(lying,))
    assert yield_to_robots(s, (0.1, 0.0, 0.2), 0.03, 2.5) == (0.0, 0.0, 0.2)
    standing = TeammateInfo("home_3", 3, pose_field=(-0.55, 0.0, 0.0), pose_confidence=0.9, age_s=0.2)
    s = SoccerSensors(now=0.0, me=ME, pose=POSE, ball=ball_at(0.15, 0.0), team=(standing,))
    assert yield_to_robots(s, (0.1, 0.0, 0.2), 0.03, 2.5) == (0.1, 0.0, 0.2)  # 0.15 m between footprints


def test_goalie_leaves_a_ball_in_its_box_to_a_teammate_that_gets_there_first():
    """A goalie and an Attacker running at one ball in the box met there and fell over each other:
    the goalie clears only when it is clearly first at the ball."""
    from behaviors.soccer import TeammateInfo

    me = RobotId("home_1", "home", 1)
    keeper = PoseBelief(-4.1, 0.0, 0.0, 0.9)

    def goalie_state(team):
        robot = build_soccer_robot()
        for i in range(20):
            s = SoccerSensors(now=0.05 * i, me=me, pose=keeper, ball=ball_at(0.4, 0.0), team=team)
            cmd = robot.tick(s, 0.05 * i)
        assert cmd.role == "Goalie"
        return cmd.result.state_of("Goalie")

    assert goalie_state(()) == "Clear"
    attacker = TeammateInfo(
        "home_2",
        2,
        pose_field=(-3.8, 0.3, 0.0),
        pose_confidence=0.9,
        ball_field=(-3.6, 0.0),
        ball_confidence=1.0,
        time_to_ball_s=0.5,
        role="Attacker",
    )
    assert goalie_state((attacker,)) == "Guard"


def test_an_opponent_first_at_the_ball_is_marked_from_the_goal_side_not_pushed_into():
    robot = build_soccer_robot()
    t, states, cmd = 0.0, [], None
    on_ball = (Obstacle((1.15, 0.0), team_is_mine=False),)  # its feet at the ball, 1 m ahead
    for _ in range(60):  # 3 s: approach first, then mark
        cmd = robot.tick(snap(t, ball_at(1.0, 0.0), obstacles=on_ball), t)
        states.append(cmd.result.state_of("Attacker"))
        t += 0.05
    assert "ApproachBall" in states and states[-1] == "MarkBall"
    assert "WalkToMarkPose" in cmd.result.record("Attacker").children
    assert cmd.gait[0] > 0.0  # toward the goal side of the ball, 0.6 m off
    away = (Obstacle((2.0, 0.8), team_is_mine=False),)  # the ball is free again
    cmd = robot.tick(snap(t, ball_at(1.0, 0.0), obstacles=away), t)
    assert cmd.result.state_of("Attacker") == "ApproachBall"


def test_an_opponent_that_holds_the_ball_without_playing_it_is_taken_on_after_the_marking():
    """A stand-still goalie with the ball at its feet was marked for 5 s, approached, marked again
    from LineUp after 1 s, and so on for two minutes (stand-still team, seeds 2 and 5). Once the
    ball has lain still for `challenge_still_s` while marked, the Attacker takes it on
    (ChallengeBall: approach, line up, kick it contested) with no marking in between, and is back
    to its Fig. 3 path once that kick is done. An opponent that plays the ball is only marked."""

    def states_over(seconds, rest_of_t, pose=BEFORE_GOAL):
        robot, t, states = build_soccer_robot(), 0.0, []
        at_ball = (Obstacle((0.65, 0.05), team_is_mine=False),)  # its feet at the ball, 0.5 m ahead
        while t < seconds:
            ball = dataclasses.replace(ball_at(0.5, 0.0), seconds_still=rest_of_t(t))
            cmd = robot.tick(dataclasses.replace(snap(t, ball, obstacles=at_ball), pose=pose), t)
            states.append(cmd.result.state_of("Attacker"))
            t += 0.05
        return robot, t, states, cmd

    played = states_over(25.0, lambda t: t % 4.0)  # the opponent moves it every 4 s
    assert "MarkBall" in played[2] and "Challenge" not in played[2]
    midfield = states_over(25.0, lambda t: t, pose=POSE)  # a still ball at midfield: a pile-up
    assert "MarkBall" in midfield[2] and "Challenge" not in midfield[2]
    robot, t, states, cmd = states_over(16.0, lambda t: t)  # it lies where it is
    first = states.index("Challenge")
    assert "MarkBall" in states[:first] and "ApproachBall" in states[states.index("MarkBall") : first]
    assert first * 0.05 >= 12.0  # lain still for challenge_still_s
    assert "ChallengeBall" in cmd.result.record("Attacker").children
    on_ball = (Obstacle((0.2, 0.3), team_is_mine=False),)  # beside the ball, not before the kick
    lined = dataclasses.replace(
        snap(t, ball_at(0.15, -0.05), obstacles=on_ball), pose=BEFORE_GOAL
    )  # in the right foot's forward region
    for _ in range(int(2.0 / 0.05)):
        cmd = robot.tick(lined, t)
        t += 0.05
        if cmd.kick is not None:
            break
    assert cmd.result.state_of("Attacker") == "Challenge" and cmd.kick == "forward_right"
    kicking = dataclasses.replace(lined, motion=MotionInfo(state="kicking", current_kick="forward_right"))
    done = dataclasses.replace(
        snap(t, ball_at(1.2, 0.0), motion=MotionInfo(state="standing", last_kick_done="forward_right")),
        pose=BEFORE_GOAL,
    )
    for s in [kicking] * 6 + [done] * 3:
        cmd = robot.tick(s, t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "ApproachBall"


def test_lining_up_at_a_ball_behind_turns_to_it_instead_of_backing_into_it():
    """Shuffling a ball behind the robot into a kick region walked backward into it: the robot
    pushed the ball toward its own goal with its heels for up to a minute. It turns to the ball
    on the spot (stepping off it when the ball is at its heels) and lines up once it is ahead."""
    robot = build_soccer_robot()
    t, cmd = 0.0, None
    for _ in range(10):  # approach, then Ball Close
        cmd = robot.tick(snap(t, ball_at(0.3, 0.2)), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "LineUp"
    for ball in ((-0.12, 0.1), (0.05, 0.25), (0.05, 0.05)):  # behind, then beside: still turning
        cmd = robot.tick(snap(t, ball_at(*ball)), t)
        t += 0.05
        assert cmd.result.state_of("Attacker") == "LineUp"
        assert cmd.gait[0] >= 0.0  # never backward into it
        assert cmd.gait[2] > 0.1  # turning toward the ball (on its left)
    assert cmd.gait[0] > 0.0  # at the heels: stepping off it while turning
    cmd = robot.tick(snap(t, ball_at(0.35, 0.05)), t)  # ahead again: the usual line-up
    assert cmd.gait[0] > 0.0 and abs(cmd.gait[2]) < 0.5


def _dribbling_robot(pose):
    """A robot that has just started dribbling a ball at its feet, at ``pose``, facing the goal."""
    robot = build_soccer_robot()
    t, cmd = 0.0, None
    for ball in (ball_at(1.0, 0.0), ball_at(1.0, 0.0), ball_at(0.3, 0.02), ball_at(0.25, 0.02)):
        cmd = robot.tick(SoccerSensors(now=t, me=ME, pose=pose, ball=ball), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "Dribble"
    return robot, t


def test_a_dribble_turns_to_a_goal_far_off_its_line_instead_of_kicking_from_afar():
    """Near the goal the aim moves to the side the goalie leaves open, 50 deg and more off the
    dribble's line; dropping the dribble there kicked a 1 m ball at the goalie from 1.6 m out."""
    robot, t = _dribbling_robot(PoseBelief(1.0, 0.0, 0.0, 0.9))
    turned = PoseBelief(1.0, 0.0, 1.0, 0.9)  # the goal 57 deg to the right
    for _ in range(5):
        cmd = robot.tick(SoccerSensors(now=t, me=ME, pose=turned, ball=ball_at(0.25, 0.02)), t)
        t += 0.05
    assert cmd.result.state_of("Attacker") == "Dribble"
    assert cmd.gait[2] < -0.1  # turning to it with the ball
    behind = PoseBelief(1.0, 0.0, 1.8, 0.9)  # the goal 103 deg off: that is no dribble
    cmd = robot.tick(SoccerSensors(now=t, me=ME, pose=behind, ball=ball_at(0.25, 0.02)), t)
    assert cmd.result.state_of("Attacker") == "LineUp"


def test_a_dribble_into_shot_range_lines_up_the_shot():
    robot, t = _dribbling_robot(PoseBelief(1.5, 0.0, 0.0, 0.9))
    far = robot.tick(SoccerSensors(now=t, me=ME, pose=PoseBelief(2.5, 0.0, 0.0, 0.9), ball=ball_at(0.25, 0.02)), t)
    assert far.result.state_of("Attacker") == "Dribble"  # 2 m from the aim point: walk on
    near = PoseBelief(3.3, 0.0, 0.0, 0.9)  # the aim point 1.25 m from the ball
    cmd = robot.tick(SoccerSensors(now=t + 0.05, me=ME, pose=near, ball=ball_at(0.25, 0.02)), t + 0.05)
    assert cmd.result.state_of("Attacker") == "LineUp"
