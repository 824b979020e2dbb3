"""Obstacle memory: robots stay known while the head looks away, and move with the robot's odometry."""

import math

import pytest

from perception.obstacle_memory import ObstacleMemory, ObstacleMemoryConfig


def test_fragments_of_one_jersey_are_one_obstacle_and_it_is_remembered_then_forgotten():
    m = ObstacleMemory(ObstacleMemoryConfig(memory_s=2.0))
    m.observe(0.0, [(1.31, 0.04, "away", False), (1.31, -0.06, "away", False)])
    assert len(m.tracks) == 1
    m.forget(1.5)
    assert len(m.tracks) == 1  # out of view for 1.5 s: still there
    m.forget(2.5)
    assert m.tracks == []


def test_tracks_move_with_odometry():
    m = ObstacleMemory()
    m.observe(0.0, [(1.0, 0.0, "away", False)])
    m.move(0.5, 0.0, 0.0)  # walked half a metre toward it
    assert (m.tracks[0].x, m.tracks[0].y) == pytest.approx((0.5, 0.0))
    m.move(0.0, 0.0, math.pi / 2)  # turned left: it is now on the right
    assert (m.tracks[0].x, m.tracks[0].y) == pytest.approx((0.0, -0.5), abs=1e-9)


def test_a_new_detection_corrects_the_track():
    m = ObstacleMemory(ObstacleMemoryConfig(smoothing=1.0))
    m.observe(0.0, [(1.0, 0.0, "home", False)])
    m.observe(0.1, [(1.1, 0.1, "home", False)])
    assert len(m.tracks) == 1 and (m.tracks[0].x, m.tracks[0].y) == pytest.approx((1.1, 0.1))


def test_detections_along_one_bearing_are_one_robot_at_the_nearest_range():
    m = ObstacleMemory()
    m.observe(0.0, [(1.31, 0.04, "away", False), (2.27, -0.02, "away", False), (3.46, 0.19, "away", False)])
    assert len(m.tracks) == 1 and m.tracks[0].x == pytest.approx(1.31)
