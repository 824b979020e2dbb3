"""Field-line points on synthetic masks: ground positions, and the cut above the horizon."""

import cv2
import numpy as np

from poses import camera_pose

from perception.camera import CameraIntrinsics
from perception.kinematics import CameraPose
from perception.line_detector import LineDetector, _ground_top_row
from perception.projection import pixel_to_ground, project_points

INTR = CameraIntrinsics.from_fovy(45.0, 320, 240)


def _pose(pitch: float, roll: float = 0.0, yaw: float = 0.0, height: float = 0.45) -> CameraPose:
    return camera_pose(yaw, pitch, roll, [0.0, 0.0, height])


def test_rows_cut_above_the_horizon_hold_no_ground_pixel():
    rng = np.random.default_rng(5)
    us = np.arange(320) + 0.5
    cut_some = 0
    for _ in range(40):
        pose = _pose(rng.uniform(-0.3, 0.9), rng.uniform(-0.4, 0.4), rng.uniform(-1, 1))
        top = _ground_top_row(pose, INTR, 240)
        cut_some += top > 0
        for row in range(min(top, 240)):
            ground = pixel_to_ground(pose, INTR, us, np.full(320, row + 0.5))
            assert np.isnan(ground).all(), f"row {row} above the cut {top} sees the ground"
    assert cut_some > 5  # the horizon was in view often enough for the check to mean something


def test_line_points_lie_on_a_painted_line_near_the_horizon():
    pose = _pose(0.12, roll=0.05)  # horizon in view: the cut is active
    assert _ground_top_row(pose, INTR, 240) > 0
    white = np.zeros((240, 320), np.uint8)
    for x in (1.2, 2.0, 3.0):  # lines across the view, 5 cm wide
        ends = project_points(pose, INTR, np.array([[x, -3.0, 0.0], [x, 3.0, 0.0]]))
        near = project_points(pose, INTR, np.array([[x - 0.025, 0.0, 0.0], [x + 0.025, 0.0, 0.0]]))
        width = max(1, int(round(abs(near[0, 1] - near[1, 1]))))
        cv2.line(white, tuple(int(round(c)) for c in ends[0]), tuple(int(round(c)) for c in ends[1]), 255, width)
    pts = LineDetector().detect(np.zeros((240, 320, 3), np.uint8), pose, INTR, white=white)
    assert len(pts) >= 6
    err = np.min(np.abs(pts.points[:, 0, None] - np.array([1.2, 2.0, 3.0])[None]), axis=1)
    assert np.median(err) < 0.03 and err.max() < 0.15
    assert np.isclose(pts.ranges, np.hypot(pts.points[:, 0], pts.points[:, 1])).all()
