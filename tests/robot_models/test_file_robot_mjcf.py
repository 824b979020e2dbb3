"""A robot from a URDF in a MuJoCo world (robot_models/file_robot_mjcf.py): the project's servos,
sensors and head camera under the built-in robot's names, so the same readers drive it, beside a
robot of the built-in kind in one world."""

import os
import sys

import mujoco
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from humanoid_urdf import write_humanoid  # noqa: E402

from robot_models import DARWIN_OP, RobotLook, add_robot, write_robot_files  # noqa: E402
from robot_models.description import ActuatorSpec  # noqa: E402
from robot_models.file_robot_mjcf import add_robot_file  # noqa: E402
from robot_models.mjcf import HEAD_CAMERA  # noqa: E402
from robot_models.pitch_mjcf import pitch_spec  # noqa: E402
from robot_models.proprioception import JOINTS  # noqa: E402
from robot_models.robot_io import RobotIO  # noqa: E402

#: The fixture's trunk origin above its soles with straight legs: hips 0.06 m down, then the leg.
TRUNK_ABOVE_SOLES = 0.06 + 2 * 0.093 + 0.033


def _world(urdf: str, gravity: bool = True):
    spec = pitch_spec()
    add_robot(spec, DARWIN_OP, prefix="home_1/", look=RobotLook(), pos=(-1.0, 0.0, DARWIN_OP.standing_sole_height()))
    report = add_robot_file(spec, urdf, prefix="away_1/", pos=(1.0, 0.0, TRUNK_ABOVE_SOLES + 0.002), yaw=np.pi)
    model = spec.compile()
    if not gravity:
        model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data, report


def test_a_urdf_robot_beside_a_built_in_one_is_read_and_driven_by_the_same_readers(tmp_path):
    model, data, report = _world(write_humanoid(str(tmp_path)))
    home, away = RobotIO(model, "home_1/"), RobotIO(model, "away_1/")
    assert home.read(data).joint_pos.shape == away.read(data).joint_pos.shape == (len(JOINTS),)
    # The head camera looks along the robot's heading (turned by pi: world -x), image up = world up.
    view = data.cam("away_1/" + HEAD_CAMERA).xmat.reshape(3, 3)
    assert -view[:, 2] == pytest.approx([-1.0, 0.0, 0.0], abs=1e-9) and view[:, 1] == pytest.approx([0, 0, 1], abs=1e-9)
    # Turned by pi: its IMU says so, and it stands on its soles, which carry its weight.
    p = away.read(data)
    assert abs(abs(p.imu_quat[0]) - 0.0) < 1e-6 and abs(abs(p.imu_quat[3]) - 1.0) < 1e-6
    hold = np.zeros(len(JOINTS))
    for _ in range(100):  # 0.2 s
        away.write(data, hold)
        mujoco.mj_step(model, data)
    after = away.read(data)
    assert after.foot_touch.sum() == pytest.approx(report.mass_kg * 9.81, rel=0.05)
    assert after.foot_touch[0] == pytest.approx(after.foot_touch[1], rel=0.1) and after.tilt() < 0.01


def test_its_servos_follow_a_target_no_faster_than_the_servo_s_line(tmp_path):
    model, data, _ = _world(write_humanoid(str(tmp_path)), gravity=False)
    away = RobotIO(model, "away_1/")
    knee = JOINTS.index("left_knee")
    targets = np.zeros(len(JOINTS))
    targets[knee] = 0.8
    fastest = 0.0
    for _ in range(500):  # 1 s
        away.write(data, targets)
        before = away.read(data).joint_pos[knee]
        mujoco.mj_step(model, data)
        fastest = max(fastest, abs(away.read(data).joint_pos[knee] - before) / model.opt.timestep)
    assert away.read(data).joint_pos[knee] == pytest.approx(0.8, abs=0.05)
    assert fastest <= ActuatorSpec().no_load_speed * 1.1


def test_an_mjcf_robot_file_with_its_own_floor_actuators_and_sensors_attaches_without_clashes(tmp_path):
    """The built-in robot's standalone file has a floor, a light, a keyframe, a free joint, its
    servos and sensors: they give way to the project's, under the readers' names."""
    spec = pitch_spec()
    add_robot_file(spec, write_robot_files(DARWIN_OP, str(tmp_path))["robot"], prefix="away_1/", pos=(1.0, 0.0, 0.3))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert RobotIO(model, "away_1/").read(data).joint_pos.shape == (len(JOINTS),)
    assert model.nu == len(JOINTS) and model.nkey == 0
    floors = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    assert [model.geom(g).name for g in floors] == [model.geom(floors[0]).name] and "away_1" not in model.geom(
        floors[0]
    ).name


def test_a_file_robot_wears_its_team_s_colour_and_number(tmp_path):
    """Perception tells robots and teams apart by their jersey colour: a file robot in its own
    colours would be invisible to every other robot."""
    from robot_models.mjcf import SOLE_GREY

    spec = pitch_spec()
    away = RobotLook(team_color=(0.8, 0.1, 0.75), number=7)
    add_robot_file(spec, write_humanoid(str(tmp_path)), prefix="away_7/", pos=(0, 0, TRUNK_ABOVE_SOLES), look=away)
    model = spec.compile()
    rgba = {model.geom(g).name or str(g): model.geom_rgba[g] for g in range(model.ngeom)}
    trunk = [g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name == "away_7/trunk"]
    shins = [g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name == "away_7/left_knee_link"]
    feet = [g for g in range(model.ngeom) if model.body(model.geom_bodyid[g]).name == "away_7/left_foot_link"]
    for g in trunk[:1] + shins:
        assert model.geom_rgba[g] == pytest.approx([0.8, 0.1, 0.75, 1.0])
    assert all(model.geom_rgba[g] == pytest.approx(SOLE_GREY) for g in feet)
    assert any(name.startswith("away_7/number_front_0") for name in rgba)
