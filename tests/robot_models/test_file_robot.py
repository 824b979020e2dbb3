"""A robot model file as a RobotModel (robot_models/file_robot.py): its legs measured and its
standing pose solved on the file's own kinematics, the way the built-in robot's is computed."""

import math
import os
import sys

import mujoco
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
from humanoid_urdf import second_humanoid, write_humanoid  # noqa: E402

from robot_models import DARWIN_OP, write_robot_files  # noqa: E402
from robot_models.file_robot import load_file_robot  # noqa: E402
from robot_models.model_file import RobotFileError, load_robot_spec  # noqa: E402


def test_the_built_in_robot_from_its_own_file_stands_as_its_description_says(tmp_path):
    robot = load_file_robot(write_robot_files(DARWIN_OP, str(tmp_path))["robot"])
    expected = DARWIN_OP.standing_pose()
    assert set(robot.standing_pose()) == set(expected)
    for name, angle in robot.standing_pose().items():
        assert angle == pytest.approx(expected[name], abs=1e-6), name
    assert robot.standing_sole_height() == pytest.approx(DARWIN_OP.standing_sole_height(), abs=1e-6)
    assert robot.stand_feet_spacing == pytest.approx(DARWIN_OP.stand_feet_spacing, abs=1e-9)
    assert robot.model_key() != DARWIN_OP.model_key()


def test_a_urdf_robot_stands_with_flat_soles_apart_and_knees_bent(tmp_path):
    path = second_humanoid(str(tmp_path))
    robot = load_file_robot(path)
    model = load_robot_spec(path)[0].compile()
    data = mujoco.MjData(model)
    for name, angle in robot.standing_pose().items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    mujoco.mj_kinematics(model, data)
    trunk = data.body("trunk").xpos
    left, right = (data.body(f"{s}_foot") for s in ("left", "right"))
    for foot in (left, right):
        assert foot.xmat.reshape(3, 3) == pytest.approx(np.eye(3), abs=1e-4)  # flat, straight ahead
        assert trunk[2] - foot.xpos[2] == pytest.approx(robot.standing_sole_height(), abs=1e-5)
    assert left.xpos[1] - right.xpos[1] == pytest.approx(robot.stand_feet_spacing, abs=1e-5)
    assert robot.standing_pose()["left_knee"] == pytest.approx(math.radians(50), abs=1e-3)
    assert robot.standing_sole_height() < robot.leg_length() + 0.06  # the bend lowers the trunk


def test_feet_out_of_the_legs_reach_are_one_clear_error(tmp_path):
    with pytest.raises(RobotFileError, match="out of the legs' reach"):
        load_file_robot(write_humanoid(str(tmp_path)), stand_feet_spacing=0.6)


def test_a_pose_the_joint_limits_forbid_names_the_leg_and_what_to_set(tmp_path):
    path = write_humanoid(str(tmp_path))
    text = open(path).read().replace('lower="-2.5" upper="2.5"', 'lower="-0.2" upper="0.2"')
    with open(path, "w") as f:
        f.write(text)
    with pytest.raises(RobotFileError, match=r"within the left leg's joint limits; set stand_knee_bend_deg"):
        load_file_robot(path)


def test_the_second_humanoid_written_as_mjcf_loads_as_its_urdf_does(tmp_path):
    """The same robot from an MJCF file (MuJoCo's own writing of the URDF, meshes relative to it)."""
    urdf = second_humanoid(str(tmp_path))
    text = load_robot_spec(urdf)[0].to_xml().replace(str(tmp_path) + os.sep, "")
    assert 'file="kid_description/meshes/foot.stl"' in text
    mjcf = tmp_path / "second.xml"
    mjcf.write_text(text)
    from_urdf, from_mjcf = load_file_robot(urdf), load_file_robot(str(mjcf))
    assert from_mjcf.report.format == "mjcf" and from_mjcf.report.mass_kg == pytest.approx(from_urdf.report.mass_kg)
    assert from_mjcf.legs == from_urdf.legs
    assert from_mjcf.report.foot_size_m == pytest.approx(from_urdf.report.foot_size_m)
    for name, angle in from_urdf.standing_pose().items():
        assert from_mjcf.standing_pose()[name] == pytest.approx(angle, abs=1e-6)


def test_a_robot_without_arms_cannot_get_up_and_is_told_what_to_add(tmp_path):
    with pytest.raises(RobotFileError, match=r"has no arms, and the get-ups .* give it left_shoulder_pitch"):
        load_file_robot(write_humanoid(str(tmp_path), arms=False))
