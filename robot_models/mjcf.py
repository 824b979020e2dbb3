"""Builds the humanoid's MJCF from a RobotDescription with mujoco.MjSpec.

One builder serves every use: a standalone robot file (with a floor, for viewing and drills), the
file placo loads (no floor, no free joint: placo adds its own floating base), and the robots of a
match world (each under its own name prefix such as ``home_1/``).

Frames follow placo's conventions: body ``trunk``, sites ``left_foot`` and ``right_foot`` (at the
soles, x forward, z up) and site ``camera`` (x along the optical axis, z up). Pinocchio reads sites as
frames, so placo finds them by name. The MuJoCo camera that renders the head view is ``head_camera``,
at the ``camera`` site.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from .description import JOINT_AXES, SIDES, ActuatorSpec, RobotDescription, joint_kind, joint_names
from .digits import add_number_geoms
from .robot_model import RobotModel

#: Frame names any model must provide for the gait and perception layers.
REQUIRED_FRAMES = ("trunk", "left_foot", "right_foot", "camera")
HEAD_CAMERA = "head_camera"
IMU_SITE = "imu"
#: MuJoCo cameras look along -z with +y up; the `camera` frame looks along +x with +z up.
CAMERA_TO_MUJOCO = np.array([0.5, 0.5, -0.5, -0.5])

BODY_GREY = (0.22, 0.22, 0.24, 1.0)
SOLE_GREY = (0.12, 0.12, 0.12, 1.0)
LIGHT_GREY = (0.55, 0.55, 0.58, 1.0)


@dataclass(frozen=True)
class RobotLook:
    """What tells one robot from another: team colour and player number."""

    team_color: tuple[float, float, float] = (0.10, 0.30, 0.95)
    number: int = 1

    def __post_init__(self) -> None:
        if not 0 <= self.number <= 99:
            raise ValueError(f"player number must be 0..99, got {self.number}")
        if len(self.team_color) != 3 or any(not 0.0 <= c <= 1.0 for c in self.team_color):
            raise ValueError(f"team_color must be three values in 0..1, got {self.team_color!r}")


def _quat_pitch(angle_rad: float) -> list[float]:
    return [math.cos(angle_rad / 2), 0.0, math.sin(angle_rad / 2), 0.0]


def _quat_yaw(angle_rad: float) -> list[float]:
    return [math.cos(angle_rad / 2), 0.0, 0.0, math.sin(angle_rad / 2)]


class _RobotBuilder:
    """Adds one robot's bodies, actuators and sensors to a spec, every name under `prefix`."""

    def __init__(self, spec: mujoco.MjSpec, desc: RobotDescription, prefix: str, look: RobotLook):
        self.spec = spec
        self.d = desc
        self.prefix = prefix
        self.look = look
        self.limits = desc.joint_limits()
        self.team_rgba = [*look.team_color, 1.0]

    def n(self, name: str) -> str:
        return self.prefix + name

    # ---- helpers -------------------------------------------------------------------------------

    def _body(self, parent, name: str, pos, mass_key: str | None, mirror: float = 1.0, quat=None):
        body = parent.add_body(name=self.n(name), pos=list(pos))
        if quat is not None:
            body.quat = quat
        if mass_key is not None:
            link = self.d.masses[mass_key]
            body.explicitinertial = True
            body.mass = link.mass
            body.ipos = [link.com[0], mirror * link.com[1], link.com[2]]
            body.iquat = [1.0, 0.0, 0.0, 0.0]
            body.inertia = list(link.diag_inertia())
        return body

    def _joint(self, body, name: str) -> None:
        act = self.d.actuator
        lo, hi = self.limits[name]
        body.add_joint(
            name=self.n(name),
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(JOINT_AXES[joint_kind(name)]),
            range=[lo, hi],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            damping=act.damping,
            armature=act.armature,
            frictionloss=act.frictionloss,
        )

    @staticmethod
    def _visual(body, **kw) -> None:
        body.add_geom(contype=0, conaffinity=0, group=1, **kw)

    @staticmethod
    def _collider(body, **kw) -> None:
        body.add_geom(group=0, **kw)

    # ---- parts ---------------------------------------------------------------------------------

    def build(self, parent, pos, yaw: float, floating: bool) -> None:
        d = self.d
        trunk = self._body(parent, "trunk", pos, "trunk", quat=_quat_yaw(yaw))
        if floating:
            trunk.add_freejoint(name=self.n("root"))
        tx, ty, tz = d.trunk_size
        self._collider(
            trunk,
            name=self.n("trunk_shell"),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[tx / 2, ty / 2, tz / 2],
            pos=[0, 0, (-d.trunk_centre_drop)],
            rgba=self.team_rgba,
        )
        # A grey chest plate over the jersey so the number stands out.
        self._visual(
            trunk,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.002, ty / 2 - 0.012, tz / 2 - 0.025],
            pos=[tx / 2 + 0.001, 0, (-d.trunk_centre_drop) + 0.005],
            rgba=list(BODY_GREY),
        )
        for face in (1.0, -1.0):
            add_number_geoms(
                trunk,
                self.look.number,
                prefix=self.n(f"number_{'front' if face > 0 else 'back'}_"),
                centre=(face * (tx / 2 + 0.003), 0.0, (-d.trunk_centre_drop) + 0.005),
                facing=face,
                height=0.06,
            )
        trunk.add_site(name=self.n(IMU_SITE), pos=[0, 0, 0], size=[0.005, 0, 0])
        self._head(trunk)
        for side in SIDES:
            self._arm(trunk, side)
            self._leg(trunk, side)

    def _head(self, trunk) -> None:
        d = self.d
        neck = self._body(trunk, "neck", (0, 0, d.neck_offset_z), "neck")
        self._joint(neck, "head_yaw")
        neck.add_site(name=self.n("head_base"), size=[0.004, 0, 0])  # placo's camera_look_at frame
        self._visual(
            neck, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.012, 0.01], pos=[0, 0, 0.01], rgba=list(BODY_GREY)
        )
        head = self._body(neck, "head", (0, 0, 0.02), "head")
        self._joint(head, "head_pitch")
        hx, hy, hz = d.head_size
        self._collider(
            head,
            name=self.n("head_shell"),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[hx / 2, hy / 2, hz / 2],
            pos=[0.005, 0, hz / 2],
            rgba=list(LIGHT_GREY),
        )
        # A team-coloured cap so robots are told apart from any side, cameras included.
        self._visual(
            head,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[hx / 2 + 0.002, hy / 2 + 0.002, 0.008],
            pos=[0.005, 0, hz - 0.004],
            rgba=self.team_rgba,
        )
        for y in (0.02, -0.02):
            self._visual(
                head,
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[0.008, 0, 0],
                pos=[hx / 2 + 0.003, y, 0.05],
                rgba=[0.1, 0.1, 0.1, 1],
            )
        cam = d.camera
        lens = _quat_pitch(math.radians(cam.pitch_deg))
        head.add_site(name=self.n("camera"), pos=list(cam.pos), quat=lens, size=[0.004, 0, 0])
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, np.array(lens), CAMERA_TO_MUJOCO)
        head.add_camera(name=self.n(HEAD_CAMERA), pos=list(cam.pos), fovy=cam.vertical_fov_deg, quat=quat.tolist())

    def _arm(self, trunk, side: str) -> None:
        d = self.d
        s = 1.0 if side == "left" else -1.0
        r = d.limb_radius
        shoulder = self._body(
            trunk, f"{side}_shoulder", (0, s * d.shoulder_offset_y, d.shoulder_offset_z), "shoulder", mirror=s
        )
        self._joint(shoulder, f"{side}_shoulder_pitch")
        upper = self._body(shoulder, f"{side}_upper_arm", (0, 0, 0), "upper_arm", mirror=s)
        self._joint(upper, f"{side}_shoulder_roll")
        self._visual(
            upper,
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[r, 0, 0],
            fromto=[0, 0, 0, 0, 0, -d.upper_arm_length],
            rgba=self.team_rgba,
        )
        lower = self._body(upper, f"{side}_lower_arm", (0, 0, -d.upper_arm_length), "lower_arm", mirror=s)
        self._joint(lower, f"{side}_elbow")
        self._collider(
            lower,
            name=self.n(f"{side}_forearm"),
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[r * 0.9, 0, 0],
            fromto=[0, 0, -0.01, 0, 0, -d.lower_arm_length + r],
            rgba=list(BODY_GREY),
        )

    def _leg(self, trunk, side: str) -> None:
        d = self.d
        s = 1.0 if side == "left" else -1.0
        r = d.limb_radius
        yaw = self._body(
            trunk, f"{side}_hip_yaw_link", (0, s * d.hip_offset_y, -d.hip_offset_z), "hip_yaw_link", mirror=s
        )
        self._joint(yaw, f"{side}_hip_yaw")
        roll = self._body(yaw, f"{side}_hip_roll_link", (0, 0, 0), "hip_roll_link", mirror=s)
        self._joint(roll, f"{side}_hip_roll")
        thigh = self._body(roll, f"{side}_thigh", (0, 0, 0), "thigh", mirror=s)
        self._joint(thigh, f"{side}_hip_pitch")
        self._visual(
            thigh,
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[r, 0, 0],
            fromto=[0, 0, -0.005, 0, 0, -d.thigh_length + 0.005],
            rgba=list(BODY_GREY),
        )
        shin = self._body(thigh, f"{side}_shin", (0, 0, -d.thigh_length), "shin", mirror=s)
        self._joint(shin, f"{side}_knee")
        self._collider(
            shin,
            name=self.n(f"{side}_shin_shell"),
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[r, 0, 0],
            fromto=[0, 0, -0.01, 0, 0, -d.calf_length + 0.012],
            rgba=self.team_rgba,
        )
        ankle = self._body(shin, f"{side}_ankle_link", (0, 0, -d.calf_length), "ankle_link", mirror=s)
        self._joint(ankle, f"{side}_ankle_pitch")
        foot = self._body(ankle, f"{side}_foot_link", (0, 0, 0), "foot_link", mirror=s)
        self._joint(foot, f"{side}_ankle_roll")
        t = d.sole_thickness
        self._collider(
            foot,
            name=self.n(f"{side}_sole"),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[d.foot_length / 2, d.foot_width / 2, t / 2],
            pos=[0, 0, -d.ankle_height + t / 2],
            rgba=list(SOLE_GREY),
            friction=[d.sole_friction, 0.005, 0.0001],
        )
        foot.add_site(
            name=self.n(f"{side}_sole_touch"),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[d.foot_length / 2 + 0.002, d.foot_width / 2 + 0.002, 0.006],
            pos=[0, 0, -d.ankle_height],
            rgba=[0, 0, 0, 0],
        )
        foot.add_site(name=self.n(f"{side}_foot"), pos=[0, 0, -d.ankle_height], size=[0.004, 0, 0])

    # ---- actuators, sensors, contact filters -------------------------------------------------------

    def add_actuators_and_sensors(self) -> None:
        ranges = {name: self.limits[name] for name in joint_names()}
        add_servos_and_sensors(self.spec, ranges, self.d.actuator, self.prefix)
        # Arms hang close to the trunk and the head sits on it: contacts there are modelling
        # artefacts, not events.
        for a, b in (("trunk", "left_lower_arm"), ("trunk", "right_lower_arm"), ("trunk", "head")):
            self.spec.add_exclude(bodyname1=self.n(a), bodyname2=self.n(b))


def add_servos_and_sensors(
    spec: mujoco.MjSpec, ranges: Mapping[str, tuple[float, float]], servo: ActuatorSpec, prefix: str = ""
) -> None:
    """What the readers (proprioception.SensorReader, robot_io.RobotIO) find on every robot, by
    name: a position servo clipped at `servo`'s torque on each joint of `ranges` (joint: its
    range), the `<joint>_pos` encoders, the three IMU sensors at the `imu` site and a touch sensor
    on each `<side>_sole_touch` site. The joints and sites must exist."""
    for name, (lo, hi) in ranges.items():
        a = spec.add_actuator(name=prefix + name, target=prefix + name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_position(kp=servo.kp)
        a.ctrlrange = [lo, hi]
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-servo.torque_limit, servo.torque_limit]
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    for name in ranges:
        spec.add_sensor(
            name=f"{prefix}{name}_pos",
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=prefix + name,
        )
    for suffix, kind in (
        ("imu_quat", mujoco.mjtSensor.mjSENS_FRAMEQUAT),
        ("imu_gyro", mujoco.mjtSensor.mjSENS_GYRO),
        ("imu_accel", mujoco.mjtSensor.mjSENS_ACCELEROMETER),
    ):
        spec.add_sensor(name=prefix + suffix, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=prefix + IMU_SITE)
    for side in SIDES:
        spec.add_sensor(
            name=f"{prefix}{side}_foot_touch",
            type=mujoco.mjtSensor.mjSENS_TOUCH,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{prefix}{side}_sole_touch",
        )


def configure_options(spec: mujoco.MjSpec, timestep: float = 0.002) -> None:
    """Physics options shared by every model we generate (why: see docs/robot.md)."""
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.degree = False
    spec.visual.quality.shadowsize = 0


def add_robot(
    spec: mujoco.MjSpec,
    desc: RobotDescription,
    *,
    prefix: str = "",
    look: RobotLook = RobotLook(),
    pos: tuple[float, float, float] | None = None,
    yaw: float = 0.0,
    floating: bool = True,
) -> None:
    """Adds one robot to `spec` under `prefix`, standing at `pos` (soles on z = 0 by default)."""
    if pos is None:
        pos = (0.0, 0.0, desc.standing_sole_height())
    builder = _RobotBuilder(spec, desc, prefix, look)
    builder.build(spec.worldbody, pos, yaw, floating)
    builder.add_actuators_and_sensors()


def add_floor(spec: mujoco.MjSpec, half_size: float = 3.0) -> None:
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[half_size, half_size, 0.1], rgba=[0.2, 0.55, 0.2, 1]
    )
    spec.worldbody.add_light(
        name="sun",
        pos=[0, 0, 4],
        dir=[0, 0, -1],
        castshadow=0,
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.8, 0.8, 0.8],
    )


def robot_spec(desc: RobotDescription, *, for_placo: bool = False, look: RobotLook = RobotLook()) -> mujoco.MjSpec:
    """A spec holding one robot: with a floor and a free joint, or bare for placo/pinocchio."""
    spec = mujoco.MjSpec()
    spec.modelname = "darwin_like"
    configure_options(spec)
    if not for_placo:
        add_floor(spec)
    add_robot(spec, desc, look=look, floating=not for_placo, pos=(0.0, 0.0, 0.0) if for_placo else None)
    if not for_placo:
        add_standing_keyframe(spec, desc)
    return spec


def standing_qpos(model: mujoco.MjModel, desc: RobotModel, prefix: str = "") -> np.ndarray:
    """model.qpos0 with this robot's joints set to the standing pose."""
    qpos = model.qpos0.copy()
    for name, angle in desc.standing_pose().items():
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, prefix + name)
        qpos[model.jnt_qposadr[jid]] = angle
    return qpos


def add_standing_keyframe(spec: mujoco.MjSpec, desc: RobotDescription) -> None:
    """A 'stand' keyframe (qpos and ctrl) so viewers and tests start from the standing pose."""
    model = spec.compile()
    qpos = standing_qpos(model, desc)
    pose = desc.standing_pose()
    ctrl = [pose[n] for n in joint_names()]
    spec.add_key(name="stand", qpos=qpos.tolist(), ctrl=ctrl)


def write_robot_files(desc: RobotDescription, out_dir: str) -> dict[str, str]:
    """Writes robot.xml (standalone) and robot_placo.xml (what placo loads). Returns the paths."""
    import os

    os.makedirs(out_dir, exist_ok=True)
    paths = {"robot": os.path.join(out_dir, "robot.xml"), "robot_placo": os.path.join(out_dir, "robot_placo.xml")}
    for key, for_placo in (("robot", False), ("robot_placo", True)):
        xml = robot_spec(desc, for_placo=for_placo).to_xml()
        atomic_write(paths[key], xml)
    return paths


def atomic_write(path: str, text: str) -> None:
    import os
    import tempfile

    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.basename(path))
    os.chmod(tmp, 0o644)
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)
