"""A robot from a URDF or MJCF file as a `RobotModel`: what the built-in description computes
from its parameters, measured on the file instead.

`load_file_robot(path)` checks the file (robot_models/model_file.py), measures the legs (thigh,
shin, ankle, hip width) at the joint anchors in the zero pose, and derives the standing pose the
way the built-in robot's is made: knees bent `stand_knee_bend_deg`, trunk upright, soles flat and
`stand_feet_spacing` apart. The pose is solved on MuJoCo's own kinematics of the file (a damped
least-squares IK per leg), so the signs of a model's joint axes do not matter. A model whose legs
cannot reach it is a RobotFileError that says so.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from .description import SIDES, ActuatorSpec, CameraSpec
from .file_robot_mjcf import _keep_only_the_robot, add_robot_file
from .model_file import ARM_JOINT_NAMES, RobotFileError, RobotFileReport, inspect_robot_file, load_robot_spec

#: m: the soles' centres stand at least this much wider than a foot, or placo shrinks every step.
FEET_GAP = 0.034
#: The standing pose's arms and head (rad, placo's signs), as the built-in robot's: arms a
#: little out and bent, the head looking 20 deg down. Clipped to a model's limits.
STAND_UPPER_BODY = {
    "left_shoulder_roll": math.radians(8.0),
    "right_shoulder_roll": -math.radians(8.0),
    "left_elbow": -math.radians(30.0),
    "right_elbow": -math.radians(30.0),
    "head_pitch": math.radians(20.0),
}
LEG = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")


def _without_world_extras(path: str) -> mujoco.MjSpec:
    spec, _ = load_robot_spec(path)
    _keep_only_the_robot(spec)
    return spec


@dataclass(frozen=True)
class LegGeometry:
    """The left leg's bones (m), measured between joint anchors with every joint at zero."""

    thigh: float  # hip pitch axis to knee axis
    shin: float  # knee axis to ankle pitch axis
    ankle: float  # ankle pitch axis to the sole frame
    hip_y: float  # hip pitch axis's lateral offset from the trunk origin


@dataclass(frozen=True)
class FileRobot:
    """A robot model file with the project's servo and camera; see the module docstring."""

    path: str
    report: RobotFileReport
    legs: LegGeometry
    actuator: ActuatorSpec
    camera: CameraSpec
    stand_knee_bend_deg: float
    stand_feet_spacing: float
    digest: str  # the file's bytes
    limits: tuple[tuple[str, tuple[float, float]], ...] = field(repr=False)
    pose: tuple[tuple[str, float], ...] = field(repr=False)
    sole_height: float = field(repr=False)

    @property
    def foot_length(self) -> float:
        return self.report.foot_size_m[0]

    @property
    def foot_width(self) -> float:
        return self.report.foot_size_m[1]

    def joint_limits(self) -> dict[str, tuple[float, float]]:
        return dict(self.limits)

    def standing_pose(self) -> dict[str, float]:
        return dict(self.pose)

    def standing_sole_height(self) -> float:
        return self.sole_height

    def leg_length(self) -> float:
        return self.report.leg_length_m

    def model_key(self) -> str:
        return hashlib.sha1(repr(self).encode()).hexdigest()[:16]

    def placo_xml(self) -> str:
        return _without_world_extras(self.path).to_xml()

    def add_to(self, spec, *, prefix, look, pos, yaw) -> None:
        add_robot_file(
            spec, self.path, prefix=prefix, pos=pos, yaw=yaw, servo=self.actuator, camera=self.camera, look=look
        )


def load_file_robot(
    path: str,
    *,
    servo: ActuatorSpec = ActuatorSpec(),
    camera: CameraSpec = CameraSpec(),
    stand_knee_bend_deg: float = 50.0,
    stand_feet_spacing: float | None = None,
) -> FileRobot:
    """The robot in `path`, measured and given its standing pose; RobotFileError if it cannot be."""
    spec, report = inspect_robot_file(path)
    if not report.has_arms:
        raise RobotFileError(
            f"robot model {path!r} has no arms, and the get-ups push the robot up with its hands "
            f"(gait/getup.py): give it {', '.join(ARM_JOINT_NAMES)}"
        )
    _keep_only_the_robot(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    legs = _leg_geometry(model, data)
    spacing = stand_feet_spacing
    if spacing is None:
        spacing = max(2 * legs.hip_y, report.foot_size_m[1] + FEET_GAP)
    limits = {model.joint(j).name: (float(model.jnt_range[j][0]), float(model.jnt_range[j][1])) for j in _hinges(model)}
    pose, sole_height = _standing_pose(model, legs, spacing, math.radians(stand_knee_bend_deg), limits, path)
    with open(path, "rb") as f:
        digest = hashlib.sha1(f.read()).hexdigest()[:16]
    return FileRobot(
        path=path,
        report=report,
        legs=legs,
        actuator=servo,
        camera=camera,
        stand_knee_bend_deg=stand_knee_bend_deg,
        stand_feet_spacing=spacing,
        digest=digest,
        limits=tuple(sorted(limits.items())),
        pose=tuple(sorted(pose.items())),
        sole_height=sole_height,
    )


def _hinges(model: mujoco.MjModel) -> list[int]:
    return [j for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]


def _in_trunk(model: mujoco.MjModel, data: mujoco.MjData, point: np.ndarray) -> np.ndarray:
    trunk = model.body("trunk").id
    return data.xmat[trunk].reshape(3, 3).T @ (point - data.xpos[trunk])


def _frame_pose(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> tuple[np.ndarray, np.ndarray]:
    """A site's or body's position and rotation matrix in the trunk's frame."""
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if sid >= 0:
        pos, R = data.site_xpos[sid], data.site_xmat[sid].reshape(3, 3)
    else:
        body = model.body(name).id
        pos, R = data.xpos[body], data.xmat[body].reshape(3, 3)
    trunk = model.body("trunk").id
    R_trunk = data.xmat[trunk].reshape(3, 3)
    return R_trunk.T @ (pos - data.xpos[trunk]), R_trunk.T @ R


def _leg_geometry(model: mujoco.MjModel, data: mujoco.MjData) -> LegGeometry:
    anchor = {j: data.xanchor[model.joint(f"left_{j}").id].copy() for j in ("hip_pitch", "knee", "ankle_pitch")}
    anchor = {j: _in_trunk(model, data, a) for j, a in anchor.items()}
    sole, _ = _frame_pose(model, data, "left_foot")
    return LegGeometry(
        thigh=float(np.linalg.norm(anchor["knee"] - anchor["hip_pitch"])),
        shin=float(np.linalg.norm(anchor["ankle_pitch"] - anchor["knee"])),
        ankle=float(np.linalg.norm(sole - anchor["ankle_pitch"])),
        hip_y=round(float(abs(anchor["hip_pitch"][1])), 9),
    )


def _rotation_error(R: np.ndarray, R_target: np.ndarray) -> np.ndarray:
    """The rotation vector taking R to R_target (world frame)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, (R_target @ R.T).flatten())
    vel = np.zeros(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


def _standing_pose(
    model: mujoco.MjModel,
    legs: LegGeometry,
    spacing: float,
    bend: float,
    limits: dict[str, tuple[float, float]],
    path: str,
) -> tuple[dict[str, float], float]:
    """Each leg solved so that its sole lies flat (as in the zero pose), `spacing` / 2 out to its
    side, under its hip, at the height a knee bent by `bend` puts it; returns the pose and the
    trunk origin's height above the soles."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    q = data.qpos.copy()
    zero = {side: _frame_pose(model, data, f"{side}_foot") for side in SIDES}
    hip_to_ankle = (legs.thigh + legs.shin) * math.cos(bend / 2)
    lateral = spacing / 2 - legs.hip_y
    if abs(lateral) >= hip_to_ankle:
        raise RobotFileError(f"robot model {path!r}: feet {spacing:.3f} m apart are out of the legs' reach")
    drop = (legs.thigh + legs.shin) - math.sqrt(hip_to_ankle**2 - lateral**2)
    adr = {name: model.jnt_qposadr[model.joint(name).id] for name in limits}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        names = [f"{side}_{j}" for j in LEG]
        # Seed the bend with the signs this model's axes need (a knee that bends backward,
        # a hip that brings the knee forward): the solver alone can stick at straight legs.
        for joint, moves, toward in (("knee", "ankle_pitch", -1.0), ("hip_pitch", "knee", 1.0)):
            qadr = adr[f"{side}_{joint}"]
            sign_needed = _bend_sign(model, data, q, qadr, f"{side}_{moves}", toward)
            q[qadr] = sign_needed * (bend if joint == "knee" else bend / 2)
        pos0, R0 = zero[side]
        target = np.array([pos0[0], sign * spacing / 2, pos0[2] + drop])
        q = _solve_leg(model, data, q, [adr[n] for n in names], [limits[n] for n in names], f"{side}_foot", target, R0)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        pos, R = _frame_pose(model, data, f"{side}_foot")
        if np.linalg.norm(pos - target) > 1e-4 or np.linalg.norm(_rotation_error(R, R0)) > 1e-3:
            raise RobotFileError(
                f"robot model {path!r}: no standing pose with knees bent {math.degrees(bend):.0f} deg and feet "
                f"{spacing:.3f} m apart is within the {side} leg's joint limits; set stand_knee_bend_deg or "
                "stand_feet_spacing under [robot]"
            )
    pose = {name: float(q[adr[name]]) for name in limits}
    for name, angle in STAND_UPPER_BODY.items():
        if name in pose:
            lo, hi = limits[name]
            pose[name] = min(max(angle, lo), hi)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    sole_height = -min(_frame_pose(model, data, f"{s}_foot")[0][2] for s in SIDES)
    return pose, float(sole_height)


def _bend_sign(model, data, q: np.ndarray, qadr: int, moved_joint: str, toward: float) -> float:
    """+1 or -1: the sign of joint angle that moves `moved_joint`'s anchor along `toward` * x."""
    probe = q.copy()
    probe[qadr] = 0.3
    data.qpos[:] = probe
    mujoco.mj_kinematics(model, data)
    x = _in_trunk(model, data, data.xanchor[model.joint(moved_joint).id])[0]
    probe[qadr] = -0.3
    data.qpos[:] = probe
    mujoco.mj_kinematics(model, data)
    x_other = _in_trunk(model, data, data.xanchor[model.joint(moved_joint).id])[0]
    return 1.0 if toward * (x - x_other) > 0 else -1.0


def _solve_leg(model, data, q, adrs, ranges, frame, target, R_target, iterations: int = 200) -> np.ndarray:
    """Damped least squares on the sole frame's position and orientation, finite-difference
    Jacobian, joints kept in their ranges."""
    q = q.copy()
    eps = 1e-6
    for _ in range(iterations):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        pos, R = _frame_pose(model, data, frame)
        err = np.concatenate([target - pos, _rotation_error(R, R_target)])
        if np.linalg.norm(err) < 1e-7:
            break
        J = np.zeros((6, len(adrs)))
        for i, a in enumerate(adrs):
            probe = q.copy()
            probe[a] += eps
            data.qpos[:] = probe
            mujoco.mj_kinematics(model, data)
            p2, R2 = _frame_pose(model, data, frame)
            J[:3, i] = (p2 - pos) / eps
            J[3:, i] = -_rotation_error(R2, R) / eps
        step = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
        for i, (a, (lo, hi)) in enumerate(zip(adrs, ranges)):
            q[a] = min(max(q[a] + step[i], lo), hi)
    return q
