"""Finds the white goal posts and labels them left/right when both of a goal are seen.

White pixels (low saturation, high value) are opened with a vertical kernel, which removes the
field lines that run across the image and the crossbar; within each remaining blob, runs of "tall"
columns are post candidates (so a whole goal frame, posts joined by the crossbar, still splits into
its two posts). A candidate is kept only if it stands like a post: its base, projected onto the
ground, gives a distance at which a post of the known diameter has about the candidate's width, and
it rises towards where a post of the known height would end (a field line running away from the
camera ends at the horizon and narrows upwards). The goal's bearing is that of the midpoint of a
labelled pair, or of the single post seen.
"""

from __future__ import annotations

from collections.abc import Sequence

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from robot_models.pitch import FieldSpec

from .camera import CameraIntrinsics
from .kinematics import CameraPose
from .projection import ground_point, project_point


@dataclass(frozen=True)
class GoalDetectorConfig:
    value_min: int = 150
    saturation_max: int = 60
    # Posts are vertical, so the sun barely lights them: often grey (V ~100-170) in front of a grey
    # net. A horizontal top-hat keeps what is brighter than its surroundings over `tophat_width`.
    tophat_width: int = 41
    tophat_min: int = 28
    tophat_value_min: int = 85
    open_rows: int = 5
    min_height_px: int = 8
    width_ratio_min: float = 0.35  # only the lit core of the cylinder passes the value floor
    width_ratio_max: float = 2.2
    min_height_fraction: float = 0.55  # of the post's expected visible height
    min_taper: float = 0.55  # top width / bottom width
    pair_tolerance: float = 0.35  # relative error allowed on that separation
    max_range_m: float = 10.0
    border_px: int = 1  # a candidate touching the left/right image border is cut: unranged
    # Row centres must follow the image of a world vertical: a ground line cut to a column window
    # (a slanted line at the image border, a corner, a line cut by the ball) drifts sideways.
    max_drift_fraction: float = 0.45  # of the post's width, top quarter vs bottom quarter
    max_drift_px: float = 1.5  # allowed on top of that (pixel quantisation)
    #: The field whose goals it looks for (robot_models.pitch; RobotPerception passes the match's).
    pitch: FieldSpec = field(default_factory=FieldSpec)

    @property
    def post_diameter(self) -> float:
        return self.pitch.post_diameter

    @property
    def post_height(self) -> float:
        """Ground to the crossbar's top: the posts reach it."""
        return self.pitch.goal_height + self.pitch.post_diameter / 2

    @property
    def goal_width(self) -> float:
        """Between the posts' centres."""
        return self.pitch.goal_width + self.pitch.post_diameter

    def __post_init__(self) -> None:
        if self.open_rows < 1 or self.min_height_px < 1:
            raise ValueError("goal detector kernel and minimum height must be at least one pixel")
        if self.post_diameter <= 0 or self.post_height <= 0 or self.goal_width <= 0:
            raise ValueError("goal detector needs positive post diameter, post height and goal width")


@dataclass(frozen=True)
class PostDetection:
    """One post: its base in the image and its centre on the ground in the robot frame."""

    u: float
    v: float
    width_px: float
    position: tuple[float, float]
    distance: float
    bearing: float  # rad, robot frame, counter-clockwise from x
    label: str  # 'left', 'right' (as seen from the robot, when both posts of a goal are seen) or 'unknown'
    confidence: float


@dataclass(frozen=True)
class GoalDetection:
    """What one frame says about the goal in view."""

    posts: tuple[PostDetection, ...]
    bearing: float | None  # of the goal centre (pair) or of the single post seen
    left: PostDetection | None = None
    right: PostDetection | None = None

    @property
    def both_posts(self) -> bool:
        return self.left is not None and self.right is not None


def white_mask(
    hsv: np.ndarray,
    cfg: GoalDetectorConfig,
    kernel: np.ndarray | None = None,
    planes: Sequence[np.ndarray] | None = None,
) -> np.ndarray:
    """Achromatic pixels that are bright, or brighter than their horizontal neighbourhood.
    `planes`: this frame's H, S, V channels (`cv2.split(hsv)`) if a caller already has them."""
    if planes is None:  # contiguous channels: morphology on a strided view would copy
        sat, value = cv2.extractChannel(hsv, 1), cv2.extractChannel(hsv, 2)
    else:
        sat, value = planes[1], planes[2]
    # Single-channel thresholds on S and V: a third of the cost of a three-channel inRange.
    grey = cv2.threshold(sat, cfg.saturation_max, 255, cv2.THRESH_BINARY_INV)[1]
    cv2.bitwise_and(grey, cv2.threshold(value, cfg.tophat_value_min - 1, 255, cv2.THRESH_BINARY)[1], dst=grey)
    if kernel is None:
        kernel = np.ones((1, cfg.tophat_width), np.uint8)
    ridge = cv2.morphologyEx(value, cv2.MORPH_TOPHAT, kernel)
    bright = cv2.threshold(value, cfg.value_min - 1, 255, cv2.THRESH_BINARY)[1]
    ridge = cv2.threshold(ridge, cfg.tophat_min - 1, 255, cv2.THRESH_BINARY)[1]
    return np.bitwise_and(grey, np.bitwise_or(bright, ridge))


def blob_mask(mask: np.ndarray, contour: np.ndarray, x: int, y: int, w: int, h: int) -> np.ndarray:
    """Boolean pixels of `mask` (an OpenCV 0/255 mask) inside one outer contour, cropped to its
    bounding box."""
    roi = np.zeros((h, w), np.uint8)
    cv2.drawContours(roi, [contour], -1, 1, thickness=-1, offset=(-x, -y))
    # 1 & 255 = 1: a 0/1 byte array, which is a valid boolean array (one OpenCV call, no temporaries).
    return cv2.bitwise_and(roi, mask[y : y + h, x : x + w]).view(bool)


def _column_centre(rows: np.ndarray, x0: int) -> float:
    """Mean image column (pixel centres) of the True pixels of `rows`, whose column 0 is x0."""
    counts = rows.sum(axis=0).tolist()
    total = sum(counts)
    return x0 + 0.5 + sum(j * c for j, c in enumerate(counts)) / max(total, 1)


def _column_runs(tall: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) of runs of True, bridging single-column gaps."""
    runs, start, gap = [], None, 0
    for i, t in enumerate(tall.tolist()):  # Python bools: iterating numpy scalars is ~5x slower
        if t:
            if start is None:
                start = i
            gap, last = 0, i
        elif start is not None:
            gap += 1
            if gap > 1:
                runs.append((start, last + 1))
                start = None
    if start is not None:
        runs.append((start, last + 1))
    return runs


class GoalDetector:
    def __init__(self, config: GoalDetectorConfig = GoalDetectorConfig()):
        self.config = config
        self._kernel = np.ones((config.open_rows, 1), np.uint8)
        self._tophat = np.ones((1, config.tophat_width), np.uint8)

    def detect(
        self,
        image_rgb: np.ndarray,
        pose: CameraPose,
        intrinsics: CameraIntrinsics,
        hsv: np.ndarray | None = None,
        exclude: np.ndarray | None = None,
        white: np.ndarray | None = None,
    ) -> GoalDetection:
        """`exclude`: an optional mask of pixels known to be something else (e.g. the ball).
        `white`: this frame's `white_mask` if already computed (it is not modified)."""
        cfg = self.config
        if hsv is None:
            hsv = cv2.cvtColor(image_rgb, cv2.COLOR_RGB2HSV)
        mask = white_mask(hsv, cfg, self._tophat) if white is None else white
        if exclude is not None:
            mask = mask.copy()  # `white` is the caller's
            mask[exclude > 0] = 0
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, self._kernel)
        # findContours is ~20x cheaper than connectedComponents here (OpenCV 5, 320x240).
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        posts: list[PostDetection] = []
        h_img = mask.shape[0]
        for contour in contours:
            x, y, w, h = cv2.boundingRect(contour)
            if h < cfg.min_height_px or self._box_cannot_hold_post(x, y, w, h, pose, intrinsics):
                continue
            sub = blob_mask(mask, contour, x, y, w, h)
            counts = sub.sum(axis=0)
            tall = counts >= max(cfg.min_height_px, 0.5 * counts.max())
            for c0, c1 in _column_runs(tall):
                post, why = self._check(sub[:, c0:c1], x + c0, y, h_img, pose, intrinsics)
                if why == "wide" and c1 - c0 >= 4:
                    post = self._ridge(
                        sub[:, c0:c1], hsv[y : y + h, x + c0 : x + c1, 2], x + c0, y, h_img, pose, intrinsics
                    )
                if post is not None:
                    posts.append(post)
        return self._label(posts)

    def _box_cannot_hold_post(self, x: int, y: int, w: int, h: int, pose: CameraPose, intr: CameraIntrinsics) -> bool:
        """True when no post candidate inside this bounding box could pass `_check`'s range tests.

        Most white blobs are line pieces or far-side clutter, and the per-blob work (mask, column
        and row counts) is most of the detector's cost. A candidate's base lies in the box at least
        `min_height_px` rows below its top; a pixel higher up a column sees the ground farther away.
        So: both bottom corners above the horizon -> every base is; the bottom edge beyond range
        (with a post's diameter and the camera's offset as slack) -> every base is; the box narrower
        than the narrowest post allowed at the farthest base it can hold -> every candidate is.
        "Higher up is farther" needs the image upright (the camera's up axis above the horizontal:
        R[2][2] > 0); for any other pose nothing is rejected here.
        """
        cfg = self.config
        if pose.floats[0][2][2] <= 1e-6:
            return False
        bottom = float(y + h)
        left, right = ground_point(pose, intr, x, bottom), ground_point(pose, intr, x + w, bottom)
        if left is None and right is None:
            return True
        tx, ty, tz = pose.floats[1]
        if left is not None and right is not None:
            # Nearest point of the bottom edge's ground segment to the camera's foot.
            ex, ey = right[0] - left[0], right[1] - left[1]
            ee = ex * ex + ey * ey
            s = 0.0 if ee <= 0.0 else min(1.0, max(0.0, ((tx - left[0]) * ex + (ty - left[1]) * ey) / ee))
            near = math.hypot(left[0] + s * ex - tx, left[1] + s * ey - ty)
            if near - math.hypot(tx, ty) - cfg.post_diameter > cfg.max_range_m:
                return True
        top_base = float(y + cfg.min_height_px)
        far_left, far_right = ground_point(pose, intr, x, top_base), ground_point(pose, intr, x + w, top_base)
        if far_left is not None and far_right is not None:
            cam_range = max(math.sqrt((p[0] - tx) ** 2 + (p[1] - ty) ** 2 + tz * tz) for p in (far_left, far_right))
            # 10 % slack on the range: the widest box is still below the narrowest post.
            if w / (intr.fx * cfg.post_diameter / (1.1 * cam_range)) < cfg.width_ratio_min:
                return True
        return False

    def _candidate(
        self, cols: np.ndarray, x0: int, y0: int, h_img: int, pose: CameraPose, intr: CameraIntrinsics
    ) -> PostDetection | None:
        post, _ = self._check(cols, x0, y0, h_img, pose, intr)
        return post

    def _check(
        self, cols: np.ndarray, x0: int, y0: int, h_img: int, pose: CameraPose, intr: CameraIntrinsics
    ) -> tuple[PostDetection | None, str]:
        """A post candidate from a run of columns, or None and why ('wide' lets _ridge retry)."""
        cfg = self.config
        # Row and column counts as Python lists: a candidate is small, and after the render each
        # numpy call on it costs several microseconds, more than the arithmetic in Python.
        row_counts = cols.sum(axis=1).tolist()
        rows_any = [i for i, c in enumerate(row_counts) if c]
        height = len(rows_any)
        if height < cfg.min_height_px:
            return None, "short"
        bottom = y0 + rows_any[-1] + 1.0  # lower edge of the lowest pixel row
        top = y0 + float(rows_any[0])
        if bottom >= h_img - 1:
            return None, "base out of view"  # no range
        if x0 < cfg.border_px or x0 + cols.shape[1] > intr.width - cfg.border_px:
            return None, "cut by the border"  # its centre, so its bearing and width, are unknown
        widths = [row_counts[i] for i in rows_any]
        q = max(1, height // 4)
        width = float(sorted(widths)[height // 2])
        u = _column_centre(cols[rows_any[-q:]], x0)
        # The range checks reject most candidates, so they come before the taper's sorts; 'wide'
        # (which lets _ridge retry) is still returned only for a candidate that does not taper.
        base = ground_point(pose, intr, u, bottom)
        if base is None:
            return None, "above horizon"
        tx, ty, tz = pose.floats[1]
        rx, ry = base[0] - tx, base[1] - ty
        rn = math.hypot(rx, ry)
        if rn < 1e-6:
            return None, "degenerate"
        centre = (base[0] + 0.5 * cfg.post_diameter * rx / rn, base[1] + 0.5 * cfg.post_diameter * ry / rn)
        cam_range = math.sqrt(rn * rn + tz * tz)
        ratio = width / (intr.fx * cfg.post_diameter / cam_range)
        distance = math.hypot(centre[0], centre[1])
        if distance > cfg.max_range_m:
            return None, "far"
        if ratio < cfg.width_ratio_min:
            return None, "narrow"
        w_bottom = float(sorted(widths[-q:])[q // 2])
        w_top = float(sorted(widths[:q])[q // 2])
        if w_top < cfg.min_taper * w_bottom:
            return None, "taper"
        if ratio > cfg.width_ratio_max:
            return None, "wide"
        if self._drifts(cols, rows_any, q, x0, u, bottom, centre, width, pose, intr):
            return None, "not vertical"
        tip = project_point(pose, intr, centre[0], centre[1], cfg.post_height)
        top_exp = max(0.0, tip[1]) if tip is not None else 0.0
        expected_h = bottom - top_exp
        if expected_h <= 0 or (bottom - top) < cfg.min_height_fraction * expected_h:
            return None, "low"
        confidence = min(1.0, (bottom - top) / expected_h) * max(0.0, 1.0 - abs(math.log(max(ratio, 1e-3) / 0.8)))
        return PostDetection(
            u=u,
            v=bottom,
            width_px=width,
            position=centre,
            distance=distance,
            bearing=float(math.atan2(centre[1], centre[0])),
            label="unknown",
            confidence=float(max(0.05, confidence)),
        ), "post"

    def _drifts(
        self,
        cols: np.ndarray,
        rows_any: list[int],
        q: int,
        x0: int,
        u: float,
        bottom: float,
        centre: tuple[float, float],
        width: float,
        pose: CameraPose,
        intr: CameraIntrinsics,
    ) -> bool:
        """True when the candidate's top leans off the image of the vertical through its base."""
        cfg = self.config
        foot = project_point(pose, intr, centre[0], centre[1], 0.0)
        head = project_point(pose, intr, centre[0], centre[1], 0.3)
        if foot is None or head is None or abs(head[1] - foot[1]) < 1e-6:
            return False
        slope = (head[0] - foot[0]) / (head[1] - foot[1])  # du per dv along the vertical
        top_rows = cols[rows_any[:q]]
        if not top_rows.any():
            return False
        u_top = _column_centre(top_rows, x0)
        v_top = sum(rows_any[:q]) / q + 0.5
        v_low = sum(rows_any[-q:]) / q + 0.5
        expected = u + slope * (v_top - v_low)
        return abs(u_top - expected) > cfg.max_drift_px + cfg.max_drift_fraction * width

    def _ridge(
        self,
        cols: np.ndarray,
        value: np.ndarray,
        x0: int,
        y0: int,
        h_img: int,
        pose: CameraPose,
        intr: CameraIntrinsics,
    ) -> PostDetection | None:
        """A post merged with a bright net panel beside it: try the brightest post-wide window.

        The post is a lit cylinder, a ridge in brightness; the net panel is flat and duller.
        """
        rows_any = np.flatnonzero(cols.any(axis=1))
        if len(rows_any) < self.config.min_height_px:
            return None
        base = ground_point(pose, intr, x0 + cols.shape[1] / 2, y0 + float(rows_any[-1]) + 1.0)
        if base is None:
            return None
        w_exp = intr.fx * self.config.post_diameter / math.dist(base, pose.floats[1])
        win = int(max(2, round(0.7 * w_exp)))
        if win >= cols.shape[1]:
            return None
        profile = np.where(cols, value, 0).sum(axis=0) / np.maximum(cols.sum(axis=0), 1)
        scores = np.convolve(profile, np.ones(win) / win, mode="valid")
        k = int(np.argmax(scores))
        return self._candidate(cols[:, k : k + win], x0 + k, y0, h_img, pose, intr)

    def _label(self, posts: list[PostDetection]) -> GoalDetection:
        cfg = self.config
        best, best_err = None, cfg.pair_tolerance
        for i in range(len(posts)):
            for j in range(i + 1, len(posts)):
                sep = math.dist(posts[i].position, posts[j].position)
                err = abs(sep - cfg.goal_width) / cfg.goal_width
                if err < best_err:
                    best, best_err = (i, j), err
        if best is None:
            if not posts:
                return GoalDetection(posts=(), bearing=None)
            lead = max(posts, key=lambda p: p.confidence)
            return GoalDetection(posts=tuple(posts), bearing=lead.bearing)
        a, b = posts[best[0]], posts[best[1]]
        left, right = (a, b) if a.u < b.u else (b, a)
        left = _relabel(left, "left")
        right = _relabel(right, "right")
        others = [p for k, p in enumerate(posts) if k not in best]
        mid = ((left.position[0] + right.position[0]) / 2, (left.position[1] + right.position[1]) / 2)
        return GoalDetection(posts=(left, right, *others), bearing=math.atan2(mid[1], mid[0]), left=left, right=right)


def _relabel(p: PostDetection, label: str) -> PostDetection:
    from dataclasses import replace

    return replace(p, label=label)
