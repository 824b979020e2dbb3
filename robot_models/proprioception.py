"""A robot's own sensor readings, and the one reader that takes them out of MuJoCo.

Every layer above reads the same record: the motion layer (balance, fall detection, get-ups)
each control tick, perception (the camera pose from encoders + IMU) each camera frame.
`SensorReader` fills it from `data.sensordata` only, the `{joint}_pos` encoders, the IMU and the
sole touch sensors that robot_models/mjcf.py defines, never from body poses, so whatever is
computed from it is what the robot could compute on its own. It works for any model built here:
a standalone robot (prefix "") or one robot of a match world ("home_1/").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from .description import joint_names

JOINTS: tuple[str, ...] = tuple(joint_names())


@dataclass
class Proprioception:
    """One reading of a robot's sensors.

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


def imu_yaw(q) -> float:
    """The IMU quaternion's yaw (rad): only its changes mean anything, as a real IMU's drifts."""
    w, x, y, z = (float(v) for v in q)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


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
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _sensor_adr(model: mujoco.MjModel, name: str) -> int:
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
    if sid < 0:
        raise ValueError(f"model has no sensor named {name!r}: is the robot prefix right?")
    return int(model.sensor_adr[sid])


class SensorReader:
    """Reads one robot's sensors. Addresses are resolved once; a missing sensor is a clear error."""

    def __init__(self, model: mujoco.MjModel, prefix: str = ""):
        prefix = prefix if prefix.endswith("/") or not prefix else prefix + "/"
        self.prefix = prefix

        def span(name: str, n: int) -> slice:
            a = _sensor_adr(model, prefix + name)
            return slice(a, a + n)

        self._joints = np.array([_sensor_adr(model, f"{prefix}{j}_pos") for j in JOINTS])
        self._quat = span("imu_quat", 4)
        self._gyro = span("imu_gyro", 3)
        self._accel = span("imu_accel", 3)
        self._touch = np.array([_sensor_adr(model, prefix + s) for s in ("left_foot_touch", "right_foot_touch")])

    def read(self, data: mujoco.MjData) -> Proprioception:
        """The robot's sensor readings now (sensordata is filled by mj_step / mj_forward)."""
        sd = data.sensordata
        return Proprioception(
            time=float(data.time),
            joint_pos=sd[self._joints],  # fancy indexing: already a copy
            imu_quat=sd[self._quat].copy(),
            imu_gyro=sd[self._gyro].copy(),
            imu_accel=sd[self._accel].copy(),
            foot_touch=sd[self._touch],
        )

    def read_imu(self, data: mujoco.MjData) -> tuple[float, float, float, float]:
        """Only the IMU quaternion (w, x, y, z): what the world model reads every control tick."""
        return tuple(data.sensordata[self._quat].tolist())
