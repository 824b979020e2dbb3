"""A Kalman filter for the ball in the robot frame, with odometry, gating and a decaying confidence.

The state is (x, y, vx, vy) in the robot frame, so behaviours get the ball relative to themselves
without going through the (less certain) field pose; each odometry step moves the state into the
new robot frame. Measurements far outside the predicted uncertainty are outliers and ignored, unless
several agree with each other (the ball was kicked or moved): then the filter restarts there.
Confidence rises with each accepted detection, decays when the ball goes unseen, and decays fast
when the ball should be in view but is not found.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BallFilterConfig:
    rolling_time_constant: float = 3.0  # s, velocity decay on the turf
    accel_noise: float = 1.0  # m/s^2, process noise on the velocity
    gate_chi2: float = 11.8  # 2 dof, ~99.7%
    restart_count: int = 3  # consecutive outliers that agree restart the filter
    restart_radius: float = 0.35
    confidence_time_constant: float = 3.0  # s, decay when unseen
    missed_time_constant: float = 0.6  # s, decay when it should have been seen
    max_speed: float = 6.0

    def __post_init__(self) -> None:
        if self.rolling_time_constant <= 0 or self.confidence_time_constant <= 0 or self.missed_time_constant <= 0:
            raise ValueError("ball filter time constants must be positive")


def measurement_covariance(x: float, y: float, sigma_angle: float = 0.008, height: float = 0.42) -> np.ndarray:
    """Ground projection error: range error grows with distance^2 / camera height, bearing with distance."""
    d = max(math.hypot(x, y), 0.05)
    s_r = 0.02 + sigma_angle * d * d / height
    s_t = 0.02 + sigma_angle * d
    c, s = x / d, y / d
    rot = np.array([[c, -s], [s, c]])
    return rot @ np.diag([s_r * s_r, s_t * s_t]) @ rot.T


class BallFilter:
    def __init__(self, config: BallFilterConfig = BallFilterConfig()):
        self.config = config
        self.x = np.zeros(4)
        self.P = np.diag([100.0, 100.0, 1.0, 1.0])
        self.confidence = 0.0
        self.initialised = False
        self.time_since_seen = math.inf
        self._pending: list[np.ndarray] = []
        self._model_dt: float | None = None
        self._model: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def predict(self, dt: float, dx: float = 0.0, dy: float = 0.0, dtheta: float = 0.0) -> None:
        cfg = self.config
        if dt > 0:
            f, ft, qm = self._transition(dt)
            self.x = f @ self.x
            self.P = f @ self.P @ ft + qm
            self.confidence *= math.exp(-dt / cfg.confidence_time_constant)
            self.time_since_seen += dt
        if dx or dy or dtheta:
            c, s = math.cos(dtheta), math.sin(dtheta)
            rt = np.array([[c, s], [-s, c]])  # rotation into the new robot frame
            j = np.zeros((4, 4))
            j[:2, :2] = j[2:, 2:] = rt
            self.x[:2] = rt @ (self.x[:2] - np.array([dx, dy]))
            self.x[2:] = rt @ self.x[2:]
            self.P = j @ self.P @ j.T
        speed = float(np.hypot(*self.x[2:]))
        if speed > cfg.max_speed:
            self.x[2:] *= cfg.max_speed / speed

    def _transition(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The motion model F, its transpose and the process noise Q for a step of `dt`; kept for
        the last dt, as the match predicts every control tick with the same one."""
        if self._model_dt != dt:
            cfg = self.config
            decay = math.exp(-dt / cfg.rolling_time_constant)
            f = np.eye(4)
            f[0, 2] = f[1, 3] = dt
            f[2, 2] = f[3, 3] = decay
            q = cfg.accel_noise**2
            qm = np.diag([q * dt**3 / 3, q * dt**3 / 3, q * dt, q * dt])
            self._model = (f, f.T, qm)
            self._model_dt = dt
        assert self._model is not None  # built above for this dt, or earlier for the same dt
        return self._model

    def missed(self, dt: float) -> None:
        """The ball should have been in view and was not found."""
        self.confidence *= math.exp(-dt / self.config.missed_time_constant)

    def restart(self, z: np.ndarray, r: np.ndarray, confidence: float) -> None:
        self.x = np.array([z[0], z[1], 0.0, 0.0])
        self.P = np.zeros((4, 4))
        self.P[:2, :2] = r
        self.P[2:, 2:] = np.eye(2) * 1.0
        self.initialised = True
        self.confidence = confidence
        self._pending.clear()

    def update(self, z, r: np.ndarray, detection_confidence: float = 1.0, seen: bool = True) -> bool:
        """Fuses one position measurement; returns False when it was rejected as an outlier."""
        z = np.asarray(z, dtype=float)
        gain_conf = 0.6 * detection_confidence
        if not self.initialised or self.confidence < 0.02:
            self.restart(z, r, gain_conf)
            self.time_since_seen = 0.0 if seen else self.time_since_seen
            return True
        innov = z - self.x[:2]
        s = self.P[:2, :2] + r
        d2 = float(innov @ np.linalg.solve(s, innov))
        if d2 > self.config.gate_chi2:
            self._pending.append(z)
            recent = self._pending[-self.config.restart_count :]
            if len(recent) == self.config.restart_count and all(
                np.linalg.norm(p - recent[-1]) < self.config.restart_radius for p in recent
            ):
                self.restart(z, r, max(self.confidence, gain_conf))
                self.time_since_seen = 0.0 if seen else self.time_since_seen
                return True
            return False
        self._pending.clear()
        h = np.zeros((2, 4))
        h[0, 0] = h[1, 1] = 1.0
        k = self.P @ h.T @ np.linalg.inv(s)
        self.x = self.x + k @ innov
        self.P = (np.eye(4) - k @ h) @ self.P
        self.confidence = 1.0 - (1.0 - self.confidence) * (1.0 - gain_conf)
        if seen:
            self.time_since_seen = 0.0
        return True
