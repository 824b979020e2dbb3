"""Closed loop against a 2-D kinematic world with camera-like sensing (FOV, range/bearing noise).

Not the MuJoCo drills (the matches engineer wires those), but the same criteria on the behavior
logic alone: score within 90 s in >= 9/10 seeds; reach the ball past a robot without contact.
"""

import math

from kinematic_world import KinematicWorld, run

from behaviors.soccer import build_soccer_robot


def test_drill_score_logic_scores_within_90s_in_9_of_10_seeds():
    goals = 0
    for seed in range(10):
        world = KinematicWorld(seed, robot=(-2.0, 1.0, 2.0), ball=(0.5, -0.5))  # ball starts unseen
        run(world, build_soccer_robot(), 90.0, until=KinematicWorld.goal_scored)
        goals += world.goal_scored()
    assert goals >= 9


def test_drill_avoid_logic_reaches_ball_without_contact():
    ok = 0
    for seed in range(10):
        world = KinematicWorld(seed, robot=(-2.0, 0.0, 0.0), ball=(0.5, 0.05), obstacles=[(-0.8, 0.02 * (seed - 5))])

        def reached(w):
            return math.hypot(w.robot[0] - w.ball[0], w.robot[1] - w.ball[1]) < 0.3

        run(world, build_soccer_robot(), 60.0, until=reached)
        ok += reached(world) and world.min_obstacle_distance > 0.35  # two 0.15 m robots + margin
    assert ok >= 9


def test_without_avoid_obstacle_the_robot_walks_into_the_obstacle():
    """The detour comes from AvoidObstacle: the same run with it silenced collides."""
    from behaviors.soccer.robot import build_hierarchy
    from behaviors.soccer.actuators import actuator_set
    from behaviors.soccer import SoccerRobot, TeamConfig
    from behaviors import HSM

    cfg = TeamConfig().replace("avoid", radius=0.01)
    robot = SoccerRobot(HSM(build_hierarchy(cfg), actuator_set(cfg)), cfg)
    world = KinematicWorld(0, robot=(-2.0, 0.0, 0.0), ball=(0.5, 0.05), obstacles=[(-0.8, 0.0)])
    run(world, robot, 30.0)
    assert world.min_obstacle_distance < 0.2
