"""Runs one MotionManager on the one-robot bench and keeps the ground-truth score (falls, path, yaw)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from robot_models import DARWIN_OP
from robot_models.bench import CONTROL_DT, RobotBench
from robot_models.robot_model import RobotModel
from robot_models.sensor_models import OnRobotSensors

from gait.manager import ManagerConfig, MotionManager, MotionMode

#: Ground truth calls a robot fallen when its trunk origin is this low (standing: ~0.29 m).
FALLEN_HEIGHT = 0.17


@dataclass
class Track:
    falls: int = 0
    down: bool = False
    yaw_unwrapped: float = 0.0
    last_yaw: float = 0.0
    gait_cpu_s: float = 0.0
    ticks: int = 0
    max_tilt: float = 0.0
    modes: dict[str, int] = field(default_factory=dict)


class DrillRunner:
    def __init__(
        self,
        sim: RobotBench,
        config: ManagerConfig = ManagerConfig(),
        robot: RobotModel = DARWIN_OP,
        sensors: OnRobotSensors | None = None,
    ):
        """`sensors`: the robot's own (robot_models/sensor_models.py); None: the exact readings."""
        self.sim = sim
        self.sensors = sensors
        self.manager = MotionManager(robot, config)
        self.track = Track(last_yaw=sim.trunk().yaw)
        self.force: np.ndarray | None = None

    def tick(self, gait=(0.0, 0.0, 0.0), kick: str | None = None, head=(0.0, 0.35)) -> None:
        p = self.sim.read()
        if self.sensors is not None:
            p = self.sensors.read(p)
        t0 = time.process_time()
        targets = self.manager.tick(p, gait, kick, head)
        self.track.gait_cpu_s += time.process_time() - t0
        self.track.ticks += 1
        self.sim.step(targets, self.force)
        self._score()

    def run(self, seconds: float, gait=(0.0, 0.0, 0.0), head=(0.0, 0.35)) -> None:
        for _ in range(int(round(seconds / CONTROL_DT))):
            self.tick(gait, None, head)

    def _score(self) -> None:
        tr = self.track
        pose = self.sim.trunk()
        d = pose.yaw - tr.last_yaw
        tr.yaw_unwrapped += math.atan2(math.sin(d), math.cos(d))
        tr.last_yaw = pose.yaw
        tr.max_tilt = max(tr.max_tilt, pose.tilt)
        down = pose.z < FALLEN_HEIGHT
        if down and not tr.down:
            tr.falls += 1
        tr.down = down
        m = self.manager.state.mode.value
        tr.modes[m] = tr.modes.get(m, 0) + 1

    def settle(self, seconds: float = 1.0) -> None:
        """Stand (moving into the walk's stand pose) until stable or `seconds` pass."""
        self.run(seconds)

    def pose(self):
        return self.sim.trunk()

    def cpu_ms_per_tick(self) -> float:
        return 1e3 * self.track.gait_cpu_s / max(1, self.track.ticks)

    def stand_until_stable(self, timeout: float = 3.0) -> bool:
        steps = int(round(timeout / CONTROL_DT))
        for _ in range(steps):
            self.tick()
            if self.manager.state.stable and self.manager.mode is MotionMode.STANDING:
                return True
        return False
