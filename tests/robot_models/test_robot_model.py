"""The robot description compiles into a DARwIn-OP-like humanoid that placo and MuJoCo read alike."""

import math

import mujoco
import numpy as np
import pytest

from matches.arena import RobotPlacement, TeamSetup, WorldConfig, build_world
from robot_models import DARWIN_OP, HEAD_CAMERA, RobotDescription, joint_names, robot_spec
from robot_models.description import LinkMass


@pytest.fixture(scope="module")
def model():
    return robot_spec(DARWIN_OP).compile()


def test_twenty_actuated_joints_with_darwin_limits(model):
    assert model.nu == 20
    names = [model.actuator(i).name for i in range(model.nu)]
    assert names == joint_names()
    limits = DARWIN_OP.joint_limits()
    for name in names:
        j = model.joint(name)
        assert model.jnt_limited[j.id], name
        assert np.allclose(model.jnt_range[j.id], limits[name]), name
        a = model.actuator(name)
        assert model.actuator_forcerange[a.id][1] == pytest.approx(2.5)
    # DARwIn-OP's knee bends -6..130 deg; the left hip roll mirrors the right one.
    assert np.degrees(model.jnt_range[model.joint("right_knee").id]) == pytest.approx([-6, 130])
    assert np.degrees(model.jnt_range[model.joint("left_hip_roll").id]) == pytest.approx([-59, 45])


def test_mass_height_and_bmi_fit_kidsize(model):
    mass = mujoco.mj_getTotalmass(model)
    assert 2.5 <= mass <= 3.5
    data = mujoco.MjData(model)  # qpos0: straight legs, upright
    mujoco.mj_forward(model, data)
    head = model.geom("head_shell").id
    top = data.geom_xpos[head][2] + model.geom_size[head][2]
    sole = data.site_xpos[model.site("left_foot").id][2]
    height = top - sole
    assert 0.42 <= height <= 0.50
    assert 5 <= mass / height**2 <= 30


def test_head_camera_has_darwin_field_of_view(model):
    cam = model.camera(HEAD_CAMERA)
    fovy = model.cam_fovy[cam.id]
    hfov = 2 * math.degrees(math.atan(math.tan(math.radians(fovy) / 2) * 4 / 3))
    assert hfov == pytest.approx(58.0, abs=0.1)
    fx, fy, cx, cy = DARWIN_OP.camera.intrinsics(320, 240)
    assert (cx, cy) == (160, 120) and fx == pytest.approx(160 / math.tan(math.radians(29)), rel=1e-6)


def test_sensors_present(model):
    for name in ["imu_quat", "imu_gyro", "imu_accel", "left_foot_touch", "right_foot_touch"]:
        assert model.sensor(name).id >= 0
    assert sum(1 for i in range(model.nsensor) if model.sensor(i).name.endswith("_pos")) == 20


def _single_robot_world():
    return build_world(WorldConfig(teams=(TeamSetup("home", (RobotPlacement(1, 0.0, 0.0),)),)))


def test_standing_pose_holds_upright_for_ten_seconds():
    world = _single_robot_world()
    model, data = world.model, world.make_data()
    trunk = model.body("home_1/trunk").id
    z0 = data.xpos[trunk][2]
    worst_tilt = 0.0
    for _ in range(int(10.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        worst_tilt = max(worst_tilt, math.degrees(math.acos(np.clip(data.xmat[trunk][8], -1, 1))))
    assert data.xpos[trunk][2] > z0 - 0.02
    assert worst_tilt < 5.0


def test_servo_speed_stays_near_mx28_no_load_speed():
    """A joint driven from one limit to the other never turns faster than the MX-28's 5.76 rad/s."""
    world = _single_robot_world()
    model, data = world.model, world.make_data()
    model.opt.gravity[:] = 0
    j = model.joint("home_1/left_elbow")
    dof = model.jnt_dofadr[j.id]
    data.ctrl[model.actuator("home_1/left_elbow").id] = model.jnt_range[j.id][1]
    peak = 0.0
    for _ in range(500):
        mujoco.mj_step(model, data)
        peak = max(peak, abs(data.qvel[dof]))
    assert 4.0 < peak <= 5.8


def test_placo_and_mujoco_agree_on_mass_com_and_frames(robot_files):
    import placo
    import pinocchio as pin

    robot = placo.HumanoidRobot(robot_files["robot_placo"], placo.Flags.mjcf)
    model = mujoco.MjModel.from_xml_path(robot_files["robot"])
    data = mujoco.MjData(model)
    assert pin.computeTotalMass(robot.model) == pytest.approx(mujoco.mj_getTotalmass(model), abs=1e-9)
    rng = np.random.default_rng(7)
    limits = DARWIN_OP.joint_limits()
    for _ in range(20):
        q = {n: rng.uniform(*limits[n]) for n in joint_names()}
        pos = rng.uniform(-1, 1, 3)
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        data.qpos[:3], data.qpos[3:7] = pos, quat
        for name, value in q.items():
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = value
            robot.set_joint(name, value)
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        T = np.eye(4)
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, quat)
        T[:3, :3], T[:3, 3] = rot.reshape(3, 3), pos
        robot.set_T_world_frame("trunk", T)
        robot.update_kinematics()
        com_mj = data.subtree_com[model.body("trunk").id]
        assert np.linalg.norm(robot.com_world() - com_mj) < 1e-3
        for frame in ("trunk", "left_foot", "right_foot", "camera"):
            if frame == "trunk":
                p, R = data.xpos[model.body(frame).id], data.xmat[model.body(frame).id].reshape(3, 3)
            else:
                p, R = data.site_xpos[model.site(frame).id], data.site_xmat[model.site(frame).id].reshape(3, 3)
            Tp = robot.get_T_world_frame(frame)
            assert np.linalg.norm(Tp[:3, 3] - p) < 1e-3, frame
            angle = math.degrees(math.acos(np.clip((np.trace(Tp[:3, :3].T @ R) - 1) / 2, -1, 1)))
            assert angle < 0.5, frame


@pytest.mark.parametrize("field_name", ["thigh_length", "hip_offset_y", "foot_width"])
def test_negative_dimension_is_refused_by_name(field_name):
    with pytest.raises(ValueError, match=field_name):
        RobotDescription(**{field_name: -0.01})


def test_bad_link_mass_is_refused():
    masses = dict(DARWIN_OP.masses)
    masses["thigh"] = LinkMass(-0.1)
    with pytest.raises(ValueError, match="thigh"):
        RobotDescription(masses=masses)


def test_description_is_data_a_longer_leg_changes_both_engines(tmp_path):
    """Regenerating from a changed description moves the sole in MuJoCo (placo reads the same file)."""
    from robot_models import write_robot_files

    longer = DARWIN_OP.with_changes(thigh_length=0.11)
    paths = write_robot_files(longer, str(tmp_path))
    model = mujoco.MjModel.from_xml_path(paths["robot_placo"])
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sole = data.site_xpos[model.site("left_foot").id][2]
    assert sole == pytest.approx(-(longer.hip_offset_z + longer.leg_length()), abs=1e-9)
