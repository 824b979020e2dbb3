"""The cheap paths that keep detection within its time budget answer exactly as the plain ones.

Each shortcut (a goal-post pre-check on a blob's bounding box, the obstacle masks from shared
channel planes, the camera pose from three frames' kinematics, the complex-number circle fit, the
yaw-free IMU tilt in floats) is checked against the straightforward computation it replaces, on
rendered scenes where images matter.
"""

import math

import numpy as np
import pytest

from poses import camera_pose

from matches.experiments.perception_eval import OBSERVER, SceneGenerator, Stage
from perception.ball_detector import _circles_3pts, fit_arc
from perception.camera import CameraConfig, CameraIntrinsics, HeadCamera
from perception.goal_detector import GoalDetector
from perception.kinematics import HeadKinematics, tilt_from_imu
from robot_models.proprioception import JOINTS, SensorReader, quat_to_matrix
from perception.obstacles import ObstacleDetector
from perception.pipeline import FramePerception


INTR = CameraIntrinsics.from_fovy(45.0, 320, 240)


@pytest.fixture(scope="module")
def scenes():
    """(image, pose, proprioception) of 30 random eval scenes (seed 11)."""
    stage = Stage()
    cam = HeadCamera(stage.model, OBSERVER, CameraConfig())
    reader = SensorReader(stage.model, OBSERVER)
    kin = HeadKinematics()
    gen = SceneGenerator(stage, np.random.default_rng(11))
    out = []
    for _ in range(30):
        gen.make()
        proprio = reader.read(stage.data)
        out.append((cam.render(stage.data), kin.camera_pose(proprio), proprio))
    cam.close()
    return cam.intrinsics, out


def _posts(goal):
    return [(p.u, p.v, p.width_px, p.distance, p.label) for p in goal.posts]


def test_box_precheck_drops_no_post(scenes, monkeypatch):
    intr, frames = scenes
    fp = FramePerception(intr)
    with_check = [_posts(fp.process(img, pose).goal) for img, pose, _ in frames]
    monkeypatch.setattr(GoalDetector, "_box_cannot_hold_post", lambda self, *a: False)
    without = [_posts(fp.process(img, pose).goal) for img, pose, _ in frames]
    assert with_check == without
    assert sum(map(len, with_check)) >= 5  # the scenes do show posts


def test_half_resolution_planes_equal_a_nearest_resize_and_vivid_equals_in_range():
    """The obstacle detector's front end: every other pixel of each channel (what OpenCV's
    nearest resize by 2 picks), and single-channel S/V thresholds (what a three-channel inRange
    over all hues gives)."""
    import cv2

    rng = np.random.default_rng(5)
    for h, w in ((240, 320), (121, 161)):
        hsv = np.stack(
            [rng.integers(0, 180, (h, w)), rng.integers(0, 256, (h, w)), rng.integers(0, 256, (h, w))], axis=-1
        ).astype(np.uint8)
        small = [ObstacleDetector._downsample(p, 2) for p in cv2.split(hsv)]
        assert np.array_equal(cv2.merge(small), hsv[::2, ::2])
        if h % 2 == 0 and w % 2 == 0:
            assert np.array_equal(cv2.merge(small), cv2.resize(hsv, (w // 2, h // 2), interpolation=cv2.INTER_NEAREST))
        cfg = ObstacleDetector().config
        vivid = (
            cv2.threshold(small[1], cfg.saturation_min - 1, 255, cv2.THRESH_BINARY)[1]
            & cv2.threshold(small[2], cfg.value_min - 1, 255, cv2.THRESH_BINARY)[1]
        )
        assert np.array_equal(
            vivid, cv2.inRange(cv2.merge(small), (0, cfg.saturation_min, cfg.value_min), (180, 255, 255))
        )


def test_box_precheck_is_conservative_for_random_upright_poses():
    """Whenever the pre-check drops a box, no base a candidate in it could have passes `_check`'s
    horizon, range and width tests (sampled over the box, for random upright camera poses)."""
    from perception.projection import ground_point

    rng = np.random.default_rng(7)
    det = GoalDetector()
    cfg = det.config
    dropped = 0
    for _ in range(3000):
        yaw, pitch, roll = rng.uniform(-1.2, 1.2), rng.uniform(-0.3, 1.2), rng.uniform(-0.4, 0.4)
        pose = camera_pose(
            yaw, pitch, roll, [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.3, 0.5)]
        )
        x, y = int(rng.integers(0, 300)), int(rng.integers(0, 230))
        w, h = int(rng.integers(1, min(60, 320 - x) + 1)), int(rng.integers(cfg.min_height_px, 240 - y + 1))
        if not det._box_cannot_hold_post(x, y, w, h, pose, INTR):
            continue
        dropped += 1
        tx, ty, tz = pose.translation
        for u in np.linspace(x + 0.5, x + w - 0.5, 5):
            for v in np.linspace(y + cfg.min_height_px, y + h, 5):
                base = ground_point(pose, INTR, float(u), float(v))
                if base is None:
                    continue  # above the horizon: _check rejects it
                rx_, ry_ = base[0] - tx, base[1] - ty
                rn = math.hypot(rx_, ry_)
                centre = (base[0] + 0.5 * cfg.post_diameter * rx_ / rn, base[1] + 0.5 * cfg.post_diameter * ry_ / rn)
                far = math.hypot(*centre) > cfg.max_range_m
                narrow = w / (INTR.fx * cfg.post_diameter / math.sqrt(rn * rn + tz * tz)) < cfg.width_ratio_min
                assert far or narrow, (x, y, w, h, u, v)
    assert dropped > 300  # the check was exercised


def test_obstacles_from_shared_planes_equal_those_from_hsv(scenes):
    import cv2

    intr, frames = scenes
    det = ObstacleDetector()
    seen = 0
    for img, pose, _ in frames:
        hsv = cv2.cvtColor(img, cv2.COLOR_RGB2HSV)
        a, b = det.detect(hsv, pose, intr), det.detect(hsv, pose, intr, cv2.split(hsv))
        assert a == b
        seen += len(a)
    assert seen >= 10


def test_camera_pose_equals_full_frame_kinematics(scenes):
    """Three frames' placements (the fast path) equal pinocchio's all-frames kinematics."""
    import pinocchio as pin

    _, frames = scenes
    kin = HeadKinematics()
    for _, pose, proprio in frames[:10]:
        q = kin.joint_vector(proprio.joint_pos)
        for j in range(1, kin.model.njoints):  # each encoder lands in its own joint's slot
            name = kin.model.names[j]
            assert q[kin.model.joints[j].idx_q] == proprio.joint_pos[JOINTS.index(name)]
        pin.framesForwardKinematics(kin.model, kin.data, q)
        cam = kin.data.oMf[kin.model.getFrameId("camera")]
        soles = [kin.data.oMf[kin.model.getFrameId(s)].translation for s in ("left_foot", "right_foot")]
        r = quat_to_matrix(proprio.imu_quat)
        yaw = math.atan2(r[1, 0], r[0, 0])
        rz = np.array([[math.cos(yaw), math.sin(yaw), 0], [-math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
        tilt = rz @ r
        t = tilt @ cam.translation
        t[2] -= min(float((tilt @ p)[2]) for p in soles)
        assert np.allclose(pose.rotation, tilt @ cam.rotation, atol=1e-12)
        assert np.allclose(pose.translation, t, atol=1e-12)


def test_tilt_from_imu_removes_only_the_heading():
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.normal(size=4)
        r = quat_to_matrix(q)
        yaw = math.atan2(r[1, 0], r[0, 0])
        c, s = math.cos(yaw), math.sin(yaw)
        expected = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ r
        tilt = tilt_from_imu(q)
        assert np.allclose(tilt, expected, atol=1e-12)
        assert abs(tilt[1, 0]) < 1e-12 and tilt[0, 0] > 0  # heading removed: x axis has no y part


def test_complex_circle_through_three_points():
    a, b, c = np.array([0 + 0j, 5 + 1j]), np.array([2 + 0j, 5 + 7j]), np.array([0 + 2j, 8 + 4j])
    centres, r = _circles_3pts(a, b, c)
    assert np.allclose(centres, [1 + 1j, 5 + 4j]) and np.allclose(r, [math.sqrt(2), 3.0])
    _, r = _circles_3pts(np.array([0j]), np.array([1 + 1j]), np.array([3 + 3j]))
    assert np.isnan(r[0])  # collinear: no circle


def test_arc_fit_recovers_a_partly_hidden_circle():
    angles = np.linspace(0.2, 0.2 + 1.4 * math.pi, 60)
    pts = np.round(np.stack([40 + 12 * np.cos(angles), 30 + 12 * np.sin(angles)], axis=1))
    cx, cy, r, arc = fit_arc(pts, r_max=40.0)
    assert math.hypot(cx - 40, cy - 30) < 0.5 and abs(r - 12) < 0.5
    assert 0.6 <= arc <= 0.8  # 70 % of the rim is there
