"""The robot's own field pose: a particle filter over (x, y, theta), gated by its own prior.

Prediction uses the gait's odometry (dx, dy, dtheta in the robot frame since the last update).
The gait's odometry error is mostly a *scale* error that persists for seconds (the walk covers
~10-15% more or less than planned, turns differ from plan), not white noise per tick: white noise
per 10 ms tick averages out and leaves the cloud far narrower than the real error. So each particle
carries its own odometry scale (forward, sideways, turn), drawn around 1 and slowly drifting; the
particles whose scale matches the real gait survive the post corrections. White noise on top is
per second (sqrt(dt)), not per call, so a robot standing still does not diffuse.

Correction uses goal posts. The two goals look alike and the detector also reports false posts
(mostly field lines), so every observation is first *gated* against the current pose prior: it is
predicted from the cloud's mean and covariance for each post it could be, and kept only if the
Mahalanobis distance to the best one is inside a chi-square gate. A labelled pair (left/right as
seen, 2.7 m apart: 99% right in walking drills) must match one goal's posts in that order. Accepted
posts reweight the particles through a range/bearing likelihood with a uniform outlier term.
Finally no single frame may move the mean by more than `max_step_xy` / `max_step_theta`, and
corrections together by no more than `correction_rate_xy` per second: the reweighting is blended
with the prior weights until it does not (the mean is linear in the weights, so the blend factor
is exact).

The filter is a tracker: it is started from a known pose (kick-off positions are known). If it does
get lost, labelled pairs keep being rejected; after `lost_after` such frames in a row the cloud is
widened so that the gate opens and the pairs pull it back.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from collections.abc import Sequence

import numpy as np

from .field_model import FieldLandmarks
from .line_map import LineMap


@dataclass(frozen=True)
class LocalizationConfig:
    particles: int = 300
    # Odometry: per-particle scale factors ~ N(1, sigma), drifting by `odom_scale_drift` per sqrt(s).
    # forward, sideways, turn (turn: the IMU yaw change by default, see RobotPerception.gyro_heading)
    odom_scale_sigma: tuple[float, float, float] = (0.15, 0.25, 0.02)
    #: Per sqrt(s): forward, sideways, turn. The turn is the IMU's yaw change, and a MEMS gyro's
    #: scale error is ~1 %: at the walk's 0.03 a particle's turn factor wandered ~0.15 within a
    #: minute, and a 90 deg carry added 34-37 deg of heading spread (tests/perception; in the
    #: kidnap eval a carried robot's heading was 10-16 deg off, seed 2, likely from this).
    odom_scale_drift: tuple[float, float, float] = (0.03, 0.03, 0.003)
    odom_trans_noise: float = 0.05  # white std as a fraction of the step's translation
    odom_rot_noise: float = 0.05  # white std as a fraction of the step's rotation
    odom_floor_xy: float = 0.015  # m per sqrt(s): pushes, slip, sway
    odom_floor_theta: float = 0.015  # rad per sqrt(s)
    odom_walk_theta: float = 0.04  # rad per metre walked (the gait's heading drift)
    # The gait's odometry sometimes jumps (measured: -1.1 m in one 10 ms tick around a fall/get-up,
    # score drill seed 5): an increment faster than this is dropped and the cloud widened instead.
    odom_max_speed: float = 0.6  # m/s
    odom_jump_spread_xy: float = 0.05  # m added when an increment is dropped
    # Measurement model (measured on walking drills: range error median 4%, p90 25%;
    # bearing median 0.3 deg, p90 1.8 deg).
    range_sigma_abs: float = 0.05
    range_sigma_rel: float = 0.12
    bearing_sigma: float = 0.035
    outlier_probability: float = 0.15
    gate_chi2: float = 11.8  # 2 dof, 99.7%
    max_step_xy: float = 0.12  # m one frame may move the mean
    max_step_theta: float = 0.08  # rad
    correction_rate_xy: float = 0.5  # m/s: the per-frame cap refills at this rate (no 1 m in 2 s)
    lost_after: int = 10  # frames with a rejected labelled pair, none fitting between them
    lost_spread_xy: float = 1.5  # m: the search around the old estimate when lost
    lost_spread_theta: float = 0.3
    #: rad: the heading spread of a carry's search. The IMU measured the carry's turn (a gyro's
    #: scale error is ~1 %), so it is the lost search's narrowed; then a single post seen pins
    #: the position (at 0.3 rad a post 3.6 m off left a 0.6 m arc of poses that fit it).
    carry_spread_theta: float = 0.08
    lost_keep_share: float = 0.3  # of the old particles, kept in that search
    # Or, with a pair in view, a search of the poses it is seen from within reach of the old
    # estimate (m) and its heading (rad), with this spread (x, y, theta).
    lost_reach_m: float = 3.0
    lost_heading_rad: float = 1.0
    lost_pair_std: tuple[float, float, float] = (0.15, 0.15, 0.08)
    min_std_xy: float = 0.02  # the reported covariance never claims better than this
    min_std_theta: float = 0.01
    # Field-line points (line_detector.py) scored against the line distance map (line_map.py).
    line_sigma_abs: float = 0.04  # m
    line_sigma_rel: float = 0.04  # per metre of range
    line_truncate: float = 0.25  # m: a point farther from any line is an outlier, not evidence
    line_effective_points: float = 6.0  # points per frame are correlated: count N as this many
    line_min_points: int = 5
    line_gate_fraction: float = 0.35  # of points within line_gate_m at the prior mean, or skip
    line_gate_m: float = 0.3
    # After a fall the gait's odometry knows nothing of how the robot rolled and got up.
    fall_spread_xy: float = 0.25  # m added to the cloud when the robot is up again
    fall_spread_theta: float = 0.3  # rad, on top of the IMU's measured yaw change
    resample_ratio: float = 0.5
    # A search (reset_among) ends once the cloud is this narrow: one pose, tracked from then on.
    settled_std_xy: float = 0.3
    settled_std_theta: float = 0.15
    #: A wide search (a carry, or lost with no pair in view) ends only after this many of its
    #: frames saw goal posts: line points alone fit many poses of the field's repeating lines (in
    #: the kidnap eval carried robots' searches settled within 1 s on lines, 1.3-4.5 m off).
    settle_post_frames: int = 3
    #: m: the spread of the poses a single post puts particles at in a wide search (each at the
    #: heading of a particle drawn from the cloud, which the IMU keeps good).
    single_post_std_xy: float = 0.1
    search_jitter_xy: float = 0.04  # m added to each particle at a search's resampling
    search_inject_share: float = 0.1  # of the particles put at a seen pair's poses while searching
    search_jitter_theta: float = 0.02

    def __post_init__(self) -> None:
        if self.particles < 10:
            raise ValueError(f"a particle filter needs at least 10 particles, got {self.particles}")
        if not 0.0 <= self.outlier_probability < 1.0:
            raise ValueError("outlier_probability must be in [0, 1)")
        if self.gate_chi2 <= 0 or self.max_step_xy <= 0 or self.max_step_theta <= 0:
            raise ValueError("gate_chi2, max_step_xy and max_step_theta must be positive")


@dataclass(frozen=True)
class PoseEstimate:
    """Own pose in the field frame with its uncertainty (a 3x3 covariance of x, y, theta)."""

    x: float
    y: float
    theta: float
    covariance: tuple[tuple[float, ...], ...]  # 3 x 3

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


@dataclass(frozen=True)
class GateResult:
    """What the gate made of one frame's posts (for logs and tests)."""

    accepted: int
    rejected: int
    moved_xy: float  # m the mean moved in this frame
    limited: bool  # the step cap was hit


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _clip_inplace(a: np.ndarray, lo: float, hi: float) -> None:
    """np.clip(a, lo, hi, out=a) without np.clip's Python-level dispatch (same values)."""
    np.maximum(a, lo, out=a)
    np.minimum(a, hi, out=a)


def _moves_particles(method):
    """Marks a ParticleFilter method that changes the particles or weights: the cached
    estimate is dropped before and after it runs."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        self._estimate = None
        try:
            return method(self, *args, **kwargs)
        finally:
            self._estimate = None

    return wrapper


class ParticleFilter:
    def __init__(
        self,
        landmarks: FieldLandmarks,
        initial: tuple[float, float, float],
        rng: np.random.Generator,
        config: LocalizationConfig = LocalizationConfig(),
        initial_std: tuple[float, float, float] = (0.05, 0.05, 0.03),
    ):
        self.config = config
        self.landmarks = landmarks
        self.rng = rng
        self._estimate: PoseEstimate | None = None
        n = config.particles
        self.p = np.empty((n, 3))
        self.scale = np.ones((n, 3))
        self.lost_frames = 0
        self.wide_search = False  # searching from `_widen`, not from a few known poses
        self.search_post_frames = 0  # frames of the current search that saw posts
        self.times_lost = 0  # the lost rule's searches
        self.odometry_jumps = 0  # increments dropped as impossible (a gait odometry fault)
        self.step_budget = config.max_step_xy
        self.last_gate: GateResult | None = None
        self._before_carry: tuple | None = None  # the cloud before a carry's search (not_carried)
        self.reset(initial, initial_std)
        self._line_map: LineMap | None = None
        posts = landmarks.all_posts()
        self._posts = np.array([xy for _, _, xy in posts])  # (4, 2)
        self._post_labels = [label for _, label, _ in posts]
        # Pairs (left, right) as seen from the field, one per goal.
        self._pairs = [
            (i, j)
            for i, (s, lab, _) in enumerate(posts)
            for j, (s2, lab2, _) in enumerate(posts)
            if s == s2 and lab == "left" and lab2 == "right"
        ]

    @_moves_particles
    def reset(self, pose: tuple[float, float, float], std: tuple[float, float, float]) -> None:
        n, cfg = self.config.particles, self.config
        self.p[:] = np.asarray(pose, dtype=float) + self.rng.normal(size=(n, 3)) * np.asarray(std)
        self.p[:, 2] = wrap(self.p[:, 2])
        self.scale = 1.0 + self.rng.normal(size=(n, 3)) * np.asarray(cfg.odom_scale_sigma)
        np.clip(self.scale, 0.5, 1.6, out=self.scale)
        self.w = np.full(n, 1.0 / n)
        self.lost_frames = 0
        self.wide_search = False
        self.search_post_frames = 0
        self.searching = False

    @_moves_particles
    def reset_among(self, poses: Sequence[tuple[float, float, float]], std: tuple[float, float, float]) -> None:
        """The robot is at one of `poses`, not known which (a touch-line entry, a penalty's
        re-entry spots): an equal share of the particles around each, and the filter searches
        (see `searching`) until the cloud has settled on one."""
        if not poses:
            raise ValueError("reset_among needs at least one pose")
        self.reset(poses[0], std)
        which = np.arange(self.config.particles) % len(poses)
        centres = np.asarray(poses, dtype=float)[which]
        self.p[:] = centres + self.rng.normal(size=self.p.shape) * np.asarray(std)
        self.p[:, 2] = wrap(self.p[:, 2])
        self.searching = len(poses) > 1

    def _settled(self) -> None:
        """A search ends once the cloud is one pose (a wide one also once it has seen posts,
        `settle_post_frames`): from then on the filter tracks (gated)."""
        if self.searching and (not self.wide_search or self.search_post_frames >= self.config.settle_post_frames):
            _, cov = self._moments()
            cfg = self.config
            if cov[0, 0] + cov[1, 1] < cfg.settled_std_xy**2 and cov[2, 2] < cfg.settled_std_theta**2:
                self.searching = False

    # ---- prediction ----------------------------------------------------------------------------

    @_moves_particles
    def predict(self, dx: float, dy: float, dtheta: float, dt: float | None = None) -> None:
        """Move every particle by the odometry increment through its own scale, plus noise.

        `dt` (s) is the time the increment covers: the floor noise and the scale drift are per
        sqrt(second), so calling at 100 Hz or 15 Hz diffuses the cloud alike. Without `dt` the call
        is taken as one camera frame (1/15 s) and the speed check on the increment is skipped.
        """
        cfg, n = self.config, self.config.particles
        check_speed = dt is not None
        dt = max(0.0, dt) if dt is not None else 1.0 / 15.0
        self.step_budget = min(cfg.max_step_xy, self.step_budget + cfg.correction_rate_xy * dt)
        trans = math.hypot(dx, dy)
        if check_speed and trans > cfg.odom_max_speed * max(dt, 0.01) + 0.01:
            self.odometry_jumps += 1
            self.p[:, :2] += self.rng.normal(0.0, cfg.odom_jump_spread_xy, (n, 2))
            dx = dy = trans = 0.0
        moving = trans > 1e-6 or abs(dtheta) > 1e-6
        if moving and dt > 0:
            drift = np.asarray(cfg.odom_scale_drift) * math.sqrt(dt)
            self.scale += self.rng.normal(0.0, drift, (n, 3)) + 0.02 * dt * (1.0 - self.scale)
            _clip_inplace(self.scale, 0.5, 1.6)
        root = math.sqrt(dt)
        sx = cfg.odom_trans_noise * trans + cfg.odom_floor_xy * root
        st = cfg.odom_rot_noise * abs(dtheta) + cfg.odom_floor_theta * root + cfg.odom_walk_theta * trans
        # Per-column (n-element) operations on purpose: numpy releases the GIL for element-wise
        # loops over more than 500 elements, and in a camera match every release lets the render
        # thread in (measured: one (3, n) draw and (3, n) arithmetic doubled this method's time).
        ddx = dx * self.scale[:, 0] + self.rng.normal(0, sx, n)
        ddy = dy * self.scale[:, 1] + self.rng.normal(0, sx, n)
        ddt = dtheta * self.scale[:, 2] + self.rng.normal(0, st, n)
        th = self.p[:, 2]
        c, s = np.cos(th), np.sin(th)
        self.p[:, 0] += c * ddx - s * ddy
        self.p[:, 1] += s * ddx + c * ddy
        th += ddt  # wrap(), in place
        th += np.pi
        th %= 2 * np.pi
        th -= np.pi
        lim_x = self.landmarks.half_length + 1.0
        lim_y = self.landmarks.half_width + 1.0
        _clip_inplace(self.p[:, 0], -lim_x, lim_x)
        _clip_inplace(self.p[:, 1], -lim_y, lim_y)

    # ---- correction ----------------------------------------------------------------------------

    def _sigmas(self, r_obs: float) -> tuple[float, float]:
        cfg = self.config
        return cfg.range_sigma_abs + cfg.range_sigma_rel * r_obs, cfg.bearing_sigma

    def _post_likelihood(self, obs: PostObservation, idx: np.ndarray) -> np.ndarray:
        """(particles, len(idx)) likelihood of one observed post being each landmark in idx."""
        r_obs, b_obs = math.hypot(obs.x, obs.y), math.atan2(obs.y, obs.x)
        d = self._posts[idx][None, :, :] - self.p[:, None, :2]
        r_pred = np.hypot(d[..., 0], d[..., 1])
        b_pred = wrap(np.arctan2(d[..., 1], d[..., 0]) - self.p[:, None, 2])
        sr, sb = self._sigmas(r_obs)
        return np.exp(-0.5 * (((r_pred - r_obs) / sr) ** 2 + (wrap(b_pred - b_obs) / sb) ** 2))

    def mahalanobis(self, obs: PostObservation, landmark: int, mean: np.ndarray, cov: np.ndarray) -> float:
        """Squared Mahalanobis distance of an observed post from its prediction for `landmark`,
        with the prior's covariance propagated (linearised) into range/bearing."""
        lx, ly = self._posts[landmark]
        dx, dy = lx - mean[0], ly - mean[1]
        q = dx * dx + dy * dy
        r = math.sqrt(max(q, 1e-9))
        h = np.array([[-dx / r, -dy / r, 0.0], [dy / q, -dx / q, -1.0]])
        r_obs = math.hypot(obs.x, obs.y)
        sr, sb = self._sigmas(r_obs)
        s = h @ cov @ h.T + np.diag([sr * sr, sb * sb])
        nu = np.array([r_obs - r, float(wrap(math.atan2(obs.y, obs.x) - (math.atan2(dy, dx) - mean[2])))])
        return float(nu @ np.linalg.solve(s, nu))

    def _moments(self) -> tuple[np.ndarray, np.ndarray]:
        w = self.w
        x, y = float(w @ self.p[:, 0]), float(w @ self.p[:, 1])
        theta = float(math.atan2(w @ np.sin(self.p[:, 2]), w @ np.cos(self.p[:, 2])))
        d = np.column_stack([self.p[:, 0] - x, self.p[:, 1] - y, wrap(self.p[:, 2] - theta)])
        cov = (d * w[:, None]).T @ d
        return np.array([x, y, theta]), cov

    def _gate(self, obs: PostObservation, candidates: Sequence[int], mean, cov) -> tuple[int | None, float]:
        best, best_d = None, math.inf
        for k in candidates:
            d2 = self.mahalanobis(obs, k, mean, cov)
            if d2 < best_d:
                best, best_d = k, d2
        return (best if best_d <= self.config.gate_chi2 else None), best_d

    @_moves_particles
    def update_posts(self, posts: Sequence[PostObservation]) -> GateResult:
        """Gate, then fuse, one frame's posts. Returns what the gate did."""
        cfg = self.config
        if not posts:
            self.last_gate = GateResult(0, 0, 0.0, False)
            return self.last_gate
        if self.searching:
            return self._search_posts(posts)
        mean, cov = self._moments()
        cov = cov + np.diag([cfg.min_std_xy**2, cfg.min_std_xy**2, cfg.min_std_theta**2])
        eps = cfg.outlier_probability
        like = np.ones(len(self.w))
        accepted = rejected = 0
        left = [p for p in posts if p.label == "left"]
        right = [p for p in posts if p.label == "right"]
        single = [p for p in posts if p.label not in ("left", "right")]
        pair_rejected = False
        if left and right:
            pair_ok = []
            for i, j in self._pairs:
                kl, dl = self._gate(left[0], (i,), mean, cov)
                kr, dr = self._gate(right[0], (j,), mean, cov)
                if kl is not None and kr is not None:
                    pair_ok.append((dl + dr, i, j))
            if pair_ok:
                _, i, j = min(pair_ok)
                la = self._post_likelihood(left[0], np.array([i]))[:, 0]
                ra = self._post_likelihood(right[0], np.array([j]))[:, 0]
                like *= ((1 - eps) * la + eps) * ((1 - eps) * ra + eps)
                accepted += 2
            else:
                # The pair as a whole does not fit; a post of it may still (a mislabelled pair).
                pair_rejected = True
                single += left[:1] + right[:1]
            single += left[1:] + right[1:]
        else:
            single += left + right
        everything = range(len(self._posts))
        for p in single:
            k, _ = self._gate(p, everything, mean, cov)
            if k is None:
                rejected += 1
                continue
            accepted += 1
            # Near the gated landmark only: the other goal's posts must not take the particle.
            like *= (1 - eps) * self._post_likelihood(p, np.array([k]))[:, 0] + eps
        moved, limited = 0.0, False
        # A rejected pair is evidence even when one of its posts passes the gate alone (2 m off,
        # a far post often does); a fitting pair clears it. Single posts are too often false.
        if pair_rejected and self._lost_evidence(mean, (left[0], right[0])):
            self.last_gate = GateResult(accepted, rejected, 0.0, False)
            return self.last_gate
        if left and right and not pair_rejected:
            self.lost_frames = 0
        if accepted:
            moved, limited = self._reweight(like, mean)
        self.last_gate = GateResult(accepted, rejected, moved, limited)
        return self.last_gate

    def _search_posts(self, posts: Sequence[PostObservation]) -> GateResult:
        """While searching, the cloud has several modes and its mean is none of them, so nothing
        is gated on it: each particle explains a post by whichever post of the field fits it best
        (a seen pair by the better of the two goals' pairs), the outlier term keeping one false
        post from deciding, and the weights move all the way."""
        eps = self.config.outlier_probability
        like = np.ones(len(self.w))
        left = [p for p in posts if p.label == "left"]
        right = [p for p in posts if p.label == "right"]
        single = [p for p in posts if p.label not in ("left", "right")] + left[1:] + right[1:]
        self.search_post_frames += 1
        if self.wide_search and not (left and right):
            self._inject_post_poses(posts)
        if left and right:
            self._inject_pair_poses(left[0], right[0])
            pair = np.zeros(len(self.w))
            for i, j in self._pairs:
                la = self._post_likelihood(left[0], np.array([i]))[:, 0]
                ra = self._post_likelihood(right[0], np.array([j]))[:, 0]
                pair = np.maximum(pair, la * ra)
            like *= (1 - eps) * pair + eps * eps
        else:
            single += left[:1] + right[:1]
        everything = np.arange(len(self._posts))
        for p in single:
            like *= (1 - eps) * self._post_likelihood(p, everything).max(axis=1) + eps
        moved = self._reweight_fully(like)
        self.lost_frames = 0
        self.last_gate = GateResult(len(posts), 0, moved, False)
        return self.last_gate

    def _pair_poses_near(
        self, left: PostObservation, right: PostObservation, mean: np.ndarray
    ) -> list[tuple[float, float, float]]:
        """The poses a seen pair is seen from within reach of `mean` and facing about its way:
        that leaves out the symmetric field's mirrored solution (the other goal's pair)."""
        cfg = self.config
        return [
            pose
            for pose in self.poses_from_pair(left, right)
            if math.hypot(pose[0] - mean[0], pose[1] - mean[1]) <= cfg.lost_reach_m
            and abs(float(wrap(pose[2] - mean[2]))) <= cfg.lost_heading_rad
        ]

    def _inject_pair_poses(self, left: PostObservation, right: PostObservation) -> None:
        """Sensor resetting within a search: the poses a seen pair is seen from, near the cloud
        (as in `_search_from_pair`), take the places of its least likely particles."""
        cfg = self.config
        mean, _ = self._moments()
        near = self._pair_poses_near(left, right, mean)
        if not near:
            return
        k = int(len(self.w) * cfg.search_inject_share)
        centres = np.asarray(near, dtype=float)[np.arange(k) % len(near)]
        self._replace_least_likely(centres + self.rng.normal(size=(k, 3)) * np.asarray(cfg.lost_pair_std))

    def _replace_least_likely(self, poses: np.ndarray) -> None:
        """Sensor resetting's last step: `poses` take the places of the least likely particles,
        at the median weight, so that the next frames decide between them and the cloud."""
        worst = np.argsort(self.w)[: len(poses)]
        self.p[worst] = poses
        self.p[worst, 2] = wrap(self.p[worst, 2])
        self.w[worst] = np.median(self.w)
        self.w /= self.w.sum()

    def _inject_post_poses(self, posts: Sequence[PostObservation]) -> None:
        """Sensor resetting from single posts in a wide search: at the cloud's heading (the
        IMU's, good after a carry) a post seen is one of the field's posts (of its label, if it
        has one), so the robot stands at one of a few points; those within reach of the cloud
        take the places of its least likely particles, each drawn at its own heading and range."""
        cfg = self.config
        mean, _ = self._moments()
        candidates = [
            (p, k)
            for p in posts
            for k, lab in enumerate(self._post_labels)
            if p.label not in ("left", "right") or p.label == lab
        ]
        n_inject = int(len(self.w) * cfg.search_inject_share)
        if not candidates or n_inject == 0:
            return
        th = self.p[self.rng.choice(len(self.w), size=n_inject, p=self.w), 2]
        pick = np.arange(n_inject) % len(candidates)
        obs = np.array([(candidates[i][0].x, candidates[i][0].y) for i in pick])
        obs *= 1.0 + self.rng.normal(0.0, cfg.range_sigma_rel, (n_inject, 1))
        post = self._posts[[candidates[i][1] for i in pick]]
        c, s = np.cos(th), np.sin(th)
        x = post[:, 0] - (c * obs[:, 0] - s * obs[:, 1])
        y = post[:, 1] - (s * obs[:, 0] + c * obs[:, 1])
        poses = np.column_stack([x, y, th])
        poses[:, :2] += self.rng.normal(0.0, cfg.single_post_std_xy, (n_inject, 2))
        near = np.hypot(poses[:, 0] - mean[0], poses[:, 1] - mean[1]) <= cfg.lost_reach_m
        if near.any():
            self._replace_least_likely(poses[near])

    def _reweight_fully(self, like: np.ndarray) -> float:
        """A search's reweighting: no step cap. Returns how far the mean moved."""
        before, _ = self._moments()
        new = self.w * like
        total = new.sum()
        if not np.isfinite(total) or total <= 1e-300:
            return 0.0
        self.w = new / total
        cfg = self.config
        if 1.0 / np.sum(self.w**2) < cfg.resample_ratio * len(self.w):
            self._resample()
            # Roughened: copies of a few good particles spread a little, so the cloud keeps
            # looking between them instead of collapsing onto the best of a sparse first draw.
            n = len(self.w)
            self.p[:, :2] += self.rng.normal(0.0, cfg.search_jitter_xy, (n, 2))
            self.p[:, 2] = wrap(self.p[:, 2] + self.rng.normal(0.0, cfg.search_jitter_theta, n))
        after, _ = self._moments()
        self._settled()
        return float(math.hypot(after[0] - before[0], after[1] - before[1]))

    @_moves_particles
    def update_lines(self, points: np.ndarray, ranges: np.ndarray) -> GateResult:
        """Fuse field-line points (robot frame, (N, 2)) through the line distance map.

        Gate: at the prior mean, enough of the points must lie near some line; otherwise the frame
        shows something else (robots, a post's foot) or the prior is off, and it is skipped.
        """
        cfg = self.config
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        n_pts = len(pts)
        if n_pts < cfg.line_min_points:
            self.last_gate = GateResult(0, n_pts, 0.0, False)
            return self.last_gate
        if self._line_map is None:
            self._line_map = LineMap(self.landmarks)
        mean, _ = self._moments()
        c, s = math.cos(mean[2]), math.sin(mean[2])
        d_mean = self._line_map.lookup(mean[0] + c * pts[:, 0] - s * pts[:, 1], mean[1] + s * pts[:, 0] + c * pts[:, 1])
        # (a search's mean is no pose the robot could be at: no gate on it)
        if not self.searching and np.mean(d_mean <= cfg.line_gate_m) < cfg.line_gate_fraction:
            self.last_gate = GateResult(0, n_pts, 0.0, False)
            return self.last_gate
        cp, sp = np.cos(self.p[:, 2])[:, None], np.sin(self.p[:, 2])[:, None]
        fx = self.p[:, 0:1] + cp * pts[None, :, 0] - sp * pts[None, :, 1]
        fy = self.p[:, 1:2] + sp * pts[None, :, 0] + cp * pts[None, :, 1]
        d = np.minimum(self._line_map.lookup(fx, fy), cfg.line_truncate)
        sigma = cfg.line_sigma_abs + cfg.line_sigma_rel * np.asarray(ranges, dtype=float).reshape(-1)
        cost = ((d / sigma[None, :]) ** 2).sum(axis=1) * min(1.0, cfg.line_effective_points / n_pts)
        like = np.exp(-0.5 * (cost - cost.min()))
        if self.searching:
            self.last_gate = GateResult(n_pts, 0, self._reweight_fully(like), False)
            return self.last_gate
        moved, limited = self._reweight(like, mean)
        self.last_gate = GateResult(n_pts, 0, moved, limited)
        return self.last_gate

    @_moves_particles
    def _reweight(self, like: np.ndarray, prior_mean: np.ndarray) -> tuple[float, bool]:
        """Apply the likelihood, but move the mean at most max_step per frame."""
        cfg = self.config
        old = self.w.copy()
        new = old * like
        total = new.sum()
        if not np.isfinite(total) or total <= 1e-300:
            return 0.0, False
        new /= total
        self.w = new
        mean, _ = self._moments()
        dxy = float(math.hypot(mean[0] - prior_mean[0], mean[1] - prior_mean[1]))
        dth = abs(float(wrap(mean[2] - prior_mean[2])))
        alpha = min(1.0, self.step_budget / max(dxy, 1e-12), cfg.max_step_theta / max(dth, 1e-12))
        if alpha < 1.0:
            self.w = old + alpha * (new - old)
            self.w /= self.w.sum()
        if 1.0 / np.sum(self.w**2) < cfg.resample_ratio * len(self.w):
            self._resample()
        moved = min(dxy, alpha * dxy)
        self.step_budget = max(0.0, self.step_budget - moved)
        return moved, alpha < 1.0

    @_moves_particles
    def after_fall(self, yaw_change: float) -> None:
        """The robot fell and stood up again: turn the cloud by the yaw change the IMU measured
        across the fall (a gyro-integrated relative yaw) and widen it, so that the gate opens."""
        cfg, n = self.config, self.config.particles
        self.p[:, :2] += self.rng.normal(0.0, cfg.fall_spread_xy, (n, 2))
        self.p[:, 2] = wrap(self.p[:, 2] + yaw_change + self.rng.normal(0.0, cfg.fall_spread_theta, n))
        self.lost_frames = 0

    def carried(self) -> None:
        """The robot was carried by hand (its IMU felt a turn its gait did not make, robot_perception):
        it may be anywhere near, so search as a lost robot does, around the old estimate with the
        heading the IMU gives. The cloud before the search is kept for `not_carried`."""
        self._before_carry = (
            self.p.copy(),
            self.w.copy(),
            self.scale.copy(),
            (self.lost_frames, self.wide_search, self.search_post_frames, self.searching),
        )
        self._widen(self.config.carry_spread_theta)

    @_moves_particles
    def not_carried(self, turned: float = 0.0) -> None:
        """The turn taken for a carry was the start of a fall: back to the cloud before the search,
        turned by what the IMU measured since (``turned``, rad; the fall's own widening,
        `after_fall`, follows once the robot is up)."""
        if self._before_carry is None:
            return
        self.p, self.w, self.scale, flags = self._before_carry
        self.p[:, 2] = wrap(self.p[:, 2] + turned)
        self.lost_frames, self.wide_search, self.search_post_frames, self.searching = flags
        self._before_carry = None

    def carry_confirmed(self) -> None:
        """The robot stayed up after the carry's turn: the search stands; the old cloud is dropped."""
        self._before_carry = None

    @_moves_particles
    def mirror(self) -> None:
        """The robot is at the point mirror of where the cloud is (the field turned half a turn
        about its centre: what posts and lines cannot tell apart): turn the cloud with it."""
        self.p[:, :2] *= -1.0
        self.p[:, 2] = wrap(self.p[:, 2] + math.pi)
        self.lost_frames = 0

    def poses_from_pair(self, left: PostObservation, right: PostObservation) -> list[tuple[float, float, float]]:
        """The robot poses at which a seen pair (left, right) is each goal's pair exactly: the
        rotation that turns the seen left-to-right vector into the goal's, then the shift."""
        seen = math.atan2(right.y - left.y, right.x - left.x)
        out = []
        for i, j in self._pairs:
            (lx, ly), (rx, ry) = self._posts[i], self._posts[j]
            theta = math.atan2(ry - ly, rx - lx) - seen
            c, s = math.cos(theta), math.sin(theta)
            x, y = lx - (c * left.x - s * left.y), ly - (s * left.x + c * left.y)
            out.append((float(x), float(y), float(wrap(theta))))
        return out

    def _lost_evidence(self, mean: np.ndarray, pair: tuple[PostObservation, PostObservation]) -> bool:
        """A frame whose seen pair was rejected: after `lost_after` of those without a fitting
        pair between them the robot is lost and searches (returns True). (Line points that fit
        no line at the estimate told it too, once, but in camera matches that sent robots
        searching in play and ending 1-2.5 m off.)"""
        self.lost_frames += 1
        if self.lost_frames < self.config.lost_after:
            return False
        self.times_lost += 1
        self._search_from_pair(*pair, mean)
        return True

    def _search_from_pair(self, left: PostObservation, right: PostObservation, mean: np.ndarray) -> None:
        """Lost, with a pair in view: search the poses it is seen from (sensor resetting) that lie
        within reach of the old estimate and face about where the IMU's heading says, beside the
        old estimate itself. Those limits leave out the symmetric field's mirrored solution, the
        other goal's pair. No such pose: the wide search around the old estimate."""
        cfg = self.config
        near = self._pair_poses_near(left, right, mean)
        if not near:
            self._widen()
            return
        self.reset_among([(float(mean[0]), float(mean[1]), float(mean[2])), *near], cfg.lost_pair_std)
        self.searching = True

    @_moves_particles
    def _widen(self, spread_theta: float | None = None) -> None:
        """Lost: search a wide cloud around the old estimate (a kidnap, a shove the odometry never
        saw). The heading stays near the old one (the IMU's turns are good); a share of the old
        particles is kept, so that if the robot was not lost after all its posts win again."""
        cfg, n = self.config, self.config.particles
        mean, _ = self._moments()
        keep = int(n * cfg.lost_keep_share)
        idx = self.rng.choice(n, size=keep, p=self.w)
        fresh = np.empty((n - keep, 3))
        fresh[:, :2] = mean[:2] + self.rng.normal(0.0, cfg.lost_spread_xy, (n - keep, 2))
        spread = cfg.lost_spread_theta if spread_theta is None else spread_theta
        fresh[:, 2] = wrap(mean[2] + self.rng.normal(0.0, spread, n - keep))
        scale = np.clip(1.0 + self.rng.normal(size=(n - keep, 3)) * np.asarray(cfg.odom_scale_sigma), 0.5, 1.6)
        self.p = np.vstack([self.p[idx], fresh])
        self.scale = np.vstack([self.scale[idx], scale])
        self.w = np.full(n, 1.0 / n)
        self.lost_frames = 0
        self.search_post_frames = 0
        self.searching = self.wide_search = True

    @_moves_particles
    def _resample(self) -> None:
        """Low-variance (systematic) resampling."""
        n = len(self.w)
        positions = (self.rng.random() + np.arange(n)) / n
        idx = np.minimum(np.searchsorted(np.cumsum(self.w), positions), n - 1)
        self.p = self.p[idx]
        self.scale = self.scale[idx]
        self.w = np.full(n, 1.0 / n)

    def estimate(self) -> PoseEstimate:
        """The weighted mean pose and covariance; cached until the particles or weights change
        (the match asks for it several times per tick)."""
        if self._estimate is not None:
            return self._estimate
        cfg = self.config
        mean, cov = self._moments()
        cov = cov + np.diag([cfg.min_std_xy**2 / 2, cfg.min_std_xy**2 / 2, cfg.min_std_theta**2])
        self._estimate = PoseEstimate(
            x=float(mean[0]),
            y=float(mean[1]),
            theta=float(mean[2]),
            covariance=tuple(tuple(float(v) for v in row) for row in cov),
        )
        return self._estimate
