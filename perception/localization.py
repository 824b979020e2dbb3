"""The robot's own field pose: a particle filter over (x, y, theta).

Prediction uses the gait's odometry (dx, dy, dtheta in the robot frame since the last update),
with noise proportional to the motion plus a small floor. Correction uses goal posts: a single post
could be any of the four (the two goals look alike), so each particle takes its best-matching post;
a labelled pair (left/right as seen) must match one goal's posts in that order. A mixture with a
uniform outlier term keeps a false post from collapsing the cloud. The field's symmetry means the
filter is a tracker: it is started from a known pose (kick-off positions are known).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .field_model import FieldLandmarks


@dataclass(frozen=True)
class LocalizationConfig:
    particles: int = 300
    odom_trans_noise: float = 0.15  # std as a fraction of the step's translation
    odom_rot_noise: float = 0.15  # std as a fraction of the step's rotation
    odom_floor_xy: float = 0.004  # std per update (m), so the cloud never collapses
    odom_floor_theta: float = 0.004  # std per update (rad)
    range_sigma_abs: float = 0.08
    range_sigma_rel: float = 0.08
    bearing_sigma: float = 0.06
    outlier_probability: float = 0.15
    resample_ratio: float = 0.5

    def __post_init__(self) -> None:
        if self.particles < 10:
            raise ValueError(f"a particle filter needs at least 10 particles, got {self.particles}")
        if not 0.0 <= self.outlier_probability < 1.0:
            raise ValueError("outlier_probability must be in [0, 1)")


@dataclass(frozen=True)
class PoseEstimate:
    """Own pose in the field frame with its uncertainty (a 3x3 covariance of x, y, theta)."""

    x: float
    y: float
    theta: float
    covariance: tuple[tuple[float, float, float], ...]

    @property
    def std_xy(self) -> float:
        return math.sqrt(max(0.0, self.covariance[0][0] + self.covariance[1][1]))

    @property
    def std_theta(self) -> float:
        return math.sqrt(max(0.0, self.covariance[2][2]))


@dataclass(frozen=True)
class PostObservation:
    """A post as localization uses it: robot-frame position and the seen label."""

    x: float
    y: float
    label: str = "unknown"


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


class ParticleFilter:
    def __init__(self, landmarks: FieldLandmarks, initial: tuple[float, float, float],
                 rng: np.random.Generator, config: LocalizationConfig = LocalizationConfig(),
                 initial_std: tuple[float, float, float] = (0.05, 0.05, 0.03)):
        self.config = config
        self.landmarks = landmarks
        self.rng = rng
        n = config.particles
        self.p = np.empty((n, 3))
        self.reset(initial, initial_std)
        posts = landmarks.all_posts()
        self._posts = np.array([xy for _, _, xy in posts])  # (4, 2)
        # Pairs (left, right) as seen from the field, one per goal.
        self._pairs = [(i, j) for i, (s, lab, _) in enumerate(posts) for j, (s2, lab2, _) in enumerate(posts)
                       if s == s2 and lab == "left" and lab2 == "right"]

    def reset(self, pose: tuple[float, float, float], std: tuple[float, float, float]) -> None:
        n = self.config.particles
        self.p[:] = np.asarray(pose, dtype=float) + self.rng.normal(size=(n, 3)) * np.asarray(std)
        self.p[:, 2] = wrap(self.p[:, 2])
        self.w = np.full(n, 1.0 / n)

    def predict(self, dx: float, dy: float, dtheta: float) -> None:
        cfg, n = self.config, self.config.particles
        trans = math.hypot(dx, dy)
        sx = cfg.odom_trans_noise * abs(dx) + cfg.odom_floor_xy + 0.3 * cfg.odom_trans_noise * trans
        sy = cfg.odom_trans_noise * abs(dy) + cfg.odom_floor_xy + 0.3 * cfg.odom_trans_noise * trans
        st = cfg.odom_rot_noise * abs(dtheta) + cfg.odom_floor_theta + 0.05 * trans
        ddx = dx + self.rng.normal(0, sx, n)
        ddy = dy + self.rng.normal(0, sy, n)
        ddt = dtheta + self.rng.normal(0, st, n)
        c, s = np.cos(self.p[:, 2]), np.sin(self.p[:, 2])
        self.p[:, 0] += c * ddx - s * ddy
        self.p[:, 1] += s * ddx + c * ddy
        self.p[:, 2] = wrap(self.p[:, 2] + ddt)
        lim_x = self.landmarks.half_length + 1.0
        lim_y = self.landmarks.half_width + 1.0
        np.clip(self.p[:, 0], -lim_x, lim_x, out=self.p[:, 0])
        np.clip(self.p[:, 1], -lim_y, lim_y, out=self.p[:, 1])

    def _post_likelihood(self, obs: PostObservation, idx: np.ndarray) -> np.ndarray:
        """(particles, len(idx)) likelihood of one observed post being each landmark in idx."""
        cfg = self.config
        r_obs, b_obs = math.hypot(obs.x, obs.y), math.atan2(obs.y, obs.x)
        d = self._posts[idx][None, :, :] - self.p[:, None, :2]
        r_pred = np.hypot(d[..., 0], d[..., 1])
        b_pred = wrap(np.arctan2(d[..., 1], d[..., 0]) - self.p[:, None, 2])
        sr = cfg.range_sigma_abs + cfg.range_sigma_rel * r_obs
        return np.exp(-0.5 * (((r_pred - r_obs) / sr) ** 2 + (wrap(b_pred - b_obs) / cfg.bearing_sigma) ** 2))

    def update_posts(self, posts: Sequence[PostObservation]) -> None:
        if not posts:
            return
        eps = self.config.outlier_probability
        like = np.ones(len(self.w))
        left = [p for p in posts if p.label == "left"]
        right = [p for p in posts if p.label == "right"]
        single = [p for p in posts if p.label not in ("left", "right")]
        if left and right:
            la = self._post_likelihood(left[0], np.array([i for i, _ in self._pairs]))
            ra = self._post_likelihood(right[0], np.array([j for _, j in self._pairs]))
            pair = ((1 - eps) * la + eps) * ((1 - eps) * ra + eps)
            like *= pair.max(axis=1)
        else:
            single += left + right
        for p in single:
            like *= (1 - eps) * self._post_likelihood(p, np.arange(len(self._posts))).max(axis=1) + eps
        self.w *= like
        total = self.w.sum()
        if not np.isfinite(total) or total <= 1e-300:
            self.w[:] = 1.0 / len(self.w)
        else:
            self.w /= total
        if 1.0 / np.sum(self.w ** 2) < self.config.resample_ratio * len(self.w):
            self._resample()

    def _resample(self) -> None:
        """Low-variance (systematic) resampling."""
        n = len(self.w)
        positions = (self.rng.random() + np.arange(n)) / n
        idx = np.minimum(np.searchsorted(np.cumsum(self.w), positions), n - 1)
        self.p = self.p[idx]
        self.w = np.full(n, 1.0 / n)

    def estimate(self) -> PoseEstimate:
        w = self.w
        x, y = float(w @ self.p[:, 0]), float(w @ self.p[:, 1])
        theta = float(math.atan2(w @ np.sin(self.p[:, 2]), w @ np.cos(self.p[:, 2])))
        d = np.column_stack([self.p[:, 0] - x, self.p[:, 1] - y, wrap(self.p[:, 2] - theta)])
        cov = (d * w[:, None]).T @ d
        return PoseEstimate(x=x, y=y, theta=theta, covariance=tuple(tuple(float(v) for v in row) for row in cov))
