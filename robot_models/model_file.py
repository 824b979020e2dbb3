"""A robot from a model file: a URDF (what placo, pinocchio and ROS read) or an MJCF, checked for
what hsm-soccer needs to drive it, and measured.

Both formats go through MuJoCo's own compiler (MjSpec), so what is measured here is what MuJoCo
would simulate. Mesh paths are taken as real URDFs write them: relative to the model file, or
ROS-style ``package://<package>/<path>`` URIs, looked up in the model's folder and the folders
above it (a ROS package's layout: ``<package>/urdf/robot.urdf`` beside ``<package>/meshes/``).

What the robot must have, by name (placo's humanoid conventions, robot_models/description.py):
the twelve leg joints and the two head joints, and the frames ``trunk``, ``left_foot``,
``right_foot`` and ``camera`` (URDF links; MJCF bodies or sites). Arm joints with placo's names
are used when present. Anything missing is one `RobotFileError` that lists what is missing and
what the model has.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from .description import ARM_JOINTS, HEAD_JOINTS, LEG_JOINTS, SIDES
from .mjcf import REQUIRED_FRAMES

#: The joints a robot must have for the walk, the kicks and the head: legs and head.
REQUIRED_JOINTS: tuple[str, ...] = tuple(f"{s}_{j}" for s in SIDES for j in LEG_JOINTS) + tuple(HEAD_JOINTS)
#: The arm joints the get-ups and the fall pose use when a model has them.
ARM_JOINT_NAMES: tuple[str, ...] = tuple(f"{s}_{j}" for s in SIDES for j in ARM_JOINTS)
FORMATS = {".urdf": "urdf", ".xml": "mjcf", ".mjcf": "mjcf"}


class RobotFileError(ValueError):
    """A robot model file that cannot be read, or is not a humanoid this project can drive."""


@dataclass(frozen=True)
class RobotFileReport:
    """What a model file holds, measured in its zero pose (every joint at 0), legs straight down."""

    path: str
    format: str  # "urdf" or "mjcf"
    joints: tuple[str, ...]  # every hinge joint, in the model's order
    frames: tuple[str, ...]  # every body and site name
    has_arms: bool
    mass_kg: float
    height_m: float  # lowest to highest point of its geoms
    leg_length_m: float  # hip pitch axis to the sole frame (left leg)
    foot_size_m: tuple[float, float]  # length (x) and width (y) of the left foot's collision geoms
    camera_height_m: float  # above the sole frame
    soles: tuple[Sole, Sole]  # left, right

    def summary(self) -> list[str]:
        """The report as lines for a terminal."""
        arms = "with arms" if self.has_arms else "no arms (placo's arm joints missing)"
        return [
            f"model: {self.path} ({self.format})",
            f"mass: {self.mass_kg:.3f} kg, height: {self.height_m:.3f} m (zero pose)",
            f"leg length: {self.leg_length_m:.3f} m (hip pitch to sole), foot: {self.foot_size_m[0]:.3f} x "
            f"{self.foot_size_m[1]:.3f} m",
            f"camera: {self.camera_height_m:.3f} m above the soles",
            f"joints ({len(self.joints)}, {arms}): {', '.join(self.joints)}",
        ]


def _mesh_path(uri: str, model_dir: str) -> str:
    """A mesh filename as a URDF writes it -> an existing file, or a RobotFileError naming it."""
    if uri.startswith("file://"):
        uri = uri[len("file://") :]
    if uri.startswith("package://"):
        package, _, inside = uri[len("package://") :].partition("/")
        candidates = []
        folder = os.path.abspath(model_dir)
        while True:
            candidates += [os.path.join(folder, package, inside), os.path.join(folder, inside)]
            parent = os.path.dirname(folder)
            if parent == folder:
                break
            folder = parent
    else:
        candidates = [uri if os.path.isabs(uri) else os.path.join(model_dir, uri)]
    for path in candidates:
        if os.path.isfile(path):
            return path
    where = candidates[0] + (" and in the folders above" if len(candidates) > 2 else "")
    raise RobotFileError(f"mesh {uri!r} not found (looked for {where})")


def resolved_urdf_text(path: str) -> str:
    """The URDF at `path` with every mesh filename made an absolute path, for readers that do not
    resolve ``package://`` themselves (pinocchio, and so placo, given the text)."""
    with open(path) as f:
        text = f.read()
    folder = os.path.dirname(os.path.abspath(path))
    return re.sub(r'filename="([^"]+)"', lambda m: f'filename="{_mesh_path(m.group(1), folder)}"', text)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def load_robot_spec(path: str) -> tuple[mujoco.MjSpec, str]:
    """The model file as an MjSpec (mesh paths resolved, fixed links kept as bodies) and its
    format; a RobotFileError for a missing, unknown or unreadable file."""
    if not os.path.isfile(path):
        raise RobotFileError(f"robot model {path!r} does not exist")
    fmt = FORMATS.get(os.path.splitext(path)[1].lower())
    if fmt is None:
        raise RobotFileError(f"robot model {path!r}: give a .urdf or an MJCF .xml file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise RobotFileError(f"robot model {path!r} is not valid XML: {exc}") from None
    expected = "robot" if fmt == "urdf" else "mujoco"
    if root.tag != expected:
        raise RobotFileError(
            f"robot model {path!r}: a {fmt.upper()} file starts with <{expected}>, this one with <{root.tag}>"
        )
    try:
        spec = mujoco.MjSpec.from_file(path)
    except Exception as exc:  # MuJoCo's parser raises ValueError with its own message
        raise RobotFileError(f"robot model {path!r} could not be read by MuJoCo: {_first_line(exc)}") from None
    model_dir = os.path.dirname(os.path.abspath(path))
    if fmt == "urdf":
        for mesh in spec.meshes:
            mesh.file = _mesh_path(mesh.file, model_dir)
        spec.compiler.fusestatic = False  # a frame such as `camera` is a link on a fixed joint
    return spec, fmt


def _missing(model: mujoco.MjModel) -> tuple[list[str], list[str], tuple[str, ...], tuple[str, ...]]:
    joints = tuple(model.joint(j).name for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE)
    frames = tuple(model.body(b).name for b in range(1, model.nbody)) + tuple(
        model.site(s).name for s in range(model.nsite)
    )
    return (
        [j for j in REQUIRED_JOINTS if j not in joints],
        [f for f in REQUIRED_FRAMES if f not in frames],
        joints,
        frames,
    )


def _frame_pos(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> np.ndarray:
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) >= 0:
        return data.site(name).xpos.copy()
    return data.body(name).xpos.copy()


def _geom_bounds(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> tuple[np.ndarray, np.ndarray]:
    """The world-axis-aligned box around geom `g` now: (lowest corner, highest corner)."""
    rot = data.geom_xmat[g].reshape(3, 3)
    if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[g]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        points = model.mesh_vert[start : start + count] @ rot.T + data.geom_xpos[g]
        return points.min(axis=0), points.max(axis=0)
    centre = data.geom_xpos[g] + rot @ model.geom_aabb[g][:3]
    half = np.abs(rot) @ model.geom_aabb[g][3:]
    return centre - half, centre + half


def _collides(model: mujoco.MjModel, g: int) -> bool:
    return bool(model.geom_contype[g] or model.geom_conaffinity[g])


@dataclass(frozen=True)
class Sole:
    """Where a foot stands: the body whose collision geoms touch the ground (the sole frame's
    own, or, for a bare link on a fixed joint, the body it is fixed to) and the sole frame's pose
    in that body."""

    body: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]


def _sole(model: mujoco.MjModel, data: mujoco.MjData, foot_frame: str) -> Sole:
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, foot_frame)
    body = int(model.site_bodyid[sid]) if sid >= 0 else model.body(foot_frame).id
    while not any(_collides(model, g) for g in range(model.ngeom) if model.geom_bodyid[g] == body):
        if model.body_jntnum[body] > 0 or model.body_parentid[body] == 0:
            raise RobotFileError(f"the foot frame {foot_frame!r} has no collision geometry to stand on")
        body = int(model.body_parentid[body])
    frame_xmat = data.site(foot_frame).xmat if sid >= 0 else data.body(foot_frame).xmat
    R_body = data.xmat[body].reshape(3, 3)
    pos = R_body.T @ (_frame_pos(model, data, foot_frame) - data.xpos[body])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, (R_body.T @ frame_xmat.reshape(3, 3)).flatten())
    x, y, z = (float(v) for v in pos)
    w, qx, qy, qz = (float(v) for v in quat)
    return Sole(model.body(body).name, (x, y, z), (w, qx, qy, qz))


def _foot_size(model: mujoco.MjModel, data: mujoco.MjData, sole: Sole) -> tuple[float, float]:
    """Length and width of the foot's collision geoms at the zero pose."""
    body = model.body(sole.body).id
    boxes = [
        _geom_bounds(model, data, g) for g in range(model.ngeom) if model.geom_bodyid[g] == body and _collides(model, g)
    ]
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    return float(hi[0] - lo[0]), float(hi[1] - lo[1])


def check_robot_file(path: str) -> RobotFileReport:
    """Loads `path`, checks it has what the project drives, and measures it; RobotFileError else."""
    return inspect_robot_file(path)[1]


def inspect_robot_file(path: str) -> tuple[mujoco.MjSpec, RobotFileReport]:
    """`check_robot_file`, with the spec it read (still editable: the world builder adds to it)."""
    spec, fmt = load_robot_spec(path)
    try:
        model = spec.compile()
    except Exception as exc:
        raise RobotFileError(f"robot model {path!r} does not compile in MuJoCo: {_first_line(exc)}") from None
    missing_joints, missing_frames, joints, frames = _missing(model)
    if missing_joints or missing_frames:
        parts = []
        if missing_joints:
            parts.append(f"missing joints: {', '.join(missing_joints)}")
        if missing_frames:
            parts.append(f"missing frames: {', '.join(missing_frames)}")
        raise RobotFileError(
            f"robot model {path!r} is not a humanoid hsm-soccer can drive ({'; '.join(parts)}). It has joints: "
            f"{', '.join(joints) or 'none'}; frames: {', '.join(frames) or 'none'}. Name them as placo's "
            "humanoid does (docs/robot.md)"
        )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    soles = (_sole(model, data, "left_foot"), _sole(model, data, "right_foot"))
    sole = _frame_pos(model, data, "left_foot")
    hip = data.xanchor[model.joint("left_hip_pitch").id]
    boxes = [_geom_bounds(model, data, g) for g in range(model.ngeom) if model.geom_bodyid[g] != 0]  # not a floor
    lows, highs = [lo[2] for lo, _ in boxes], [hi[2] for _, hi in boxes]
    return spec, RobotFileReport(
        path=path,
        format=fmt,
        joints=joints,
        frames=frames,
        has_arms=all(j in joints for j in ARM_JOINT_NAMES),
        mass_kg=float(sum(model.body_mass)),
        height_m=float(max(highs) - min(lows)) if lows else 0.0,
        leg_length_m=float(math.dist(hip, sole)),
        foot_size_m=_foot_size(model, data, soles[0]),
        camera_height_m=float(_frame_pos(model, data, "camera")[2] - sole[2]),
        soles=soles,
    )
