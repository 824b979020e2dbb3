"""Reads a robot's own sensors (encoders and IMU) out of MuJoCo sensor data for perception.

Only `data.sensordata` is read: the `{joint}_pos` encoders and the `imu_quat` framequat that
robot_models/mjcf.py defines. No body pose is touched, so what perception computes from this is
what the robot could compute on its own.
"""

from __future__ import annotations

import mujoco
import numpy as np

from robot_models import joint_names

from .kinematics import Proprioception


class SensorReader:
    """Looks the sensor addresses up once; `read(data)` is then a few array reads."""

    def __init__(self, model: mujoco.MjModel, prefix: str):
        prefix = prefix if prefix.endswith("/") or not prefix else prefix + "/"
        self.prefix = prefix
        self._joints: dict[str, int] = {}
        for name in joint_names():
            self._joints[name] = self._addr(model, f"{prefix}{name}_pos")
        self._imu = self._addr(model, f"{prefix}imu_quat")
        self._names = tuple(self._joints)
        self._addrs = np.array([self._joints[n] for n in self._names])

    @staticmethod
    def _addr(model: mujoco.MjModel, name: str) -> int:
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
        if sid < 0:
            raise ValueError(f"model has no sensor {name!r}: is the robot prefix right?")
        return int(model.sensor_adr[sid])

    def read(self, data: mujoco.MjData) -> Proprioception:
        s = data.sensordata
        joints = dict(zip(self._names, s[self._addrs].tolist()))  # one gather: Python floats
        return Proprioception(joint_positions=joints, imu_quat=tuple(s[self._imu:self._imu + 4].tolist()))

    def read_imu(self, data: mujoco.MjData) -> tuple[float, float, float, float]:
        """Only the IMU quaternion (w, x, y, z): what the world model reads every control tick."""
        q = data.sensordata[self._imu:self._imu + 4]
        return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))
