"""What the motion layer may know about its robot: its own sensors, as plain arrays.

No simulator state crosses this boundary: the top layer (matches/robot_io.py) fills a
Proprioception from the encoder, IMU and foot-touch sensors each control tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from robot_models import joint_names

JOINTS: tuple[str, ...] = tuple(joint_names())


@dataclass
class Proprioception:
    """One tick of sensor readings.

    joint_pos: 20 encoder angles (rad) in `JOINTS` order. imu_quat: trunk orientation (w, x, y, z)
    in an earth-fixed frame with z up (the IMU's yaw drifts on a real robot: use roll and pitch).
    imu_gyro: rad/s in the trunk frame. imu_accel: m/s^2 in the trunk frame (specific force).
    foot_touch: normal force (N) under the left and right soles. time: seconds.
    """

    time: float
    joint_pos: np.ndarray = field(default_factory=lambda: np.zeros(len(JOINTS)))
    imu_quat: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    imu_gyro: np.ndarray = field(default_factory=lambda: np.zeros(3))
    imu_accel: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))
    foot_touch: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def rotation(self) -> np.ndarray:
        """Trunk-to-earth rotation matrix from the IMU quaternion."""
        return quat_to_matrix(self.imu_quat)

    def roll_pitch(self) -> tuple[float, float]:
        """Trunk roll and pitch (rad), yaw-free: roll about the trunk's x, pitch about its y."""
        ux, uy, uz = earth_up(self.imu_quat)
        roll = math.atan2(uy, uz)
        pitch = math.atan2(-ux, math.hypot(uy, uz))
        return roll, pitch

    def tilt(self) -> float:
        """Angle (rad) between the trunk's z axis and the vertical."""
        return math.acos(max(-1.0, min(1.0, earth_up(self.imu_quat)[2])))

    def joints(self) -> dict[str, float]:
        return {n: float(v) for n, v in zip(JOINTS, self.joint_pos)}


def earth_up(q) -> tuple[float, float, float]:
    """Earth z in the trunk frame: the last row of `quat_to_matrix(q)`, computed alike but
    without building the matrix (the motion layer asks for it several times a tick)."""
    w, x, y, z = map(float, q)  # map: cheaper than a generator, the same floats
    n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    return 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = map(float, q)  # map: cheaper than a generator, the same floats
    n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
