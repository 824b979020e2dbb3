"""Projection and camera pose from encoders + IMU agree with MuJoCo; bad input is refused clearly."""

import math

import numpy as np
import pytest

from matches.experiments.perception_eval import OBSERVER, Stage
from poses import camera_pose

from perception.camera import CameraConfig, CameraIntrinsics, HeadCamera
from perception.kinematics import HeadKinematics
from perception.projection import ground_point, pixel_to_ground, project_point, project_points, sphere_from_circle
from robot_models.proprioception import Proprioception, SensorReader


@pytest.fixture(scope="module")
def stage():
    return Stage()


def _truth_camera(stage):
    d = stage.data
    origin, yaw = stage.observer_truth()
    sole = min(d.site(f"{OBSERVER}/{s}_foot").xpos[2] for s in ("left", "right"))
    c, s = math.cos(yaw), math.sin(yaw)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    site = d.site(f"{OBSERVER}/camera")
    return rz.T @ site.xmat.reshape(3, 3), rz.T @ (site.xpos - np.array([*origin, sole]))


def test_camera_pose_from_encoders_and_imu_matches_simulator(stage):
    stage.reset_pose()
    stage.set_robot(OBSERVER, 1.0, -0.5, 0.7, roll=0.05, pitch=-0.04)
    stage.set_joints({"head_yaw": 0.6, "head_pitch": 0.4, "left_knee": 1.0, "right_hip_roll": -0.1})
    stage.settle_observer_on_ground()
    pose = HeadKinematics().camera_pose(SensorReader(stage.model, OBSERVER).read(stage.data))
    r_true, t_true = _truth_camera(stage)
    assert np.allclose(pose.rotation, r_true, atol=1e-9)
    assert np.allclose(pose.translation, t_true, atol=1e-9)


def test_pixel_ground_round_trip_and_sphere():
    from perception.kinematics import CameraPose

    intr = CameraIntrinsics.from_fovy(45.0, 320, 240)
    pitch = 0.4
    rot = np.array([[math.cos(pitch), 0, math.sin(pitch)], [0, 1, 0], [-math.sin(pitch), 0, math.cos(pitch)]])
    pose = CameraPose(rotation=rot, translation=np.array([0.0, 0.0, 0.4]))
    pts = np.array([[1.0, 0.2, 0.0], [2.5, -0.6, 0.0]])
    uv = project_points(pose, intr, pts)
    back = pixel_to_ground(pose, intr, uv[:, 0], uv[:, 1])
    assert np.allclose(back, pts, atol=1e-9)
    assert np.isnan(pixel_to_ground(pose, intr, 160, -400)).all()  # above the horizon
    centre = np.array([1.5, 0.3, 0.0725])
    uv0 = project_points(pose, intr, centre[None])[0]
    r_px = intr.fy * math.tan(math.asin(0.0725 / np.linalg.norm(centre - pose.translation)))
    on_plane, _, _ = sphere_from_circle(pose, intr, uv0[0], uv0[1], r_px, 0.0725)
    assert np.linalg.norm(on_plane - centre) < 0.01


def test_scalar_projections_match_the_vectorised_ones():
    intr = CameraIntrinsics.from_fovy(45.0, 320, 240)
    rng = np.random.default_rng(3)
    for _ in range(20):
        yaw, pitch, roll = rng.uniform(-1, 1), rng.uniform(0.1, 0.9), rng.uniform(-0.2, 0.2)
        pose = camera_pose(yaw, pitch, roll, [0.1, -0.2, 0.45])
        u, v = rng.uniform(0, 320), rng.uniform(0, 240)
        for z in (0.0, 0.035):
            ref = pixel_to_ground(pose, intr, u, v, z)[0]
            got = ground_point(pose, intr, u, v, z)
            if np.isnan(ref).any():
                assert got is None
            else:
                assert np.allclose(got, ref, atol=1e-9)
        p = rng.uniform([-1, -2, 0], [4, 2, 1.3])
        ref_uv = project_points(pose, intr, p[None])[0]
        got_uv = project_point(pose, intr, *p)
        assert got_uv is None if np.isnan(ref_uv).any() else np.allclose(got_uv, ref_uv, atol=1e-9)
    assert ground_point(pose, intr, 160, -400) is None  # above the horizon
    assert project_point(pose, intr, *(pose.translation - pose.rotation[:, 0])) is None  # behind the camera


def test_intrinsics_come_from_the_model(stage):
    cam = HeadCamera(stage.model, OBSERVER, CameraConfig(width=160, height=120))
    fovy = stage.model.cam_fovy[cam.cam_id]
    assert cam.intrinsics.fy == pytest.approx(60.0 / math.tan(math.radians(fovy) / 2))
    assert cam.intrinsics.cx == 80.0


def test_bad_camera_input_is_refused(stage):
    with pytest.raises(ValueError, match="unknown camera"):
        HeadCamera(stage.model, "home_9")
    with pytest.raises(ValueError, match="positive number of pixels"):
        CameraConfig(width=0)
    with pytest.raises(ValueError, match="above the physics rate"):
        HeadCamera(stage.model, OBSERVER, CameraConfig(rate_hz=1000.0))
    with pytest.raises(ValueError, match="positive number of Hz"):
        CameraConfig(rate_hz=0)
    with pytest.raises(ValueError, match="imu_quat"):
        HeadKinematics().camera_pose(Proprioception(time=0.0, imu_quat=np.zeros(4)))
    with pytest.raises(ValueError, match="imu_quat"):
        HeadKinematics().camera_pose(Proprioception(time=0.0, imu_quat=np.array([1.0, np.nan, 0.0, 0.0])))
    with pytest.raises(ValueError, match="20 encoder angles"):
        HeadKinematics().camera_pose(Proprioception(time=0.0, joint_pos=np.zeros(19)))
    with pytest.raises(ValueError, match="no sensor named 'home_9/.*prefix right"):
        SensorReader(stage.model, "home_9")


def test_camera_fires_at_its_rate(stage):
    cam = HeadCamera(stage.model, OBSERVER, CameraConfig(rate_hz=15.0))
    fired = sum(cam.due(k * stage.model.opt.timestep) for k in range(500))  # 1 s of physics
    assert fired == 15


def test_cli_refuses_bad_frames(capsys):
    from matches.cli import main

    assert main(["perception-eval", "--frames", "0"]) == 2
    assert "--frames must be positive" in capsys.readouterr().err
