"""Field-line points: white marking pixels on the ground, projected into the robot frame.

Posts are few (and near a goal the head usually looks down at the ball), but some field line is in
view almost always: touch and goal lines, goal-area and penalty-area lines, the halfway line and
the centre circle. This detector does not fit lines; it returns a sparse set of ground points on
white markings, which localization scores against a distance map of the field's lines. That needs
no line-to-landmark association at all (the map says how far any point is from *some* line), so a
wrong association cannot happen; the pose prior keeps the symmetric field unambiguous.

Sampling is sparse on purpose (every `row_step`-th row and `col_step`-th column): a white run
across a sampled row or column is a line crossing; its centre is one point. Runs much wider than a
line at that range (a robot's white body, a post seen from close, a line seen lengthwise) are
dropped, and so is everything beyond `max_range_m` (a pixel's ground range error grows with the
square of the range).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from robot_models.pitch import FieldSpec

from .camera import CameraIntrinsics
from .kinematics import CameraPose
from .projection import pixel_to_ground


@dataclass(frozen=True)
class LineDetectorConfig:
    value_min: int = 150
    saturation_max: int = 60
    row_step: int = 8
    col_step: int = 10
    width_slack: float = 2.5  # a run may be this many times the expected width ...
    width_slack_px: float = 3.0  # ... plus this many pixels (blur, oblique crossings)
    max_range_m: float = 4.0
    max_points: int = 48
    #: The field whose lines it looks for (robot_models.pitch; RobotPerception passes the match's).
    pitch: FieldSpec = field(default_factory=FieldSpec)

    @property
    def line_width(self) -> float:
        return self.pitch.line_width

    def __post_init__(self) -> None:
        if self.row_step < 1 or self.col_step < 1 or self.max_points < 1:
            raise ValueError("line detector steps and max_points must be at least 1")


@dataclass(frozen=True)
class LinePoints:
    """Ground points on field markings, robot frame (N, 2), and their ranges (N,)."""

    points: np.ndarray
    ranges: np.ndarray

    @staticmethod
    def empty() -> LinePoints:
        return LinePoints(np.zeros((0, 2)), np.zeros(0))

    def __len__(self) -> int:
        return len(self.ranges)


def _runs(*masks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(scan line, start, end) of the nonzero runs along axis 1 of 2-D 0/255 (or boolean) arrays,
    stacked in one array (lines of the later masks are numbered after those of the earlier ones,
    shorter lines padded with zeros): one pass of array operations for all of them."""
    n = sum(m.shape[0] for m in masks)
    length = max(m.shape[1] for m in masks)
    padded = np.zeros((n, length + 2), np.uint8)
    k = 0
    for m in masks:
        padded[k : k + m.shape[0], 1 : m.shape[1] + 1] = m
        k += m.shape[0]
    # uint8 differences wrap (0 - 255 = 1) but stay nonzero exactly at run starts and ends.
    edges = np.flatnonzero(np.diff(padded, axis=1).ravel())  # starts and ends alternate per line
    line, col = np.divmod(edges, length + 1)
    return line[0::2], col[0::2], col[1::2]


def _ground_top_row(pose: CameraPose, intr: CameraIntrinsics, height: int) -> int:
    """A row at or above the first one with a pixel below the horizon (0: none is cut off).

    The horizon is a straight image line; over the image's width its highest point is at one
    of the two sides, and every pixel row above it sees only sky (or the far walls)."""
    r = pose.rotation
    if r[2, 2] <= 1e-6:  # looking straight down or rolled past 90 deg: no simple cut
        return 0
    v_min = min(
        intr.cy + intr.fy * (r[2, 0] - r[2, 1] * (u - intr.cx) / intr.fx) / r[2, 2] for u in (0.0, float(intr.width))
    )
    return int(min(max(0.0, math.floor(v_min) - 1), height))


class LineDetector:
    def __init__(self, config: LineDetectorConfig = LineDetectorConfig()):
        self.config = config

    def detect(
        self,
        hsv: np.ndarray,
        pose: CameraPose,
        intr: CameraIntrinsics,
        exclude: np.ndarray | None = None,
        white: np.ndarray | None = None,
    ) -> LinePoints:
        """`white`: a white mask already computed for this frame (the goal detector's), else one is
        made from `hsv` with this config's thresholds."""
        cfg = self.config
        h, w = hsv.shape[:2]
        if white is None:
            white = cv2.inRange(hsv, (0, 0, cfg.value_min), (180, cfg.saturation_max, 255))
        # Only rows below the horizon can hold ground points: sampled rows start there, and columns
        # one row above it (a column run reaching that row crosses the horizon: it is dropped as
        # cut, as it would be for its width).
        top = _ground_top_row(pose, intr, h)
        if top >= h:
            return LinePoints.empty()
        c_top = max(0, top - 1)
        r0 = cfg.row_step // 2
        r0 += max(0, -(-(top - r0) // cfg.row_step)) * cfg.row_step
        c0 = cfg.col_step // 2
        rows = white[r0 :: cfg.row_step]
        cols = white[c_top:, c0 :: cfg.col_step].T
        if exclude is not None:
            rows = (rows > 0) & (exclude[r0 :: cfg.row_step] == 0)
            cols = (cols > 0) & (exclude[c_top:, c0 :: cfg.col_step].T == 0)
        # Row and column scans in one run search: line i < n_rows is sampled row i, the others
        # are sampled columns (transposed), each with its own centre, coordinate and length.
        n_rows = rows.shape[0]
        line, start, end = _runs(rows, cols)
        is_row = line < n_rows
        centre = (start + end) / 2.0
        coord = np.where(is_row, line * cfg.row_step + r0, (line - n_rows) * cfg.col_step + c0) + 0.5
        u = np.where(is_row, centre, coord)
        v = np.where(is_row, coord, centre + c_top)
        length = (end - start).astype(float)
        # Runs touching the image border (or the cut above the horizon) may be cut: their centre is
        # not the line's.
        inside = (start > 0) & (end < np.where(is_row, w, h - c_top))
        if not inside.any():
            return LinePoints.empty()
        u, v, length = u[inside], v[inside], length[inside]
        ground = pixel_to_ground(pose, intr, u, v)
        ok = np.isfinite(ground[:, 0])
        rel = ground[:, :2] - pose.translation[:2]
        cam_range = np.sqrt((rel**2).sum(axis=1) + pose.translation[2] ** 2)
        expected = intr.fx * cfg.line_width / np.where(ok, cam_range, 1.0)
        ranges = np.hypot(ground[:, 0], ground[:, 1])
        ok &= length <= cfg.width_slack * expected + cfg.width_slack_px
        ok &= ranges <= cfg.max_range_m
        pts, rng = ground[ok, :2], ranges[ok]
        if len(rng) > cfg.max_points:
            keep = np.linspace(0, len(rng) - 1, cfg.max_points).round().astype(int)
            pts, rng = pts[keep], rng[keep]
        return LinePoints(pts, rng)
