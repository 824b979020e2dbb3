"""Detectors on synthetic images (fast) and on rendered arena scenes (short)."""

import math

import cv2
import numpy as np
import pytest

from perception.ball_detector import BallDetector
from perception.camera import CameraIntrinsics
from perception.kinematics import CameraPose
from perception.projection import project_points

INTR = CameraIntrinsics.from_fovy(45.0, 320, 240)
PITCH = 0.35
POSE = CameraPose(
    rotation=np.array([[math.cos(PITCH), 0, math.sin(PITCH)], [0, 1, 0], [-math.sin(PITCH), 0, math.cos(PITCH)]]),
    translation=np.array([0, 0, 0.4]),
)
GREEN = (40, 128, 45)
ORANGE = (255, 115, 0)


def _scene_with_ball(xy, occlude=None, shade=True):
    img = np.full((240, 320, 3), GREEN, np.uint8)
    cv2.line(img, (0, 200), (319, 180), (240, 240, 240), 3)  # a field line
    centre = np.array([[xy[0], xy[1], 0.0725]])
    u, v = project_points(POSE, INTR, centre)[0]
    r = INTR.fy * math.tan(math.asin(0.0725 / np.linalg.norm(centre[0] - POSE.translation)))
    cv2.circle(img, (int(round(u - 0.5)), int(round(v - 0.5))), int(round(r)), ORANGE, -1, lineType=cv2.LINE_AA)
    if shade:  # the lower half in shadow
        lower = img[int(v) : int(v + r + 1), :]
        mask = (lower == ORANGE).all(axis=-1)
        lower[mask] = (90, 40, 0)
    if occlude is not None:
        cv2.rectangle(img, (int(u + occlude * r), 0), (319, 239), (50, 50, 55), -1)
    return img, (u, v, r)


@pytest.mark.parametrize("xy", [(0.8, 0.1), (2.0, -0.3), (3.5, 0.4)])
def test_ball_found_with_range(xy):
    img, _ = _scene_with_ball(xy)
    dets = BallDetector().detect(img, POSE, INTR)
    assert dets, "ball not found"
    d = math.hypot(*xy)
    assert abs(dets[0].distance - d) / d < 0.05


def test_half_occluded_ball_keeps_its_circle():
    img, (u, v, r) = _scene_with_ball((1.2, 0.0), occlude=0.0)
    dets = BallDetector().detect(img, POSE, INTR)
    assert dets
    assert abs(dets[0].radius_px - r) / r < 0.2
    assert math.hypot(dets[0].u - u, dets[0].v - v) < 0.2 * r


def test_no_ball_no_detection_and_magenta_rejected():
    img = np.full((240, 320, 3), GREEN, np.uint8)
    cv2.rectangle(img, (100, 60), (140, 120), (204, 25, 190), -1)  # a magenta jersey
    cv2.line(img, (0, 200), (319, 180), (240, 240, 240), 4)
    assert BallDetector().detect(img, POSE, INTR) == []


def test_ball_above_horizon_is_rejected():
    img = np.full((240, 320, 3), GREEN, np.uint8)
    cv2.circle(img, (160, 10), 6, ORANGE, -1)  # far above where any ground ball can be
    assert BallDetector().detect(img, POSE, INTR) == []


def test_rendered_scenes_short():
    """A handful of real rendered scenes: the ball is found and posts are seen."""
    from matches.experiments.perception_eval import evaluate

    r = evaluate(25, seed=3)
    assert r["ball_eligible"] > 5
    assert r["ball_recall"] >= 0.9
    assert r["ball_precision"] >= 0.95
    assert r["ball_range_error_median"] < 0.05
    assert r["post_eligible"] > 3 and r["post_recall"] >= 0.6
    # The breakdown names where detect_ms goes and adds up to (nearly all of) it.
    stages = r["detect_stage_ms_per_frame"]
    assert set(stages) == {"pose", "hsv", "ball", "goal", "obstacles", "lines"}
    assert all(v > 0 for v in stages.values())
    assert 0.7 * r["detect_ms_per_frame"] <= sum(stages.values()) <= r["detect_ms_per_frame"]


def test_masks_from_split_channels_equal_the_three_channel_tests():
    from perception.ball_detector import BallDetectorConfig, orange_mask
    from perception.goal_detector import GoalDetectorConfig, white_mask

    rng = np.random.default_rng(2)
    hsv = np.stack(
        [rng.integers(0, 180, (240, 320)), rng.integers(0, 256, (240, 320)), rng.integers(0, 256, (240, 320))], axis=-1
    ).astype(np.uint8)
    ball, goal = BallDetectorConfig(), GoalDetectorConfig()
    hsv[0, :4] = [
        (ball.hue_low, ball.saturation_min, ball.value_min),
        (ball.hue_high, 255, 255),
        (ball.hue_low - 1, 200, 200),
        (0, goal.saturation_max, goal.tophat_value_min),
    ]  # band edges
    planes = cv2.split(hsv)
    ref = cv2.inRange(hsv, (ball.hue_low, ball.saturation_min, ball.value_min), (ball.hue_high, 255, 255))
    assert np.array_equal(orange_mask(hsv, ball, planes), ref)
    assert ref[0, :3].tolist() == [255, 255, 0]
    grey = cv2.inRange(hsv, (0, 0, goal.tophat_value_min), (180, goal.saturation_max, 255))
    white = white_mask(hsv, goal, planes=planes)
    assert np.array_equal(white, white_mask(hsv, goal))
    assert not (white & ~grey).any() and white.any()  # white pixels are achromatic and lit
