"""Robots as obstacles, from the colour blobs of their team jerseys.

Each robot wears its team colour on trunk, cap, upper arms and shins. Those blobs are merged
vertically into one robot, and the lowest jersey pixel (the bottom of the shins, a few centimetres
above the ground) is projected onto the ground for a robot-relative position. A robot cut off by
the bottom of the image is reported as `truncated`: it is nearer than the position says.
"""

from __future__ import annotations

from collections.abc import Sequence

import colorsys
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from .camera import CameraIntrinsics
from .goal_detector import blob_mask
from .kinematics import CameraPose
from .projection import ground_point

DEFAULT_TEAM_COLORS = {"home": (0.10, 0.30, 0.95), "away": (0.80, 0.10, 0.75)}


@dataclass(frozen=True)
class ObstacleDetectorConfig:
    team_colors: dict[str, tuple[float, float, float]] = field(default_factory=lambda: dict(DEFAULT_TEAM_COLORS))
    hue_tolerance: int = 10
    saturation_min: int = 100
    value_min: int = 40
    min_area_px: int = 12
    merge_rows: int = 8  # at the working scale
    downsample: int = 2  # robots are big: half resolution finds them at a quarter of the cost
    shin_height: float = 0.035  # lowest jersey point above the ground
    min_distance: float = 0.15  # nearer than this is the robot's own body

    def __post_init__(self) -> None:
        if not self.team_colors:
            raise ValueError("obstacle detector needs at least one team colour")
        for team, rgb in self.team_colors.items():
            if len(rgb) != 3 or any(not 0.0 <= c <= 1.0 for c in rgb):
                raise ValueError(f"team colour of {team!r} must be three values in 0..1, got {rgb!r}")


@dataclass(frozen=True)
class ObstacleDetection:
    team: str
    position: tuple[float, float]  # robot frame, metres
    distance: float
    bearing: float
    truncated: bool
    u: float
    v: float


def _opencv_hue(rgb: tuple[float, float, float]) -> int:
    return int(round(colorsys.rgb_to_hsv(*rgb)[0] * 180)) % 180


class ObstacleDetector:
    def __init__(self, config: ObstacleDetectorConfig = ObstacleDetectorConfig()):
        self.config = config
        self._hues = {team: _opencv_hue(rgb) for team, rgb in config.team_colors.items()}
        self._kernel = np.ones((config.merge_rows, 3), np.uint8)
        self._lut = self._team_lut()

    @staticmethod
    def _downsample(plane: np.ndarray, k: int) -> np.ndarray:
        """Every k-th pixel of every k-th row of one channel (a single-channel copy is cheaper than
        OpenCV's resize of the three-channel image, and picks the same pixels)."""
        return np.ascontiguousarray(plane[::k, ::k])

    def _team_lut(self) -> np.ndarray:
        """Hue (0-179) -> team index + 1 (0: no team); hue bands wrap around red."""
        lut = np.zeros(256, np.uint8)
        for i, hue in enumerate(self._hues.values()):
            for h in range(hue - self.config.hue_tolerance, hue + self.config.hue_tolerance + 1):
                lut[h % 180] = i + 1
        return lut

    def detect(
        self,
        hsv: np.ndarray,
        pose: CameraPose,
        intr: CameraIntrinsics,
        planes: Sequence[np.ndarray] | None = None,
    ) -> list[ObstacleDetection]:
        """`planes`: this frame's H, S, V channels (`cv2.split(hsv)`) if a caller already has them."""
        cfg = self.config
        out: list[ObstacleDetection] = []
        h_img = hsv.shape[0]
        k = max(1, int(cfg.downsample))
        if planes is None:
            planes = cv2.split(hsv)
        if k > 1:
            planes = [self._downsample(p, k) for p in planes]
        hue, sat, value = planes
        # One pass for all teams: saturated-and-lit pixels (single-channel thresholds), then a hue
        # lookup table.
        team_of = cv2.LUT(hue, self._lut)
        cv2.bitwise_and(team_of, cv2.threshold(sat, cfg.saturation_min - 1, 255, cv2.THRESH_BINARY)[1], dst=team_of)
        cv2.bitwise_and(team_of, cv2.threshold(value, cfg.value_min - 1, 255, cv2.THRESH_BINARY)[1], dst=team_of)
        for i, team in enumerate(self._hues):
            mask = cv2.compare(team_of, i + 1, cv2.CMP_EQ)  # type: ignore[call-overload]  # stubs lack the scalar form
            if cv2.countNonZero(mask) * k * k < cfg.min_area_px:
                continue
            merged = cv2.dilate(mask, self._kernel)
            contours, _ = cv2.findContours(merged, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
            for contour in contours:
                x, y, w, h = cv2.boundingRect(contour)
                if w * h * k * k < cfg.min_area_px:
                    continue  # the box already holds too few pixels
                own = blob_mask(mask, contour, x, y, w, h).view(np.uint8)
                if cv2.countNonZero(own) * k * k < cfg.min_area_px:
                    continue
                # OpenCV calls on the small 0/1 crop: a bounding box of its pixels gives the lowest
                # row; the columns that hold a pixel in the lowest four rows give the base's centre.
                _, oy, _, oh = cv2.boundingRect(own)
                bottom_row = oy + oh - 1
                cols = np.flatnonzero(own[max(0, bottom_row - 3) : bottom_row + 1].max(axis=0))
                u = (x + float(cols.sum()) / len(cols) + 0.5) * k
                v = (y + bottom_row + 1.0) * k
                p = ground_point(pose, intr, u, v, cfg.shin_height)
                if p is None:
                    continue
                dist = float(math.hypot(p[0], p[1]))
                if dist < cfg.min_distance:
                    continue
                out.append(
                    ObstacleDetection(
                        team=team,
                        position=(p[0], p[1]),
                        distance=dist,
                        bearing=float(math.atan2(p[1], p[0])),
                        truncated=bool(v >= h_img - k),
                        u=u,
                        v=v,
                    )
                )
        out.sort(key=lambda o: o.distance)
        return out
