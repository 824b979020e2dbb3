"""The head camera's pose as the robot itself computes it: joint encoders + IMU, never the simulator.

Forward kinematics runs in pinocchio on the very MJCF file placo loads (robot_placo.xml, whose frame
poses agree exactly with MuJoCo's). The IMU gives the trunk's tilt (roll and pitch); its yaw is
dropped, because the robot frame is defined by the trunk's own heading.

Robot frame: origin on the ground right below the trunk origin, x along the trunk's heading, y to
its left, z up. "The ground" is the plane of the lower sole (the support foot).
"""

from __future__ import annotations

import functools
import math
import os
import tempfile
from dataclasses import dataclass, field

import numpy as np

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel
from robot_models.proprioception import JOINTS, Proprioception


@dataclass(frozen=True)
class CameraPose:
    """Camera frame (x optical axis, y left, z up) in the robot frame: p_robot = R @ p_cam + t."""

    rotation: np.ndarray = field(repr=False)
    translation: np.ndarray

    def __post_init__(self) -> None:
        # Read-only: `floats` caches the pose, so an in-place change would leave it stale.
        for a in (self.rotation, self.translation):
            a.flags.writeable = False

    @property
    def height(self) -> float:
        return float(self.translation[2])

    @functools.cached_property
    def floats(self) -> tuple[tuple[tuple[float, float, float], ...], tuple[float, float, float]]:
        """(R as rows, t) in plain Python floats, made once per pose: the per-blob projections
        (projection.ground_point, project_point) run in floats, where numpy's per-call cost would
        be most of theirs. The arrays are read-only, so the copy cannot go stale."""
        return tuple(map(tuple, self.rotation.tolist())), tuple(self.translation.tolist())


def _tilt_rows(w: float, x: float, y: float, z: float) -> tuple[tuple[float, ...], ...]:
    """Rz(-yaw) @ R(q) as three rows of floats, for a quaternion (w, x, y, z) of any nonzero norm."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    r0 = (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y))
    r1 = (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x))
    r2 = (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y))
    yaw = math.atan2(r1[0], r0[0])
    c, s = math.cos(yaw), math.sin(yaw)
    return (tuple(c * a + s * b for a, b in zip(r0, r1)), tuple(c * b - s * a for a, b in zip(r0, r1)), r2)


def tilt_from_imu(q: tuple[float, float, float, float] | np.ndarray) -> np.ndarray:
    """The trunk's orientation with its heading removed: Rz(-yaw) @ R_imu.

    In plain floats (the same matrix as building both and multiplying them in numpy, to
    rounding): it runs once per camera frame, where a dozen small numpy calls cost more than
    the arithmetic."""
    return np.array(_tilt_rows(*map(float, q)))


_MODEL_CACHE: dict[str, object] = {}


def _pinocchio_model(robot: RobotModel):
    import pinocchio as pin

    key = robot.model_key()
    if key not in _MODEL_CACHE:
        with tempfile.TemporaryDirectory(prefix="hsm-perception-") as folder:
            path = os.path.join(folder, "robot_placo.xml")
            with open(path, "w") as f:
                f.write(robot.placo_xml())
            _MODEL_CACHE[key] = pin.buildModelFromMJCF(path)
    return _MODEL_CACHE[key]


class HeadKinematics:
    """Camera pose in the robot frame from encoders and IMU, via pinocchio."""

    FRAMES = ("camera", "left_foot", "right_foot")

    def __init__(self, desc: RobotModel = DARWIN_OP):
        import pinocchio as pin

        self._pin = pin
        self.model = _pinocchio_model(desc)
        self.data = self.model.createData()
        self._frame_ids = {}
        for name in self.FRAMES:
            fid = self.model.getFrameId(name)
            if fid >= len(self.model.frames):
                raise ValueError(f"robot model has no frame {name!r}")
            self._frame_ids[name] = fid
        q_index = {self.model.names[j]: self.model.joints[j].idx_q for j in range(1, self.model.njoints)}
        unknown = sorted(set(q_index) - set(JOINTS))
        if unknown or self.model.nq != len(q_index):
            raise ValueError(
                f"head kinematics needs a model of the revolute joints {', '.join(JOINTS)}; "
                f"this one has {', '.join(unknown) or 'joints of more than one angle'}"
            )
        #: q slot -> index into Proprioception.joint_pos (JOINTS order)
        self._from_encoders = np.array([JOINTS.index(n) for n in sorted(q_index, key=q_index.__getitem__)])

    def joint_vector(self, joint_pos: np.ndarray) -> np.ndarray:
        """pinocchio's configuration from encoder angles in `JOINTS` order."""
        joint_pos = np.asarray(joint_pos, dtype=float)
        if joint_pos.shape != (len(JOINTS),):
            raise ValueError(f"expected {len(JOINTS)} encoder angles in JOINTS order, got shape {joint_pos.shape}")
        return joint_pos[self._from_encoders]

    def _placements(self, joint_pos: np.ndarray) -> list:
        """Trunk-frame placements (pinocchio SE3) of `FRAMES`, in that order: the joints' forward
        kinematics, then only these three frames (not all of the model's)."""
        pin, model, data = self._pin, self.model, self.data
        pin.forwardKinematics(model, data, self.joint_vector(joint_pos))
        return [pin.updateFramePlacement(model, data, self._frame_ids[n]) for n in self.FRAMES]

    def camera_pose(self, proprio: Proprioception) -> CameraPose:
        # Plain floats where they do: this runs once per camera frame per robot, just after the
        # render, when each numpy call costs several times what it does in a loop.
        try:
            w, x, y, z = map(float, proprio.imu_quat)
        except (TypeError, ValueError):
            w = x = y = z = math.nan
        norm2 = w * w + x * x + y * y + z * z
        if not (math.isfinite(norm2) and norm2 >= 1e-12):
            raise ValueError(
                f"imu_quat must be four finite numbers (w, x, y, z), not all zero; got {proprio.imu_quat!r}"
            )
        camera, left, right = self._placements(proprio.joint_pos)
        rows = _tilt_rows(w, x, y, z)
        ux, uy, uz = rows[2]
        sole_z = min(ux * p[0] + uy * p[1] + uz * p[2] for p in (left.translation.tolist(), right.translation.tolist()))
        tilt = np.array(rows)
        t = tilt @ camera.translation
        t[2] -= sole_z
        return CameraPose(rotation=tilt @ camera.rotation, translation=t)
