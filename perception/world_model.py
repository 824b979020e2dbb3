"""Per-robot world model: what the behaviours act on, as a frozen snapshot.

Inputs per tick: odometry from the gait; per camera frame: a FrameObservation (detections projected
through the pose the robot computed itself). Optionally a teammate's shared ball. In the modes named
`oracle` and `noisy-oracle` -- and only there -- the runner passes simulator truth (OracleTruth)
instead of camera frames; `noisy-oracle` corrupts it with the noise model in NoisyOracleConfig.
"""

from __future__ import annotations

from collections.abc import Sequence

import math
from dataclasses import dataclass, field

import numpy as np

from .ball_detector import BallDetection
from .ball_filter import BallFilter, BallFilterConfig, measurement_covariance
from .camera import CameraIntrinsics
from .field_model import FieldLandmarks
from .localization import LocalizationConfig, ParticleFilter, PoseEstimate, PostObservation
from .mirror_check import MirrorCheck, MirrorCheckConfig, SharedBall
from .pipeline import FrameObservation
from .projection import project_points

MODES = ("camera", "oracle", "noisy-oracle")


@dataclass(frozen=True)
class Odometry:
    """Motion since the last read, in the robot frame at the last read (metres, radians)."""

    dx: float = 0.0
    dy: float = 0.0
    dtheta: float = 0.0


@dataclass(frozen=True)
class OracleTruth:
    """Simulator truth, for the `oracle` and `noisy-oracle` modes only."""

    robot_pose: tuple[float, float, float]
    ball_xy: tuple[float, float]
    ball_velocity: tuple[float, float] = (0.0, 0.0)
    obstacles: tuple[tuple[float, float, str], ...] = ()  # field-frame (x, y, team)


@dataclass(frozen=True)
class NoisyOracleConfig:
    ball_sigma_abs: float = 0.03
    ball_sigma_rel: float = 0.04  # of the distance
    pose_sigma_xy: float = 0.05
    pose_sigma_theta: float = 0.03
    dropout: float = 0.1  # probability a frame misses the ball
    view_half_angle: float = math.radians(29.0 + 90.0)  # what a panning head could cover


@dataclass(frozen=True)
class WorldModelConfig:
    mode: str = "camera"
    localization: LocalizationConfig = field(default_factory=LocalizationConfig)
    ball: BallFilterConfig = field(default_factory=BallFilterConfig)
    noisy_oracle: NoisyOracleConfig = field(default_factory=NoisyOracleConfig)
    mirror: MirrorCheckConfig = field(default_factory=MirrorCheckConfig)
    min_ball_confidence: float = 0.3  # a detection below this is not fused
    goal_memory: float = 2.0  # s a goal observation stays in the snapshot

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"unknown world model mode {self.mode!r}; choose one of {', '.join(MODES)}")


@dataclass(frozen=True)
class BallEstimate:
    position_robot: tuple[float, float]
    velocity_robot: tuple[float, float]
    position_field: tuple[float, float]
    velocity_field: tuple[float, float]
    covariance_robot: tuple[tuple[float, float], tuple[float, float]]
    confidence: float  # 0..1, decays while unseen
    seen: bool  # detected in the latest frame
    time_since_seen: float  # s (inf if never)
    source: str  # 'camera', 'teammate', 'oracle', 'noisy-oracle' or 'none'

    @property
    def distance(self) -> float:
        return math.hypot(*self.position_robot)

    @property
    def bearing(self) -> float:
        return math.atan2(self.position_robot[1], self.position_robot[0])


@dataclass(frozen=True)
class GoalObservation:
    seen: bool  # in the latest frame
    time_since_seen: float
    bearing: float | None  # robot frame, rad: goal centre if both posts, else the post seen
    distance: float | None
    left_post: tuple[float, float] | None  # robot frame, as seen (viewer's left)
    right_post: tuple[float, float] | None
    posts: tuple[tuple[float, float, str], ...]  # every post: (x, y, label)


@dataclass(frozen=True)
class Obstacle:
    position: tuple[float, float]  # robot frame
    team: str
    distance: float
    bearing: float
    truncated: bool = False  # cut by the image bottom: nearer than it says


@dataclass(frozen=True)
class WorldSnapshot:
    time: float
    mode: str
    ball: BallEstimate
    pose: PoseEstimate
    goal: GoalObservation
    obstacles: tuple[Obstacle, ...]
    frame_processed: bool  # a camera (or oracle) frame arrived since the last snapshot


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


class WorldModel:
    def __init__(
        self,
        landmarks: FieldLandmarks,
        initial_pose: tuple[float, float, float],
        config: WorldModelConfig = WorldModelConfig(),
        rng: np.random.Generator | None = None,
        intrinsics: CameraIntrinsics | None = None,
    ):
        self.config = config
        self.mode = config.mode
        self.landmarks = landmarks
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.intrinsics = intrinsics
        self.localization = ParticleFilter(landmarks, initial_pose, self.rng, config.localization)
        self.mirror_check = MirrorCheck(config.mirror)
        self.time = 0.0
        self._forget_observations()

    def _forget_observations(self) -> None:
        """Ball, goal, obstacles and the oracle pose as before any frame."""
        self.ball = BallFilter(self.config.ball)
        self._ball_source = "none"
        self._ball_seen = False
        self._goal = GoalObservation(False, math.inf, None, None, None, None, ())
        self._goal_time = -math.inf
        self._obstacles: tuple[Obstacle, ...] = ()
        self._frame = False
        self._oracle_pose: PoseEstimate | None = None
        self._shared: tuple[SharedBall, ...] = ()  # the teammates' balls, for the mirror check
        self.mirror_check.reset()

    def relocalize(
        self, pose: tuple[float, float, float], std: tuple[float, float, float] = (0.05, 0.05, 0.03)
    ) -> None:
        """The robot was carried to a known pose (field frame), as handlers do at half time: the
        filter restarts there (the field is symmetric, so a tracker left alone could lock onto the
        mirrored pose) and what was seen from the old pose (the ball, in the robot frame) is dropped."""
        self.localization.reset(pose, std)
        self._forget_observations()

    def relocalize_among(
        self, poses: Sequence[tuple[float, float, float]], std: tuple[float, float, float] = (0.2, 0.1, 0.15)
    ) -> None:
        """The robot was put at one of `poses` (field frame) without being told which: the rules'
        touch-line entry points of its team, or the two penalty re-entry spots."""
        self.localization.reset_among(poses, std)
        self._forget_observations()

    # ---- prediction ----------------------------------------------------------------------------

    def predict(self, time: float, odometry: Odometry | None = None) -> None:
        """Advance to `time` (s) with the odometry since the last call."""
        dt = max(0.0, time - self.time)
        self.time = time
        od = odometry or Odometry()
        self.ball.predict(dt, od.dx, od.dy, od.dtheta)
        if self.mode == "camera":
            self.localization.predict(od.dx, od.dy, od.dtheta, dt)

    # ---- corrections ---------------------------------------------------------------------------

    def observe(self, frame: FrameObservation, frame_period: float = 1 / 15) -> None:
        """Fuse one processed camera frame (mode 'camera')."""
        if self.mode != "camera":
            raise ValueError(f"camera frames are not used in mode {self.mode!r}; call observe_oracle")
        self._frame = True
        det = frame.ball
        self._ball_seen = False
        if det is not None and det.position is not None and det.confidence >= self.config.min_ball_confidence:
            r = measurement_covariance(det.position[0], det.position[1], height=max(frame.camera_pose.height, 0.1))
            if self.ball.update(det.position[:2], r, det.confidence):
                self._ball_seen = True
                self._ball_source = "camera"
        elif self.ball.initialised and self._should_see_ball(frame):
            self.ball.missed(frame_period)
        posts = frame.goal.posts
        if posts:
            self.localization.update_posts([PostObservation(p.position[0], p.position[1], p.label) for p in posts])
            g = frame.goal
            dist = None
            if g.both_posts:
                assert g.left is not None and g.right is not None  # both_posts: both are set
                mid = np.add(g.left.position, g.right.position) / 2
                dist = float(np.hypot(*mid))
            else:
                dist = max(posts, key=lambda p: p.confidence).distance
            self._goal = GoalObservation(
                seen=True,
                time_since_seen=0.0,
                bearing=g.bearing,
                distance=dist,
                left_post=g.left.position if g.left else None,
                right_post=g.right.position if g.right else None,
                posts=tuple((p.position[0], p.position[1], p.label) for p in posts),
            )
            self._goal_time = self.time
        else:
            self._goal = GoalObservation(
                False,
                self.time - self._goal_time,
                self._goal.bearing,
                self._goal.distance,
                self._goal.left_post,
                self._goal.right_post,
                self._goal.posts,
            )
        self._obstacles = tuple(
            Obstacle(o.position, o.team, o.distance, o.bearing, o.truncated) for o in frame.obstacles
        )
        if len(frame.lines):
            self.localization.update_lines(frame.lines.points, frame.lines.ranges)
        self._check_mirror(det)

    def _check_mirror(self, det: BallDetection | None) -> None:
        """After a frame: does the ball, as this robot and its teammates see it, say its pose is
        the mirror image of the true one (perception/mirror_check.py)? Then the cloud turns. The
        sighting, not the ball filter: a mirrored robot's filter holds its teammates' ball (in its
        mirrored frame) and rejects its own eyes as an outlier."""
        if det is None or det.position is None or self.localization.searching:
            return
        pose = self.localization.estimate()
        field_ball = _rot(pose.theta) @ np.asarray(det.position[:2]) + (pose.x, pose.y)
        ball = (float(field_ball[0]), float(field_ball[1]))
        if self.mirror_check.update(ball, float(det.confidence), self._shared):
            self.localization.mirror()

    def _should_see_ball(self, frame: FrameObservation) -> bool:
        if self.intrinsics is None:
            return False
        bx, by = self.ball.x[:2]
        if math.hypot(bx, by) > 3.0:
            return False
        uv = project_points(frame.camera_pose, self.intrinsics, np.array([[bx, by, self.landmarks.ball_radius]]))[0]
        if not np.all(np.isfinite(uv)):
            return False
        m = 10.0
        return m <= uv[0] <= self.intrinsics.width - m and m <= uv[1] <= self.intrinsics.height - m

    def observe_oracle(self, truth: OracleTruth) -> None:
        """Simulator truth: exact in mode 'oracle', corrupted in mode 'noisy-oracle'."""
        if self.mode not in ("oracle", "noisy-oracle"):
            raise ValueError(
                f"simulator truth is only accepted in the 'oracle' and 'noisy-oracle' modes, not in {self.mode!r}"
            )
        self._frame = True
        noisy = self.mode == "noisy-oracle"
        nc = self.config.noisy_oracle
        x, y, th = truth.robot_pose
        if noisy:
            x += self.rng.normal(0, nc.pose_sigma_xy)
            y += self.rng.normal(0, nc.pose_sigma_xy)
            th += self.rng.normal(0, nc.pose_sigma_theta)
            cov = np.diag([nc.pose_sigma_xy**2, nc.pose_sigma_xy**2, nc.pose_sigma_theta**2])
        else:
            cov = np.zeros((3, 3))
        self._oracle_pose = PoseEstimate(
            x, y, float(math.remainder(th, 2 * math.pi)), tuple(tuple(float(v) for v in row) for row in cov)
        )
        tx, ty, tth = truth.robot_pose
        rel = _rot(-tth) @ (np.array(truth.ball_xy) - (tx, ty))
        vel = _rot(-tth) @ np.array(truth.ball_velocity)
        d = float(np.hypot(*rel))
        visible = True
        if noisy:
            visible = abs(math.atan2(rel[1], rel[0])) <= nc.view_half_angle and self.rng.random() >= nc.dropout
            rel = rel + self.rng.normal(0, nc.ball_sigma_abs + nc.ball_sigma_rel * d, 2)
        self._ball_seen = visible
        if visible:
            s = nc.ball_sigma_abs + nc.ball_sigma_rel * d if noisy else 1e-3
            if noisy:
                self.ball.update(rel, np.eye(2) * s * s, 1.0)
            else:
                self.ball.restart(rel, np.eye(2) * s * s, 1.0)
                self.ball.x[2:] = vel
                self.ball.time_since_seen = 0.0
            self._ball_source = self.mode
        self._obstacles = tuple(self._oracle_obstacle(o, (tx, ty, tth)) for o in truth.obstacles)

    @staticmethod
    def _oracle_obstacle(o: tuple[float, float, str], pose) -> Obstacle:
        rel = _rot(-pose[2]) @ (np.array(o[:2]) - pose[:2])
        return Obstacle((float(rel[0]), float(rel[1])), o[2], float(np.hypot(*rel)), float(math.atan2(rel[1], rel[0])))

    def fuse_teammates_ball(self, shared: Sequence[SharedBall]) -> bool:
        """The most confident of the balls teammates share, fused as `fuse_teammate_ball` does
        (the first of equals; none without confidence). They are kept for the next frame's
        mirror check."""
        self._shared = tuple(shared)
        best = None
        for b in self._shared:
            if b.confidence > 0 and (best is None or b.confidence > best.confidence):
                best = b
        if best is None:
            return False
        return self.fuse_teammate_ball(best.position, best.confidence, max(0.0, best.age_s))

    def fuse_teammate_ball(
        self, position_field: tuple[float, float], confidence: float, age: float = 0.0, sigma: float = 0.2
    ) -> bool:
        """A teammate's shared ball (field frame). Used when ours is weaker; returns True if fused.

        Its uncertainty is the teammate's, plus our own pose uncertainty (to bring it into our
        frame), plus what the ball may have rolled since (1 m/s times its age).
        """
        if not 0.0 <= confidence <= 1.0 or age < 0 or sigma <= 0:
            raise ValueError("teammate ball needs confidence in [0, 1], a non-negative age and a positive sigma")
        shared_conf = confidence * math.exp(-age / self.config.ball.confidence_time_constant)
        if shared_conf <= self.ball.confidence:  # decided before any frame change: most calls end here
            return False
        pose = self.pose()
        rel = _rot(-pose.theta) @ (np.array(position_field) - (pose.x, pose.y))
        d = float(np.hypot(*rel))
        s = sigma + pose.std_xy + pose.std_theta * d + 1.0 * age
        if self.ball.confidence < 0.1:
            self.ball.restart(rel, np.eye(2) * s * s, 0.5 * shared_conf)
            self.ball.time_since_seen = math.inf if self._ball_source == "none" else self.ball.time_since_seen
            self._ball_source = "teammate"
            return True
        accepted = self.ball.update(rel, np.eye(2) * s * s, 0.5 * shared_conf, seen=False)
        if accepted:
            self._ball_source = "teammate"
        return accepted

    # ---- output --------------------------------------------------------------------------------

    def pose(self) -> PoseEstimate:
        if self.mode != "camera" and self._oracle_pose is not None:
            return self._oracle_pose
        return self.localization.estimate()

    def snapshot(self) -> WorldSnapshot:
        pose = self.pose()
        rot = _rot(pose.theta)
        p = self.ball.x[:2]
        v = self.ball.x[2:]
        pf = rot @ p + (pose.x, pose.y)
        vf = rot @ v
        cov = self.ball.P[:2, :2]
        ball = BallEstimate(
            position_robot=(float(p[0]), float(p[1])),
            velocity_robot=(float(v[0]), float(v[1])),
            position_field=(float(pf[0]), float(pf[1])),
            velocity_field=(float(vf[0]), float(vf[1])),
            covariance_robot=((float(cov[0, 0]), float(cov[0, 1])), (float(cov[1, 0]), float(cov[1, 1]))),
            confidence=float(self.ball.confidence) if self.ball.initialised else 0.0,
            seen=self._ball_seen,
            time_since_seen=float(self.ball.time_since_seen),
            source=self._ball_source,
        )
        goal = self._goal
        if not goal.seen:
            age = self.time - self._goal_time
            if age > self.config.goal_memory:  # too old to act on: odometry has moved us since
                goal = GoalObservation(False, age, None, None, None, None, ())
            else:
                goal = GoalObservation(
                    False, age, goal.bearing, goal.distance, goal.left_post, goal.right_post, goal.posts
                )
        snap = WorldSnapshot(
            time=self.time,
            mode=self.mode,
            ball=ball,
            pose=pose,
            goal=goal,
            obstacles=self._obstacles,
            frame_processed=self._frame,
        )
        self._frame = False
        return snap
