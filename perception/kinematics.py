"""The head camera's pose as the robot itself computes it: joint encoders + IMU, never the simulator.

Forward kinematics runs in pinocchio on the very MJCF file placo loads (robot_placo.xml, whose frame
poses agree exactly with MuJoCo's). The IMU gives the trunk's tilt (roll and pitch); its yaw is
dropped, because the robot frame is defined by the trunk's own heading.

Robot frame: origin on the ground right below the trunk origin, x along the trunk's heading, y to
its left, z up. "The ground" is the plane of the lower sole (the support foot).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from robot_models import DARWIN_OP, RobotDescription, write_robot_files


@dataclass(frozen=True)
class Proprioception:
    """What the match runner reads from a robot's own sensors for perception.

    joint_positions: encoder angles (rad) by joint name without team prefix ('head_yaw', ...).
    imu_quat: trunk orientation (w, x, y, z) in a gravity-aligned frame; its yaw may be arbitrary.
    """

    joint_positions: Mapping[str, float]
    imu_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        q = np.asarray(self.imu_quat, dtype=float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) < 1e-6:
            raise ValueError(f"imu_quat must be four finite numbers (w, x, y, z), got {self.imu_quat!r}")


@dataclass(frozen=True)
class CameraPose:
    """Camera frame (x optical axis, y left, z up) in the robot frame: p_robot = R @ p_cam + t."""

    rotation: np.ndarray = field(repr=False)
    translation: np.ndarray

    @property
    def height(self) -> float:
        return float(self.translation[2])


def quat_to_matrix(q: tuple[float, float, float, float] | np.ndarray) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def tilt_from_imu(q: tuple[float, float, float, float] | np.ndarray) -> np.ndarray:
    """The trunk's orientation with its heading removed: Rz(-yaw) @ R_imu."""
    r = quat_to_matrix(q)
    yaw = math.atan2(r[1, 0], r[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ r


_MODEL_CACHE: dict[str, object] = {}


def _pinocchio_model(desc: RobotDescription):
    import pinocchio as pin

    key = repr(desc)  # the description holds dicts, so it is not hashable; its repr is exact
    if key not in _MODEL_CACHE:
        with tempfile.TemporaryDirectory(prefix="hsm-perception-") as folder:
            path = write_robot_files(desc, folder)["robot_placo"]
            _MODEL_CACHE[key] = pin.buildModelFromMJCF(path)
    return _MODEL_CACHE[key]


class HeadKinematics:
    """Camera pose in the robot frame from encoders and IMU, via pinocchio."""

    FRAMES = ("camera", "left_foot", "right_foot")

    def __init__(self, desc: RobotDescription = DARWIN_OP):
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
        self._q_index = {self.model.names[j]: self.model.joints[j].idx_q for j in range(1, self.model.njoints)}

    def joint_vector(self, joints: Mapping[str, float]) -> np.ndarray:
        q = np.zeros(self.model.nq)
        missing = [n for n in self._q_index if n not in joints]
        if missing:
            raise ValueError(f"proprioception lacks encoder readings for {', '.join(sorted(missing))}")
        for name, idx in self._q_index.items():
            q[idx] = float(joints[name])
        return q

    def frames_in_trunk(self, joints: Mapping[str, float]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """(R, p) of the camera and the soles in the trunk frame."""
        pin = self._pin
        pin.framesForwardKinematics(self.model, self.data, self.joint_vector(joints))
        return {n: (self.data.oMf[f].rotation.copy(), self.data.oMf[f].translation.copy())
                for n, f in self._frame_ids.items()}

    def camera_pose(self, proprio: Proprioception) -> CameraPose:
        frames = self.frames_in_trunk(proprio.joint_positions)
        tilt = tilt_from_imu(proprio.imu_quat)
        sole_z = min(float((tilt @ frames[s][1])[2]) for s in ("left_foot", "right_foot"))
        r_cam, p_cam = frames["camera"]
        t = tilt @ p_cam
        t[2] -= sole_z
        return CameraPose(rotation=tilt @ r_cam, translation=t)
