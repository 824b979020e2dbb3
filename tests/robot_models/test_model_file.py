"""A robot from a model file (robot_models/model_file.py): a URDF with meshes, as a RoboCup team
has one, or an MJCF, checked for what the project drives and measured; a model that lacks a part,
is no humanoid or is broken is one clear error, also from `hsm-soccer model --robot`."""

import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))
from humanoid_urdf import write_humanoid  # noqa: E402

from matches.cli import main  # noqa: E402
from robot_models import DARWIN_OP, write_robot_files  # noqa: E402
from robot_models.model_file import RobotFileError, check_robot_file  # noqa: E402


def test_a_urdf_humanoid_with_package_meshes_loads_and_is_measured(tmp_path):
    report = check_robot_file(write_humanoid(str(tmp_path)))
    assert report.format == "urdf" and len(report.joints) == 20 and report.has_arms
    assert report.leg_length_m == pytest.approx(2 * 0.093 + 0.033, abs=1e-3)
    assert report.foot_size_m == pytest.approx((0.104, 0.066), abs=1e-3)  # from the STL the URI names
    assert report.mass_kg == pytest.approx(2.94, abs=1e-6)
    assert report.leg_length_m < report.camera_height_m < report.height_m


def test_longer_legs_measure_longer(tmp_path):
    short = check_robot_file(write_humanoid(str(tmp_path / "a")))
    long = check_robot_file(write_humanoid(str(tmp_path / "b"), leg_scale=1.3, arms=False))
    assert long.leg_length_m - short.leg_length_m == pytest.approx(0.3 * 2 * 0.093, abs=1e-3)
    assert not long.has_arms and len(long.joints) == 14


@pytest.mark.parametrize("leg_scale", [1.0, 1.3])
def test_placo_and_mujoco_read_a_urdf_alike(tmp_path, leg_scale):
    """The gait plans with placo, MuJoCo simulates: from the same file they must agree on mass,
    centre of mass and where the feet and the camera are, in any configuration."""
    import mujoco
    import numpy as np
    import placo

    from robot_models.model_file import load_robot_spec, resolved_urdf_text

    path = write_humanoid(str(tmp_path), leg_scale=leg_scale)
    robot = placo.HumanoidRobot(os.path.dirname(path), 0, resolved_urdf_text(path))
    model = load_robot_spec(path)[0].compile()
    data = mujoco.MjData(model)
    hinges = [model.joint(j).name for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    assert robot.total_mass() == pytest.approx(float(sum(model.body_mass)), abs=1e-9)
    rng = np.random.default_rng(0)
    for _ in range(20):
        for name, q in zip(hinges, rng.uniform(-0.6, 0.6, len(hinges))):
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = q
            robot.set_joint(name, q)
        mujoco.mj_forward(model, data)
        robot.update_kinematics()
        to_trunk = np.linalg.inv(robot.get_T_world_frame("trunk"))
        for frame in ("left_foot", "right_foot", "camera"):
            placo_xyz = (to_trunk @ robot.get_T_world_frame(frame))[:3, 3]
            assert placo_xyz == pytest.approx(data.body(frame).xpos - data.body("trunk").xpos, abs=1e-9)
        com = (to_trunk @ np.r_[robot.com_world(), 1.0])[:3]
        assert com == pytest.approx(data.subtree_com[0] - data.body("trunk").xpos, abs=1e-9)


def test_the_built_in_robot_loads_from_its_mjcf_file_with_its_description_s_figures(tmp_path):
    report = check_robot_file(write_robot_files(DARWIN_OP, str(tmp_path))["robot"])
    assert report.format == "mjcf" and report.has_arms
    assert report.leg_length_m == pytest.approx(DARWIN_OP.leg_length(), abs=2e-3)
    assert report.foot_size_m == pytest.approx((DARWIN_OP.foot_length, DARWIN_OP.foot_width), abs=2e-3)


def test_a_model_without_a_foot_frame_names_what_is_missing_and_what_it_has(tmp_path):
    with pytest.raises(RobotFileError, match=r"missing frames: left_foot\)") as err:
        check_robot_file(write_humanoid(str(tmp_path), left_foot_frame=False))
    assert "right_foot" in str(err.value).split("It has")[1]


def test_a_robot_arm_is_not_a_humanoid(tmp_path):
    arm = tmp_path / "arm.urdf"
    arm.write_text(
        '<robot name="arm"><link name="base"/><link name="upper"><inertial><mass value="1"/>'
        '<inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>'
        '<joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    with pytest.raises(RobotFileError, match=r"not a humanoid .*missing joints: left_hip_yaw.*It has joints: shoulder"):
        check_robot_file(str(arm))


@pytest.mark.parametrize(
    "name, text, message",
    [
        ("broken.urdf", "<robot name='x'><link name='a'>", "is not valid XML"),
        ("world.urdf", "<mujoco/>", "a URDF file starts with <robot>"),
        ("robot.stl", "solid", "give a .urdf or an MJCF .xml file"),
        (
            "nomesh.urdf",
            "<robot name='x'><link name='a'><collision><geometry><mesh filename='package://x/meshes/no.stl'/>"
            "</geometry></collision></link></robot>",
            "mesh 'package://x/meshes/no.stl' not found",
        ),
    ],
)
def test_an_unreadable_model_is_one_clear_error(tmp_path, name, text, message):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(RobotFileError, match=message):
        check_robot_file(str(path))
    with pytest.raises(RobotFileError, match="does not exist"):
        check_robot_file(str(tmp_path / "absent.urdf"))


def test_the_cli_checks_a_model_and_fails_cleanly_on_a_bad_one(tmp_path, capsys):
    assert main(["model", "--robot", write_humanoid(str(tmp_path))]) == 0
    assert "leg length: 0.219 m" in capsys.readouterr().out
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot")
    assert main(["model", "--robot", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hsm-soccer model: error: robot model") and "Traceback" not in err


def test_the_cli_prints_what_it_derives_for_a_model_and_its_robot_config(tmp_path, capsys):
    path = write_humanoid(str(tmp_path), leg_scale=1.3)
    config = tmp_path / "robot.toml"
    config.write_text("[robot]\n[robot.servo]\nstall_torque = 3.1\n[robot.walk]\nfoot_height = 0.03\n")
    assert main(["model", "--robot", path, "--robot-config", str(config)]) == 0
    text = capsys.readouterr().out
    assert "servo: stall 3.1 N*m" in text and "legs x1.25" in text and "foot lift 0.030 m" in text
