"""A ball on our own goal line is played out along it, never into the goal (world.own_line_clearance,
skills.into_own_goal). In ten 600 s default matches both goals were the home goalie's: clearing a
ball 0.1-0.2 m from its line, it walked round the ball to line up toward the far goal and pushed it in."""

import math

import pytest

from kinematic_world import KinematicWorld, run

from behaviors.soccer import build_soccer_robot

LINE_X, POST_Y, BALL_R = -4.5, 1.3, 0.0725


def _own_goal(before, after):
    """The ball's straight move from ``before`` to ``after`` crossed our goal line between the posts."""
    (x0, y0), (x1, y1) = before, after
    if x1 >= LINE_X - BALL_R or x0 <= LINE_X:
        return False
    y = y0 + (y1 - y0) * (LINE_X - x0) / (x1 - x0)
    return abs(y) < POST_Y


@pytest.mark.parametrize("role,number", [("Goalie", 1), ("Attacker", 2)])
@pytest.mark.parametrize("seed", range(4))
def test_a_ball_on_our_goal_line_goes_out_along_it_not_in(role, number, seed):
    # The robot in front of the ball, facing its own goal, as the goalie stood in both matches.
    world = KinematicWorld(seed, robot=(-4.1, 0.3, math.pi), ball=(-4.40, 0.36), number=number)
    robot = build_soccer_robot(role=role)
    track = {"last": world.ball, "in": False}

    def done(w):
        track["in"] = track["in"] or _own_goal(track["last"], w.ball)
        track["last"] = w.ball
        return track["in"] or abs(w.ball[1]) > POST_Y or w.ball[0] > -3.8

    run(world, robot, 20.0, until=done)
    assert not track["in"], f"own goal: the ball went to {world.ball}"
    # Out past the post (or up-field) within 20 s, by a kick.
    assert abs(world.ball[1]) > POST_Y or world.ball[0] > -3.8, world.ball
    assert world.kicks_made
