"""Ball filter, localization and world model modes."""

import math

import numpy as np
import pytest

from perception.ball_filter import BallFilter
from perception.field_model import FieldLandmarks
from perception.localization import ParticleFilter, PostObservation
from perception.mirror_check import SharedBall
from perception.world_model import OracleTruth, WorldModel, WorldModelConfig


def test_ball_filter_tracks_velocity_and_ignores_outliers():
    f = BallFilter()
    r = np.eye(2) * 0.02**2
    rng = np.random.default_rng(0)
    for k in range(30):
        f.predict(1 / 15)
        f.update(np.array([1.0 + 0.5 * k / 15, 0.2]) + rng.normal(0, 0.01, 2), r)
    assert f.x[2] == pytest.approx(0.5, abs=0.15)
    before = f.x[:2].copy()
    f.predict(1 / 15)
    assert not f.update(np.array([-3.0, 2.0]), r)  # one wild detection is ignored
    assert np.linalg.norm(f.x[:2] - before) < 0.1
    for _ in range(3):  # but three that agree mean the ball really is there now
        f.predict(1 / 15)
        f.update(np.array([-3.0, 2.0]), r)
    assert np.allclose(f.x[:2], (-3.0, 2.0), atol=0.05)


def test_ball_confidence_decays_unseen_and_odometry_moves_the_ball():
    f = BallFilter()
    f.update(np.array([2.0, 0.0]), np.eye(2) * 1e-4, 1.0)
    c0 = f.confidence
    f.predict(3.0)
    assert f.confidence < 0.5 * c0
    f.predict(0.0, dx=0.5, dy=0.0, dtheta=math.pi / 2)  # walked 0.5 m, then turned left 90 deg
    assert np.allclose(f.x[:2], (0.0, -1.5), atol=1e-6)


def test_particle_filter_corrects_odometry_error_with_posts():
    lm = FieldLandmarks()
    rng = np.random.default_rng(1)
    pf = ParticleFilter(lm, (2.0, 0.0, 0.0), rng)
    true = np.array([2.0, 0.0, 0.0])
    for _ in range(60):
        true[0] += 0.02
        pf.predict(0.024, 0.0, 0.0)  # the odometry over-reports forward motion by 20%
        posts = []
        for label in ("left", "right"):
            px, py = lm.post_xy(1.0, label)
            posts.append(PostObservation(px - true[0], py - true[1], label))
        pf.update_posts(posts)
    est = pf.estimate()
    assert math.hypot(est.x - true[0], est.y - true[1]) < 0.1
    assert est.std_xy < 0.3


def test_modes_are_explicit():
    lm = FieldLandmarks()
    with pytest.raises(ValueError, match="unknown world model mode"):
        WorldModelConfig(mode="cheat")
    wm = WorldModel(lm, (0, 0, 0))
    with pytest.raises(ValueError, match="oracle"):
        wm.observe_oracle(OracleTruth((0, 0, 0), (1, 0)))
    oracle = WorldModel(lm, (0, 0, 0), WorldModelConfig(mode="oracle"))
    oracle.predict(0.1)
    oracle.observe_oracle(OracleTruth((1.0, 1.0, math.pi / 2), (1.0, 3.0), obstacles=((2.0, 1.0, "away"),)))
    snap = oracle.snapshot()
    assert snap.mode == "oracle" and snap.ball.source == "oracle"
    assert snap.ball.position_robot == pytest.approx((2.0, 0.0), abs=1e-6)
    assert snap.ball.position_field == pytest.approx((1.0, 3.0), abs=1e-6)
    assert snap.obstacles[0].position == pytest.approx((0.0, -1.0), abs=1e-6)
    noisy = WorldModel(lm, (0, 0, 0), WorldModelConfig(mode="noisy-oracle"), rng=np.random.default_rng(0))
    noisy.observe_oracle(OracleTruth((0.0, 0.0, 0.0), (2.0, 0.0)))
    assert noisy.snapshot().ball.source in ("noisy-oracle", "none")


def test_teammate_ball_fills_in_when_ours_is_lost():
    wm = WorldModel(FieldLandmarks(), (0.0, 0.0, 0.0))
    assert wm.fuse_teammate_ball((1.0, 1.0), confidence=0.8, age=0.1)
    snap = wm.snapshot()
    assert snap.ball.source == "teammate"
    assert snap.ball.position_field == pytest.approx((1.0, 1.0), abs=0.05)
    with pytest.raises(ValueError):
        wm.fuse_teammate_ball((1.0, 1.0), confidence=2.0)


def test_of_several_shared_balls_the_most_confident_is_fused():
    wm = WorldModel(FieldLandmarks(), (0.0, 0.0, 0.0))
    assert not wm.fuse_teammates_ball([SharedBall((2.0, 0.0), 0.0, 0.0)])  # no confidence: nothing to borrow
    shared = [SharedBall((2.0, 0.0), 0.4, 0.1), SharedBall((-1.0, 1.5), 0.9, 0.1), SharedBall((3.0, -1.0), 0.6, 0.0)]
    assert wm.fuse_teammates_ball(shared)
    assert wm.snapshot().ball.position_field == pytest.approx((-1.0, 1.5), abs=0.05)


def test_relocalize_restarts_the_pose_at_the_placed_pose_and_drops_the_ball():
    """Half time: a robot carried to the other side is told its pose; the old ball (robot frame) goes."""
    wm = WorldModel(FieldLandmarks(), (-1.0, 0.2, 0.0), rng=np.random.default_rng(0))
    assert wm.fuse_teammate_ball((0.5, 0.0), confidence=0.8)
    wm.relocalize((1.0, -0.2, math.pi))
    pose = wm.pose()
    assert (pose.x, pose.y) == pytest.approx((1.0, -0.2), abs=0.03) and abs(
        math.remainder(pose.theta - math.pi, 2 * math.pi)
    ) < 0.03
    snap = wm.snapshot()
    assert snap.ball.confidence == 0.0 and snap.ball.source == "none"
