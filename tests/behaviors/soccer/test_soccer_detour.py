"""The Supporter's and Defender's walk goes round the Attacker's lane, not through it (detour.py)."""

import math

import pytest

from behaviors.soccer import BallBelief, GameInfo, MotionInfo, PoseBelief, RobotId, SoccerSensors, TeammateInfo
from behaviors.soccer import build_soccer_robot
from behaviors.soccer.detour import around_lane
from behaviors.soccer.geometry import distance_to_segment
from behaviors.soccer.geometry import field_to_robot, wrap

# Seed 2 of session 22's own-sensor matches, in the away team's field frame: the ball near its
# own goal, the Attacker coming to it from the goal side, the Defender back from midfield.
BALL = (-2.45, -1.30)
ATTACKER = (-3.0, -0.86, 0.0)


def walk_point(start, target, lane, steps=400, step=0.05):
    """A point robot that walks ``step`` toward the detour's next point each step."""
    p, closest = start, math.inf
    for _ in range(steps):
        via = around_lane(p, target, lane[0], lane[1], 0.7)
        dx, dy = via[0] - p[0], via[1] - p[1]
        d = math.hypot(dx, dy)
        if d < step:
            p = via
        else:
            p = (p[0] + dx / d * step, p[1] + dy / d * step)
        closest = min(closest, distance_to_segment(p, *lane))
        if math.dist(p, target) < 1e-6:
            break
    return p, closest


def test_the_way_round_the_lane_keeps_out_of_it_and_arrives():
    lane = (ATTACKER[:2], BALL)
    target = (-4.0, -0.55)  # behind the Attacker, as keep_clear puts the Defender there
    start = (-1.3, -0.06)
    straight = min(
        distance_to_segment(
            (start[0] + (target[0] - start[0]) * i / 50, start[1] + (target[1] - start[1]) * i / 50), *lane
        )
        for i in range(51)
    )
    assert straight < 0.5  # the straight walk goes deep into the Attacker's lane
    end, closest = walk_point(start, target, lane)
    assert math.dist(end, target) < 1e-6
    assert closest >= 0.65


def test_a_robot_in_the_lane_steps_out_before_it_walks_on():
    lane = ((1.0, 0.0), (3.0, 0.0))  # Attacker at x = 1, ball at x = 3
    end, closest = walk_point((2.0, 0.2), (0.0, 0.3), lane)  # target behind the Attacker
    assert math.dist(end, (0.0, 0.3)) < 1e-6
    # It never went nearer the lane than it started, and never crossed it.
    assert closest >= 0.2 - 1e-9


def test_a_clear_way_is_the_straight_one():
    lane = ((1.0, 0.0), (3.0, 0.0))
    assert around_lane((-1.0, 2.0), (-2.0, 1.0), *lane, 0.7) == (-2.0, 1.0)


def _defender_sensors(pose, t):
    rel = field_to_robot(pose, BALL)
    attacker = TeammateInfo("away_2", 2, ATTACKER, 0.9, BALL, 0.9, 1.0, "Attacker", age_s=0.1)
    return SoccerSensors(
        now=t,
        me=RobotId("away_3", "away", 3),
        ball=BallBelief(True, 1.0, rel, BALL, seconds_since_seen=0.0),
        pose=PoseBelief(*pose, confidence=0.9),
        team=(attacker,),
        game=GameInfo(),
        motion=MotionInfo(state="walking"),
    )


@pytest.mark.parametrize("start", [(-2.0, -0.9), (-1.8, -1.6)])
def test_a_defender_walking_back_to_its_pose_does_not_walk_into_its_attacker(start):
    """Straight there (AvoidObstacle alone) it passed 0.40 m from the Attacker's centre."""
    robot = build_soccer_robot(role="Defender")
    (x, y), yaw = start, math.pi
    closest, dt = math.inf, 0.1
    for i in range(600):
        cmd = robot.tick(_defender_sensors((x, y, yaw), i * dt), i * dt)
        vx, vy, wz = cmd.gait
        x += (vx * math.cos(yaw) - vy * math.sin(yaw)) * dt
        y += (vx * math.sin(yaw) + vy * math.cos(yaw)) * dt
        yaw = wrap(yaw + wz * dt)
        closest = min(closest, math.dist((x, y), ATTACKER[:2]))
    assert closest > 0.6, f"came within {closest:.2f} m of the Attacker"
    assert x < ATTACKER[0] and math.dist((x, y), ATTACKER[:2]) > 0.9  # and got to its place beyond it
