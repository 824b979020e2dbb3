"""One camera frame in, every detection out: the per-frame part of perception.

The HSV conversion (and its split into channels) is shared by the detectors (ball, goal posts,
obstacles, field-line points); the ball's pixels are masked out of the goal detector's white mask
(the ball's specular highlight is white).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from time import perf_counter

import cv2
import numpy as np

from robot_models.pitch import BallSpec, FieldSpec

from .ball_detector import BallDetection, BallDetector, BallDetectorConfig, orange_mask
from .camera import CameraIntrinsics
from .goal_detector import GoalDetection, GoalDetector, GoalDetectorConfig, white_mask
from .kinematics import CameraPose
from .line_detector import LineDetector, LineDetectorConfig, LinePoints
from .obstacles import ObstacleDetection, ObstacleDetector, ObstacleDetectorConfig

#: The stages of `FramePerception.process`, in order ('goal' includes the white mask).
STAGES = ("hsv", "ball", "goal", "obstacles", "lines")


def _no_clock() -> float:
    return 0.0


@dataclass(frozen=True)
class FrameConfig:
    ball: BallDetectorConfig = field(default_factory=BallDetectorConfig)
    goal: GoalDetectorConfig = field(default_factory=GoalDetectorConfig)
    obstacles: ObstacleDetectorConfig | None = field(default_factory=ObstacleDetectorConfig)
    lines: LineDetectorConfig | None = field(default_factory=LineDetectorConfig)

    def for_pitch(self, pitch: FieldSpec, ball: BallSpec) -> FrameConfig:
        """These detectors looking for `ball` and `pitch`'s goals (the match's, not the defaults)."""
        lines = replace(self.lines, pitch=pitch) if self.lines is not None else None
        return replace(self, ball=replace(self.ball, ball=ball), goal=replace(self.goal, pitch=pitch), lines=lines)


@dataclass(frozen=True)
class FrameObservation:
    """Everything one frame showed, robot-relative, with the pose it was projected through."""

    time: float
    balls: tuple[BallDetection, ...]
    goal: GoalDetection
    obstacles: tuple[ObstacleDetection, ...]
    camera_pose: CameraPose
    lines: LinePoints = field(default_factory=LinePoints.empty)

    @property
    def ball(self) -> BallDetection | None:
        return self.balls[0] if self.balls else None


class FramePerception:
    def __init__(self, intrinsics: CameraIntrinsics, config: FrameConfig = FrameConfig()):
        self.intrinsics = intrinsics
        self.config = config
        self.ball_detector = BallDetector(config.ball)
        self.goal_detector = GoalDetector(config.goal)
        self.obstacle_detector = ObstacleDetector(config.obstacles) if config.obstacles else None
        self.line_detector = LineDetector(config.lines) if config.lines else None
        #: With `profile` on, `process` keeps a perf_counter() reading at each boundary between
        #: STAGES in `last_marks` (six list appends a frame, on or off: the timings it serves stay
        #: undisturbed);
        #: `stage_seconds()` reads them.
        self.profile = False
        self.last_marks: list[float] = []

    def stage_seconds(self) -> dict[str, float]:
        """Seconds each stage of the last `process` call with `profile` on took (empty before one)."""
        m = self.last_marks
        return {name: b - a for name, a, b in zip(STAGES, m, m[1:])}

    def process(self, image_rgb: np.ndarray, pose: CameraPose, time: float = 0.0) -> FrameObservation:
        h, w = image_rgb.shape[:2]
        if (w, h) != (self.intrinsics.width, self.intrinsics.height):
            raise ValueError(
                f"image is {w}x{h} but the intrinsics are for {self.intrinsics.width}x{self.intrinsics.height}"
            )
        clock = perf_counter if self.profile else _no_clock
        marks = [clock()]
        hsv = cv2.cvtColor(image_rgb, cv2.COLOR_RGB2HSV)
        planes = cv2.split(hsv)  # once for the ball's, the white and the obstacle masks
        marks.append(clock())
        orange = orange_mask(hsv, self.ball_detector.config, planes)
        balls = self.ball_detector.detect(image_rgb, pose, self.intrinsics, hsv=hsv, mask=orange)
        marks.append(clock())
        white = white_mask(hsv, self.goal_detector.config, self.goal_detector._tophat, planes)
        for b in balls:  # drawn straight into the mask: no full-frame exclusion mask
            cv2.circle(white, (int(b.u), int(b.v)), int(b.radius_px + 2), 0, -1)
        goal = self.goal_detector.detect(image_rgb, pose, self.intrinsics, hsv=hsv, white=white)
        marks.append(clock())
        obstacles = self.obstacle_detector.detect(hsv, pose, self.intrinsics, planes) if self.obstacle_detector else []
        marks.append(clock())
        lines = (
            self.line_detector.detect(hsv, pose, self.intrinsics, white=white)
            if self.line_detector
            else LinePoints.empty()
        )
        marks.append(clock())
        if self.profile:
            self.last_marks = marks
        return FrameObservation(
            time=time, balls=tuple(balls), goal=goal, obstacles=tuple(obstacles), camera_pose=pose, lines=lines
        )
