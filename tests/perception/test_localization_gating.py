"""Localization must not be dragged off by false or wrongly associated posts.

The recorded sequence is the score drill (seed 5) in which the ungated filter lost the attacker: 32 s
of the walking gait's odometry at 100 Hz and the post detector's output per camera frame, about
half of it false posts (field lines seen at the image border or cut by the ball), with the truth.
The old filter ended 0.7-1.0 m off (every rng seed); the gated one stays within ~0.25 m.
"""

import gzip
import json
import math
import pathlib

import numpy as np
import pytest

from perception.field_model import FieldLandmarks
from perception.line_map import LineMap
from perception.localization import LocalizationConfig, ParticleFilter, PostObservation

DATA = pathlib.Path(__file__).parent / "data" / "score_seed5_posts.json.gz"


def _replay(seed: int) -> tuple[float, float]:
    rec = json.load(gzip.open(DATA, "rt"))
    dt = 1.0 / rec["rate_hz"]
    # The recorded turn is the gait's plan (not the IMU's), so its scale is as uncertain as the rest.
    config = LocalizationConfig(odom_scale_sigma=(0.15, 0.25, 0.15))
    pf = ParticleFilter(FieldLandmarks(), tuple(rec["truth"][0]), np.random.default_rng(seed), config)
    worst, worst_step, prev = 0.0, 0.0, None
    for odo, truth, posts in zip(rec["odometry"], rec["truth"], rec["posts"]):
        pf.predict(*odo, dt=dt)
        if posts is None:
            continue
        pf.update_posts([PostObservation(x, y, label) for x, y, label in posts])
        est = pf.estimate()
        worst = max(worst, math.hypot(est.x - truth[0], est.y - truth[1]))
        if prev is not None:
            worst_step = max(worst_step, math.hypot(est.x - prev[0], est.y - prev[1]))
        prev = (est.x, est.y)
    return worst, worst_step


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_recorded_drill_near_goal_stays_localised(seed):
    worst, worst_step = _replay(seed)
    assert worst < 0.4, f"pose error reached {worst:.2f} m"
    assert worst_step < 0.25, f"one frame moved the estimate {worst_step:.2f} m"


def test_gate_rejects_a_post_far_from_its_prediction_and_caps_the_step():
    lm = FieldLandmarks()
    pf = ParticleFilter(lm, (3.6, 1.8, -1.4), np.random.default_rng(0))
    before = pf.estimate()
    # A "post" 0.8 m nearer than the real one (a line end): outside the gate, ignored.
    lx, ly = lm.post_xy(1.0, "left")
    c, s = math.cos(-1.4), math.sin(-1.4)
    rx, ry = c * (lx - 3.6) + s * (ly - 1.8), -s * (lx - 3.6) + c * (ly - 1.8)
    gate = pf.update_posts([PostObservation(rx * 0.4, ry * 0.4)])
    assert gate.accepted == 0 and gate.rejected == 1
    after = pf.estimate()
    assert math.hypot(after.x - before.x, after.y - before.y) < 0.02
    # A wide prior (lost): a matching post may pull it, but no more than max_step_xy per frame.
    pf.reset((3.6, 1.8, -1.4), (0.6, 0.6, 0.05))
    before = pf.estimate()
    gate = pf.update_posts([PostObservation(rx, ry, "unknown")])
    after = pf.estimate()
    assert math.hypot(after.x - before.x, after.y - before.y) <= pf.config.max_step_xy + 1e-6


def test_the_other_goal_is_not_an_explanation():
    """Posts seen as a pair where the *other* goal would be are rejected, not a jump across the field."""
    lm = FieldLandmarks()
    pf = ParticleFilter(lm, (3.0, 0.0, 0.0), np.random.default_rng(0))
    # What a robot at (-3, 0) facing -x would see of the -x goal: the same image as ours.
    posts = [PostObservation(1.55, 1.35, "left"), PostObservation(1.55, -1.35, "right")]
    for _ in range(5):
        pf.update_posts(posts)
    est = pf.estimate()
    assert est.x == pytest.approx(3.0, abs=0.05)  # the +x goal is at 1.55 m: consistent, kept
    far = [PostObservation(4.0, 1.35, "left"), PostObservation(4.0, -1.35, "right")]
    gate = pf.update_posts(far)
    assert gate.accepted == 0


def test_line_points_correct_a_drift_along_the_field():
    lm = FieldLandmarks()
    true = (3.2, 0.0, 0.0)  # 0.3 m in front of the goal-area line (x = 3.5)
    pf = ParticleFilter(lm, (3.0, 0.0, 0.0), np.random.default_rng(0), initial_std=(0.15, 0.15, 0.02))
    ys = np.linspace(-1.0, 1.0, 12)
    line_x = lm.half_length - lm.pitch.goal_area_depth + lm.line_width / 2
    pts = np.column_stack([np.full_like(ys, line_x - true[0]), ys])
    for _ in range(30):
        pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
        pf.update_lines(pts, np.hypot(pts[:, 0], pts[:, 1]))
    est = pf.estimate()
    assert est.x == pytest.approx(true[0], abs=0.06)
    assert LineMap(lm).lookup(np.array([0.0]), np.array([0.0]))[0] < 0.02  # the halfway line


def _seen_from(pose, points):
    """Field points in the robot frame of `pose`."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    return [(c * (px - x) + s * (py - y), -s * (px - x) + c * (py - y)) for px, py in points]


def test_a_prior_over_the_re_entry_spots_finds_the_true_one_from_posts():
    """Told only the two penalty re-entry spots (either touch line, level with the penalty mark),
    the filter ends at the one the own goal's posts are seen from, not between the two."""
    from robot_models.pitch import FieldSpec

    lm = FieldLandmarks()
    spots = FieldSpec().penalty_reentry_spots()
    truth = spots[1]  # (-3, -3), facing +y
    pf = ParticleFilter(lm, (0.0, 0.0, 0.0), np.random.default_rng(3))
    pf.reset_among(spots, (0.2, 0.1, 0.15))
    start = pf.estimate()
    assert start.std_xy > 2.0  # one wide prior: the mean lies between the spots
    posts = [lm.post_xy(-1.0, "left"), lm.post_xy(-1.0, "right")]
    for _ in range(150):  # 10 s at 15 frames a second, standing
        pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
        pf.update_posts([PostObservation(px, py) for px, py in _seen_from(truth, posts)])
    est = pf.estimate()
    assert math.hypot(est.x - truth[0], est.y - truth[1]) < 0.15
    assert abs(math.remainder(est.theta - truth[2], 2 * math.pi)) < math.radians(5)


def test_a_kidnapped_tracker_notices_and_finds_itself_from_posts():
    """Carried 2 m while tracking (heading kept, as the IMU's turn says): the pairs it sees are
    rejected, and after `lost_after` frames of that it searches around the old estimate."""
    lm = FieldLandmarks()
    truth = (-2.0, 0.0, math.pi)  # facing its own goal from 2.5 m
    pf = ParticleFilter(lm, (-2.0, 2.0, math.pi), np.random.default_rng(5))
    seen = _seen_from(truth, [lm.post_xy(-1.0, "left"), lm.post_xy(-1.0, "right")])
    posts = [PostObservation(*seen[0], "left"), PostObservation(*seen[1], "right")]
    assert posts[0].y > posts[1].y  # the left post as seen is on the left
    frames = None
    for k in range(150):  # 10 s at 15 frames a second
        pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
        pf.update_posts(posts)
        est = pf.estimate()
        if frames is None and math.hypot(est.x - truth[0], est.y - truth[1]) < 0.15:
            frames = k
    assert frames is not None and frames < 60, frames
    assert math.hypot(est.x - truth[0], est.y - truth[1]) < 0.15 and not pf.searching


def test_a_turn_the_imu_measured_stays_as_sharp_after_a_minute_of_walking():
    """The turn is the IMU's yaw change, trusted to a gyro's scale (~1 %): a robot carried and
    turned 90 deg after a minute of walking adds little to its heading's spread (a turn factor
    drifting as the walk's did added 34-37 deg: rng seeds 2, 3)."""
    pf = ParticleFilter(FieldLandmarks(), (0.0, 0.0, 0.0), np.random.default_rng(2))
    for _ in range(900):  # 60 s at 15 Hz, walking 0.1 m/s and turning a little
        pf.predict(0.1 / 15, 0.0, 0.01, dt=1 / 15)
    before = pf.estimate()
    pf.predict(0.0, 0.0, math.pi / 2, dt=1 / 15)
    after = pf.estimate()
    turned = math.remainder(after.theta - before.theta, 2 * math.pi)
    assert abs(math.degrees(turned) - 90.0) < 2.0
    added = math.degrees(math.sqrt(after.covariance[2][2] - before.covariance[2][2]))
    assert added < 10.0, f"the carry added {added:.1f} deg of heading spread"  # measured 7.1


def test_a_carried_robot_finds_itself_from_one_post_at_its_heading():
    """Carried 2 m, it sees only one post, 3-4 m off, labelled: at the IMU's heading that post is
    one point of the field, and the search puts particles there (single-post sensor resetting),
    where the post fits exactly; its estimate ends there, not where the cloud began."""
    lm = FieldLandmarks()
    post = lm.post_xy(1.0, "right")  # (4.5, -1.3)
    cases = ((0, (1.0, -0.5, -0.3), (1.0, 1.5, -0.3)), (1, (1.5, -2.0, 0.2), (0.0, -0.6, 0.2)))
    for seed, truth, old in cases:
        pf = ParticleFilter(lm, old, np.random.default_rng(seed))
        pf.carried()
        seen = [PostObservation(*_seen_from(truth, [post])[0], "right")]
        for _ in range(150):  # 10 s at 15 frames a second, standing
            pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
            pf.update_posts(seen)
        est = pf.estimate()
        assert math.hypot(est.x - truth[0], est.y - truth[1]) < 0.25, (seed, est)


def test_a_carried_robots_search_does_not_settle_on_line_points_alone():
    """Field lines repeat: carried robots' searches settled on line points alone 1.3-4.5 m off.
    A wide search ends only once it has seen posts (`settle_post_frames`)."""
    lm = FieldLandmarks()
    truth = (3.2, 0.0, 0.0)
    pf = ParticleFilter(lm, truth, np.random.default_rng(2))
    pf.carried()
    ys = np.linspace(-1.0, 1.0, 12)
    line_x = lm.half_length - lm.pitch.goal_area_depth + lm.line_width / 2
    pts = np.array(_seen_from(truth, [(line_x, y) for y in ys]))
    for _ in range(60):  # 4 s of line frames
        pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
        pf.update_lines(pts, np.hypot(pts[:, 0], pts[:, 1]))
    assert pf.searching
    seen = _seen_from(truth, [lm.post_xy(1.0, "left"), lm.post_xy(1.0, "right")])
    posts = [PostObservation(*seen[0], "left"), PostObservation(*seen[1], "right")]
    for _ in range(30):
        pf.predict(0.0, 0.0, 0.0, dt=1 / 15)
        pf.update_posts(posts)
        pf.update_lines(pts, np.hypot(pts[:, 0], pts[:, 1]))
    est = pf.estimate()
    assert not pf.searching
    assert math.hypot(est.x - truth[0], est.y - truth[1]) < 0.15
