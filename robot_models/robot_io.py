"""One robot's sensors and actuators in a MuJoCo model, found by its name prefix.

The gait layer never sees MuJoCo: this adapter reads a robot's proprioception (encoders, IMU,
foot touch) into a plain `Proprioception` with robot_models' `SensorReader` and writes joint
targets to its position actuators. It works for any model built by robot_models (a standalone
robot with prefix "" or a match world's ``home_1/``), so the drill runner and the match runner
share it.
"""

from __future__ import annotations

import mujoco
import numpy as np

from robot_models.proprioception import JOINTS, Proprioception, SensorReader


class RobotIO:
    """Reads and writes one robot. Indices are resolved once; a missing name is a clear error."""

    def __init__(self, model: mujoco.MjModel, prefix: str = ""):
        self.model = model
        self.prefix = prefix
        self.sensors = SensorReader(model, prefix)
        self._actuators = np.array([self._actuator_id(model, prefix + j) for j in JOINTS])
        lo = model.actuator_ctrlrange[self._actuators, 0]
        hi = model.actuator_ctrlrange[self._actuators, 1]
        self.ctrl_low, self.ctrl_high = lo.copy(), hi.copy()

    @staticmethod
    def _actuator_id(model: mujoco.MjModel, name: str) -> int:
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if i < 0:
            raise ValueError(f"model has no actuator named {name!r}: is the robot prefix right?")
        return i

    def read(self, data: mujoco.MjData) -> Proprioception:
        """The robot's sensor readings now (sensordata is filled by mj_step / mj_forward)."""
        return self.sensors.read(data)

    def write(self, data: mujoco.MjData, targets: np.ndarray) -> None:
        """Sets the 20 position targets (rad, `JOINTS` order), clipped to the actuators' ranges."""
        t = np.asarray(targets, dtype=float)
        if t.shape != (len(JOINTS),):
            raise ValueError(f"expected {len(JOINTS)} joint targets, got shape {t.shape}")
        if not np.isfinite(t).all():
            raise ValueError("joint targets must be finite")
        data.ctrl[self._actuators] = np.minimum(np.maximum(t, self.ctrl_low), self.ctrl_high)  # np.clip, cheaper

    def ctrl(self, data: mujoco.MjData) -> np.ndarray:
        return data.ctrl[self._actuators].copy()
