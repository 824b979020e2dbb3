"""Both goals look alike: posts count as the opponent goal only where the pose puts them."""

import math

import pytest

from perception.opponent_goal import opponent_goal
from perception.world_model import GoalObservation

HALF_LENGTH = 4.5


def seen_at(bearing: float, distance: float) -> GoalObservation:
    return GoalObservation(True, 0.0, bearing, distance, None, None, ((distance, 0.0, "left"),))


def test_posts_ahead_in_the_opponents_half_are_the_opponent_goal():
    g = opponent_goal(seen_at(0.1, 3.0), (1.0, 0.0, 0.0), pose_confidence=0.9, half_length=HALF_LENGTH)
    assert g.source == "posts" and g.distance == 3.0 and g.bearing_robot == 0.1 and g.posts_visible == 1


def test_posts_that_the_pose_puts_in_the_own_half_are_not_trusted():
    # Facing the own goal (yaw pi) from x = -1: the posts seen 3 m ahead lie at x = -4.
    g = opponent_goal(seen_at(0.0, 3.0), (-1.0, 0.0, math.pi), pose_confidence=0.9, half_length=HALF_LENGTH)
    assert g.source == "pose"
    assert g.distance == pytest.approx(5.5) and abs(abs(g.bearing_robot) - math.pi) < 1e-9


def test_a_robot_that_hardly_knows_its_pose_trusts_the_posts():
    g = opponent_goal(seen_at(0.0, 3.0), (-1.0, 0.0, math.pi), pose_confidence=0.1, half_length=HALF_LENGTH)
    assert g.source == "posts"


def test_no_posts_in_view_the_goal_comes_from_the_pose():
    unseen = GoalObservation(False, 4.0, None, None, None, None, ())
    g = opponent_goal(unseen, (0.5, 1.0, 0.0), pose_confidence=0.9, half_length=HALF_LENGTH)
    assert g.source == "pose" and g.seconds_since_seen == 4.0
    assert g.distance == pytest.approx(math.hypot(4.0, 1.0)) and g.bearing_robot == pytest.approx(math.atan2(-1.0, 4.0))
