"""Game-state behaviors: READY walks to the formation, SET stands, penalized waits, fallen yields."""

import math

from behaviors.soccer import BallBelief, GameInfo, MotionInfo, PoseBelief, RobotId, SoccerSensors, build_soccer_robot


def at(phase, pose, number=2, **game):
    return SoccerSensors(
        me=RobotId(f"home_{number}", "home", number),
        pose=PoseBelief(*pose, confidence=0.9),
        game=GameInfo(phase=phase, **game),
    )


def test_ready_walks_toward_the_kickoff_formation():
    robot = build_soccer_robot()
    formation = robot.config.formation.ours[1]  # player 2, our kick-off
    pose = (-3.0, 2.0, 0.0)
    start = math.dist(pose[:2], formation)
    t = 0.0
    for _ in range(600):  # 30 s of READY, integrating the gait
        cmd = robot.tick(at("READY", pose, kicking_team_is_us=True), t)
        vx, vy, wz = cmd.gait
        c, s = math.cos(pose[2]), math.sin(pose[2])
        pose = (pose[0] + (c * vx - s * vy) * 0.05, pose[1] + (s * vx + c * vy) * 0.05, pose[2] + wz * 0.05)
        t += 0.05
    assert cmd.result.state_of("Game") == "Ready"
    assert math.dist(pose[:2], formation) < min(0.3, start / 5)


def test_formation_depends_on_who_kicks_off():
    robot = build_soccer_robot()
    ours = robot.tick(at("READY", (-3.0, 0.0, 0.0), kicking_team_is_us=True), 0.0)
    robot.reset()
    theirs = robot.tick(at("READY", (-3.0, 0.0, 0.0), kicking_team_is_us=False), 0.0)
    assert ours.gait[0] > 0.0 and theirs.gait[0] > 0.0
    assert robot.config.formation.ours[1] != robot.config.formation.theirs[1]


def test_set_stands_and_watches_playing_plays():
    robot = build_soccer_robot()
    ball = BallBelief(True, 1.0, (1.0, 0.5), seconds_since_seen=0.0)
    s = SoccerSensors(
        me=RobotId("home_2", "home", 2), ball=ball, pose=PoseBelief(-1, 0, 0, 0.9), game=GameInfo(phase="SET")
    )
    cmd = robot.tick(s, 0.0)
    assert cmd.result.state_of("Game") == "Set" and cmd.gait == (0.0, 0.0, 0.0)
    assert cmd.head.yaw > 0.3  # TrackBall, not the sweep
    cmd = robot.tick(SoccerSensors(me=s.me, ball=ball, pose=s.pose, game=GameInfo(phase="PLAYING")), 0.05)
    assert cmd.result.state_of("Game") == "Playing" and cmd.role == "Attacker"


def test_common_head_sweep_applies_when_nobody_tracks():
    robot = build_soccer_robot()
    yaws = []
    for i in range(120):
        cmd = robot.tick(at("PLAYING", (-1.0, 0.0, 0.0)), i * 0.05)
        yaws.append(cmd.head.yaw)
        owner = [c.behavior for c in cmd.result.fusion["head"].trace if c.outcome == "used"]
        assert owner == ["Game"]  # defined once, at the top
    assert max(yaws) > 1.0 and min(yaws) < -1.0  # sweeps across the pan range


def test_penalized_waits_then_resumes():
    robot = build_soccer_robot()
    cmd = robot.tick(at("PLAYING", (-1.0, 0.0, 0.0), penalized=True), 0.0)
    assert cmd.result.state_of("Game") == "Penalized" and cmd.gait == (0.0, 0.0, 0.0)
    assert cmd.message.penalized and cmd.role is None
    cmd = robot.tick(at("PLAYING", (-1.0, 0.0, 0.0)), 0.05)
    assert cmd.result.state_of("Game") == "Playing"


def test_fallen_robot_announces_it_and_plays_no_role():
    robot = build_soccer_robot()
    s = SoccerSensors(me=RobotId("home_2", "home", 2), motion=MotionInfo(state="fallen"))
    cmd = robot.tick(s, 0.0)
    assert cmd.result.state_of("Game") == "Fallen"
    assert cmd.message.fallen and cmd.role is None


def test_finished_and_initial_stand():
    robot = build_soccer_robot()
    for phase in ("INITIAL", "FINISHED"):
        cmd = robot.tick(at(phase, (-1.0, 0.0, 0.0)), 0.0 if phase == "INITIAL" else 0.05)
        assert cmd.gait == (0.0, 0.0, 0.0) and cmd.kick is None


def test_drill_robot_with_fixed_role_plays_attacker_even_as_player_one():
    import pytest

    robot = build_soccer_robot(role="Attacker")
    cmd = robot.tick(SoccerSensors(me=RobotId("home_1", "home", 1)), 0.0)
    assert cmd.role == "Attacker" and cmd.result.state_of("Attacker") == "SearchBall"
    assert build_soccer_robot().tick(SoccerSensors(me=RobotId("home_1", "home", 1)), 0.0).role == "Goalie"
    with pytest.raises(ValueError, match="fixed_role 'Striker'"):
        build_soccer_robot(role="Striker")


def _goalie_sees(ball_field, velocity_field):
    """Player 1 at its guard spot, PLAYING, seeing the ball at `ball_field` rolling at `velocity_field`."""
    pose = (-4.15, 0.0, 0.0)
    rel = (ball_field[0] - pose[0], ball_field[1] - pose[1])
    sensors = SoccerSensors(
        me=RobotId("home_1", "home", 1),
        pose=PoseBelief(*pose, confidence=0.9),
        game=GameInfo(phase="PLAYING"),
        ball=BallBelief(
            seen_recently=True,
            confidence=0.9,
            position_robot=rel,
            position_field=ball_field,
            velocity_field=velocity_field,
            seconds_since_seen=0.0,
        ),
    )
    return build_soccer_robot().tick(sensors, 0.0)


def test_the_goalie_blocks_a_shot_that_reaches_it_not_a_far_balls_velocity_noise():
    # A shot 1.2 m out at 1.2 m/s rolls ~1.4 m: it reaches the goalie's line.
    cmd = _goalie_sees((-3.0, 0.3), (-1.2, 0.0))
    assert cmd.result.state_of("Goalie") == "Block"
    # A ball 5 m out whose estimate says 0.4 m/s toward the goal (the camera's range noise there)
    # would stop 4.8 m short: the goalie keeps guarding.
    cmd = _goalie_sees((1.0, 0.3), (-0.4, 0.0))
    assert cmd.result.state_of("Goalie") == "Guard"
