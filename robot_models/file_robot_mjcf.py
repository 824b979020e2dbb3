"""A robot from a model file (robot_models/model_file.py) in a MuJoCo world, with what the
project adds to every robot: the servos, the sensors the gait and perception read, and the head
camera, under the same names as the built-in robot's (robot_models/mjcf.py), so that
`SensorReader` and `RobotIO` read and drive it unchanged.

What an MJCF file brings besides the robot's bodies (a floor, lights, its own actuators, sensors,
cameras, keyframes, free joint) is removed. Added: a free joint on `trunk`; on every joint the servo's damping,
armature and friction loss, and a position actuator clipped at the servo's torque within the
joint's range (the torque-speed line of `ActuatorSpec`); the `imu` site at the trunk with
`imu_quat`, `imu_gyro` and `imu_accel`; `<joint>_pos` encoders; a touch site over each sole
(`left_foot_touch`, `right_foot_touch`, sized to the measured foot); and `head_camera` at the
model's `camera` frame, looking along its +x with +z up; the team colour on every geom but the
feet, and the player number on the trunk.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .description import SIDES, ActuatorSpec, CameraSpec
from .digits import add_number_geoms
from .mjcf import CAMERA_TO_MUJOCO, HEAD_CAMERA, IMU_SITE, SOLE_GREY, RobotLook, add_servos_and_sensors
from .model_file import RobotFileReport, inspect_robot_file

#: m: the sole touch sites' thickness (the contact they collect is the sole's, a few mm deep).
SOLE_SITE_HALF_HEIGHT = 0.005
#: m the sole touch sites reach past the foot's outline: a box foot's contacts sit on its corners,
#: exactly on an outline-sized site's edge, where rounding decides whether they count.
SOLE_SITE_MARGIN = 0.002


def _frame_parent(spec: mujoco.MjSpec, name: str) -> tuple[mujoco.MjsBody, list[float], list[float]]:
    """The body a frame is on and its pose there: a site's body and pose, or the body itself."""
    site = spec.site(name)
    if site is not None:
        return site.parent, list(site.pos), list(site.quat)
    return spec.body(name), [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]


def _keep_only_the_robot(robot: mujoco.MjSpec) -> None:
    """Removes what an MJCF robot file may bring besides its bodies: a floor and lights, its own
    actuators, sensors, cameras, keyframes and free joint. The project adds its own, by the names
    the readers look for; the world brings the ground."""
    elements = [*robot.worldbody.geoms, *robot.worldbody.lights, *robot.actuators, *robot.sensors, *robot.cameras]
    elements += [*robot.keys, *(j for j in robot.body("trunk").joints if j.type == mujoco.mjtJoint.mjJNT_FREE)]
    for element in elements:
        robot.delete(element)
    robot.nkey = 0  # the size attribute keyframes leave behind


def _exclude_jointed_neighbours(robot: mujoco.MjSpec) -> None:
    """No contact between a solid link and the next solid link up its chain. MuJoCo leaves out
    only a body's contacts with its parent, but a URDF hip or ankle is a stack of geom-less links
    on joints at one point, so the thigh's parent is not the trunk that its collision box meets
    at every step; collision shapes of jointed neighbours overlap in most real models."""
    for body in robot.bodies:
        if not body.geoms or body.name == "world":
            continue
        up = body.parent
        while up.name != "world" and not up.geoms:
            up = up.parent
        if up.name != "world" and up is not body.parent:
            robot.add_exclude(bodyname1=up.name, bodyname2=body.name)


def _wear_team_colours(robot: mujoco.MjSpec, look: RobotLook, feet: set[str]) -> None:
    """The jersey: every geom in the team colour but the feet (grey soles, as the built-in
    robot's), and the player number on the trunk's front and back. Perception tells robots and
    teams apart by these colours (perception/obstacles.py); a robot in the file's own colours
    would be invisible to every other robot."""
    for geom in robot.geoms:
        if geom.name.startswith("number_"):
            continue
        geom.material = ""
        geom.rgba = list(SOLE_GREY) if geom.parent.name in feet else [*look.team_color, 1.0]
    trunk = robot.body("trunk")
    box = next((g for g in trunk.geoms if g.type == mujoco.mjtGeom.mjGEOM_BOX), None)
    numbered = any(g.name.startswith("number_") for g in trunk.geoms)  # a file of this project's robots
    if box is None or numbered:  # the number needs a flat chest to sit on
        return
    half_x, _, half_z = box.size
    for face in (1.0, -1.0):
        add_number_geoms(
            trunk,
            look.number,
            prefix=f"number_{'front' if face > 0 else 'back'}_",
            centre=(box.pos[0] + face * (half_x + 0.003), box.pos[1], box.pos[2]),
            facing=face,
            height=min(0.06, 1.2 * half_z),
        )


def add_robot_file(
    spec: mujoco.MjSpec,
    path: str,
    *,
    prefix: str = "",
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    yaw: float = 0.0,
    servo: ActuatorSpec = ActuatorSpec(),
    camera: CameraSpec = CameraSpec(),
    look: RobotLook = RobotLook(),
) -> RobotFileReport:
    """Attaches the robot in `path` to `spec` under `prefix`, its trunk at `pos` turned by `yaw`;
    returns the file's report. A RobotFileError for a model that is not a drivable humanoid."""
    robot, report = inspect_robot_file(path)
    _keep_only_the_robot(robot)
    trunk = robot.body("trunk")
    trunk.pos, trunk.quat = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]  # placed by `pos` and `yaw` alone
    trunk.add_freejoint(name="root")
    joints = [j for j in report.joints if robot.joint(j) is not None]
    for name in joints:
        joint = robot.joint(name)
        joint.damping = [servo.damping, 0.0, 0.0]  # linear: the back-EMF line
        joint.armature, joint.frictionloss = servo.armature, servo.frictionloss
    _exclude_jointed_neighbours(robot)
    _wear_team_colours(robot, look, {sole.body for sole in report.soles})
    if robot.site(IMU_SITE) is None:  # an MJCF file of this project's robots has them already
        robot.body("trunk").add_site(name=IMU_SITE, size=[0.005, 0, 0])
    length, width = report.foot_size_m
    for side, sole in zip(SIDES, report.soles):
        if robot.site(f"{side}_sole_touch") is not None:
            continue
        robot.body(sole.body).add_site(
            name=f"{side}_sole_touch",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[length / 2 + SOLE_SITE_MARGIN, width / 2 + SOLE_SITE_MARGIN, SOLE_SITE_HALF_HEIGHT],
            pos=list(sole.pos),
            quat=list(sole.quat),
        )
    body, at, quat = _frame_parent(robot, "camera")
    lens = np.zeros(4)
    mujoco.mju_mulQuat(lens, np.array(quat, dtype=float), CAMERA_TO_MUJOCO)
    body.add_camera(name=HEAD_CAMERA, pos=at, quat=lens.tolist(), fovy=camera.vertical_fov_deg)
    add_servos_and_sensors(robot, {name: tuple(robot.joint(name).range) for name in joints}, servo)
    frame = spec.worldbody.add_frame(pos=list(pos), quat=[math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    spec.attach(robot, prefix=prefix, frame=frame)
    return report
