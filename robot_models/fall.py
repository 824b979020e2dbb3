"""Fall detection from the IMU alone: trunk tilt and angular rate. The robot's one detector:
the motion layer reads it to drop what runs and pick a get-up, perception to stop projecting
camera frames while the robot is down and to widen its pose belief once it is up again.

Two thresholds, because the two uses differ: *falling* must be flagged early (interrupt the walk
or kick, go limp-safe) and *fallen* only once the robot lies still (a get-up started while the
body still rolls starts from the wrong pose). Which way it fell picks the get-up. A fallen robot
counts as upright again once its trunk has stayed under `upright_tilt` for `upright_time` (the
motion layer also resets the detector when its get-up finishes).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from .proprioception import Proprioception


class FallStatus(enum.Enum):
    UPRIGHT = "upright"
    FALLING = "falling"
    FALLEN = "fallen"


@dataclass(frozen=True)
class FallConfig:
    falling_tilt: float = math.radians(40.0)  # past this the walk cannot recover
    upright_tilt: float = math.radians(25.0)  # back under this counts as upright again
    lying_tilt: float = math.radians(60.0)
    still_gyro: float = 0.6  # rad/s
    still_time: float = 0.3  # s
    upright_time: float = 0.5  # s under upright_tilt before a fallen robot counts as up again


class FallDetector:
    """Tracks UPRIGHT -> FALLING -> FALLEN from one Proprioception per tick."""

    def __init__(self, config: FallConfig = FallConfig()):
        self.config = config
        self.status = FallStatus.UPRIGHT
        self.side = ""  # 'front', 'back', 'left' or 'right' once falling
        self.falls = 0
        self._still_since: float | None = None
        self._upright_since: float | None = None

    def reset(self) -> None:
        self.status = FallStatus.UPRIGHT
        self.side = ""
        self._still_since = None
        self._upright_since = None

    @staticmethod
    def lying_side(p: Proprioception) -> str:
        """Which face is down: 'front', 'back', 'left' or 'right' (the flank on the ground).

        From the earth-z parts of the trunk's x (forward) and y (left) axes: the axis that points
        most steeply down names the face on the ground (y down: lying on the left flank). Front
        and back win ties, as the get-ups start from there.
        """
        R = p.rotation()
        fx, fy = R[2, 0], R[2, 1]  # earth-z components of the trunk's x and y axes
        if abs(fx) >= abs(fy):
            return "front" if fx < 0 else "back"
        return "left" if fy < 0 else "right"

    def update(self, p: Proprioception) -> FallStatus:
        c = self.config
        tilt = p.tilt()
        gx, gy, gz = map(float, p.imu_gyro)
        spin = math.sqrt(gx * gx + gy * gy + gz * gz)
        if self.status is FallStatus.UPRIGHT:
            if tilt > c.falling_tilt:
                self.status = FallStatus.FALLING
                self.side = self.lying_side(p)
        if self.status is FallStatus.FALLING and tilt < c.upright_tilt:
            self.status = FallStatus.UPRIGHT  # caught itself
            self._still_since = None
        if self.status is FallStatus.FALLEN:
            if tilt >= c.upright_tilt:
                self._upright_since = None
            elif self._upright_since is None:
                self._upright_since = p.time
            elif p.time - self._upright_since >= c.upright_time:
                self.reset()  # stood up
                return self.status
        if self.status is not FallStatus.UPRIGHT:
            if tilt > c.lying_tilt and spin < c.still_gyro:
                if self._still_since is None:
                    self._still_since = p.time
                if p.time - self._still_since >= c.still_time and self.status is not FallStatus.FALLEN:
                    self.status = FallStatus.FALLEN
                    self.falls += 1
                    self.side = self.lying_side(p)
            else:
                self._still_since = None
        return self.status
