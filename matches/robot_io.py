"""One robot's sensors and actuators in a MuJoCo model, found by its name prefix.

The gait layer never sees MuJoCo: this adapter reads a robot's proprioception (encoders, IMU,
foot touch) into a plain `gait.Proprioception` and writes joint targets to its position
actuators. It works for any model built by robot_models (a standalone robot with prefix "" or a
match world's ``home_1/``), so the drill runner and the match runner share it.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from gait.proprioception import JOINTS, Proprioception


@dataclass(frozen=True)
class _Slices:
    joint_sensor: np.ndarray
    actuator: np.ndarray
    quat: slice
    gyro: slice
    accel: slice
    touch: np.ndarray


class RobotIO:
    """Reads and writes one robot. Indices are resolved once; a missing name is a clear error."""

    def __init__(self, model: mujoco.MjModel, prefix: str = ""):
        self.model = model
        self.prefix = prefix
        self._s = self._resolve(model, prefix)
        lo = model.actuator_ctrlrange[self._s.actuator, 0]
        hi = model.actuator_ctrlrange[self._s.actuator, 1]
        self.ctrl_low, self.ctrl_high = lo.copy(), hi.copy()

    @staticmethod
    def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(model, kind, name)
        if i < 0:
            raise ValueError(f"model has no {kind.name.lower().removeprefix('mjobj_')} named {name!r}")
        return i

    @classmethod
    def _resolve(cls, model: mujoco.MjModel, prefix: str) -> _Slices:
        sens = mujoco.mjtObj.mjOBJ_SENSOR

        def adr(name: str) -> int:
            return int(model.sensor_adr[cls._id(model, sens, prefix + name)])

        def span(name: str, n: int) -> slice:
            a = adr(name)
            return slice(a, a + n)

        return _Slices(
            joint_sensor=np.array([adr(f"{j}_pos") for j in JOINTS]),
            actuator=np.array([cls._id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, prefix + j) for j in JOINTS]),
            quat=span("imu_quat", 4),
            gyro=span("imu_gyro", 3),
            accel=span("imu_accel", 3),
            touch=np.array([adr("left_foot_touch"), adr("right_foot_touch")]),
        )

    def read(self, data: mujoco.MjData) -> Proprioception:
        """The robot's sensor readings now (sensordata is filled by mj_step / mj_forward)."""
        sd = data.sensordata
        s = self._s
        return Proprioception(
            time=float(data.time),
            joint_pos=sd[s.joint_sensor].copy(),
            imu_quat=sd[s.quat].copy(),
            imu_gyro=sd[s.gyro].copy(),
            imu_accel=sd[s.accel].copy(),
            foot_touch=sd[s.touch].copy(),
        )

    def write(self, data: mujoco.MjData, targets: np.ndarray) -> None:
        """Sets the 20 position targets (rad, `JOINTS` order), clipped to the actuators' ranges."""
        t = np.asarray(targets, dtype=float)
        if t.shape != (len(JOINTS),):
            raise ValueError(f"expected {len(JOINTS)} joint targets, got shape {t.shape}")
        if not np.isfinite(t).all():
            raise ValueError("joint targets must be finite")
        data.ctrl[self._s.actuator] = np.minimum(np.maximum(t, self.ctrl_low), self.ctrl_high)  # np.clip, cheaper

    def ctrl(self, data: mujoco.MjData) -> np.ndarray:
        return data.ctrl[self._s.actuator].copy()
