"""IMU feedback on top of the open-loop walk: ankle and hip corrections from trunk tilt and gyro.

Why these two: the ankle strategy moves the centre of pressure under the sole (small pushes,
continuous), the hip strategy turns the trunk against the tilt (larger pushes). Both act on the
joint targets the walk produced, so placo's plan is untouched and the correction is bounded
(`max_correction`), which keeps a bad IMU reading from becoming a bad pose.

Signs (placo conventions): a trunk pitched forward (nose down, +pitch) is met with toes pressed
down (+ankle pitch) and the trunk pulled back (-hip pitch); a trunk rolled right-side down
(+roll) with the right edge of the soles pressed down (+ankle roll) and -hip roll.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .proprioception import JOINTS, Proprioception

_I = {n: i for i, n in enumerate(JOINTS)}
# (ankle pitch, hip pitch, ankle roll, hip roll) per leg, looked up once: apply() runs every tick
_LEG_INDICES = tuple(
    tuple(_I[f"{side}_{j}"] for j in ("ankle_pitch", "hip_pitch", "ankle_roll", "hip_roll"))
    for side in ("left", "right")
)


@dataclass(frozen=True)
class StabilizerConfig:
    enabled: bool = True
    ankle_pitch_p: float = 0.3
    ankle_pitch_d: float = 0.0
    hip_pitch_p: float = 0.0
    hip_pitch_d: float = 0.0
    ankle_roll_p: float = 0.3
    ankle_roll_d: float = 0.0
    hip_roll_p: float = 0.0
    hip_roll_d: float = 0.0
    max_correction: float = 0.35  # rad per joint
    #: Low-pass time constant of the gyro used in the D terms (s); the raw gyro is noisy in contacts.
    gyro_tau: float = 0.02


class Stabilizer:
    def __init__(self, config: StabilizerConfig = StabilizerConfig()):
        self.config = config
        self._gyro = np.zeros(3)
        self.last_error = (0.0, 0.0)

    def reset(self) -> None:
        self._gyro = np.zeros(3)

    def apply(self, targets: np.ndarray, p: Proprioception, walk, dt: float = 0.01) -> np.ndarray:
        """Corrected targets. `walk` supplies the reference trunk pitch (its config.trunk_pitch)."""
        c = self.config
        roll, pitch = p.roll_pitch()
        e_r, e_p = roll, pitch - walk.config.trunk_pitch
        self.last_error = (e_r, e_p)
        if not c.enabled:
            return targets
        a = min(1.0, dt / max(c.gyro_tau, 1e-6))
        self._gyro += a * (np.asarray(p.imu_gyro) - self._gyro)
        gx, gy = float(self._gyro[0]), float(self._gyro[1])
        m = c.max_correction

        def lim(v: float) -> float:
            return min(max(v, -m), m)

        ankle_p = lim(c.ankle_pitch_p * e_p + c.ankle_pitch_d * gy)
        hip_p = lim(-(c.hip_pitch_p * e_p + c.hip_pitch_d * gy))
        ankle_r = lim(c.ankle_roll_p * e_r + c.ankle_roll_d * gx)
        hip_r = lim(-(c.hip_roll_p * e_r + c.hip_roll_d * gx))
        out = targets.copy()
        for ap, hp, ar, hr in _LEG_INDICES:
            out[ap] += ankle_p
            out[hp] += hip_p
            out[ar] += ankle_r
            out[hr] += hip_r
        return out
