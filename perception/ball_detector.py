"""Finds the orange ball in an RGB image: colour first, then shape, then size against distance.

Colour: an orange hue band with a low value floor, so the shaded half of the ball (and its
specular highlight, filled as a hole of the outer contour) stays in the blob. Shape: a full ball is
a filled disc; a ball cut by a robot, a post or the image border is an arc plus a chord, so the
circle is fitted to the arc only (a deterministic RANSAC over contour points that do not lie on the
image border). Size: with the camera pose, the circle's centre gives a distance and hence the radius
the ball must have there; blobs far off that size (or above the horizon, or beyond the field) are
rejected, which keeps field lines, posts, robots and the far side out.
"""

from __future__ import annotations

from collections.abc import Sequence

import functools
import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from robot_models.pitch import BallSpec

from .camera import CameraIntrinsics
from .kinematics import CameraPose
from .projection import sphere_from_circle


@dataclass(frozen=True)
class BallDetectorConfig:
    """Thresholds in OpenCV HSV units (H 0-180, S and V 0-255) and pixels."""

    hue_low: int = 4
    hue_high: int = 24
    saturation_min: int = 120
    value_min: int = 30
    min_area_px: int = 5
    min_fill: float = 0.30  # blob area / fitted circle area (a half ball is 0.5)
    size_ratio_min: float = 0.55  # fitted radius / radius expected at the projected distance
    size_ratio_max: float = 1.7
    max_range_m: float = 11.0
    min_confidence: float = 0.2
    #: The ball it looks for (robot_models.pitch; RobotPerception passes the match's).
    ball: BallSpec = field(default_factory=BallSpec)

    @property
    def ball_radius(self) -> float:
        return self.ball.radius

    def __post_init__(self) -> None:
        if not 0 <= self.hue_low < self.hue_high <= 180:
            raise ValueError(f"ball hue band must satisfy 0 <= low < high <= 180, got {self.hue_low}..{self.hue_high}")
        if self.min_area_px < 1 or not 0 < self.min_fill <= 1 or self.ball_radius <= 0:
            raise ValueError("ball detector needs min_area_px >= 1, 0 < min_fill <= 1 and a positive ball radius")


@dataclass(frozen=True)
class BallDetection:
    """One ball candidate: its image circle, where it is, and how much we believe it."""

    u: float
    v: float
    radius_px: float
    confidence: float
    fill: float  # blob area over circle area: ~1 for a fully seen ball
    position: tuple[float, float, float] | None = None  # ball centre in the robot frame (m)
    distance: float | None = None  # ground distance from the robot origin (m)


def orange_mask(hsv: np.ndarray, cfg: BallDetectorConfig, planes: Sequence[np.ndarray] | None = None) -> np.ndarray:
    """Ball-coloured pixels. `planes`: this frame's H, S, V channels (`cv2.split(hsv)`) if a caller
    already has them; single-channel tests on them cost half of a three-channel inRange."""
    if planes is None:
        return cv2.inRange(hsv, (cfg.hue_low, cfg.saturation_min, cfg.value_min), (cfg.hue_high, 255, 255))
    hue, sat, value = planes
    mask = cv2.inRange(hue, cfg.hue_low, cfg.hue_high)
    cv2.bitwise_and(mask, cv2.threshold(sat, cfg.saturation_min - 1, 255, cv2.THRESH_BINARY)[1], dst=mask)
    cv2.bitwise_and(mask, cv2.threshold(value, cfg.value_min - 1, 255, cv2.THRESH_BINARY)[1], dst=mask)
    return mask


def _circles_3pts(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Circles through point triples given as complex numbers x + iy (arrays of shape (T,)):
    (centres, radii), radius NaN where the three points are collinear. In complex arithmetic the
    circumcentre relative to `a` is (|B|^2 C - |C|^2 B) / (conj(B) C - B conj(C)) with B = b - a,
    C = c - a: a third of the array operations of the coordinate formula."""
    ab, ac = b - a, c - a
    cross = (ab.conjugate() * ac).imag  # twice the signed triangle area
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = (ab.real * ab.real + ab.imag * ab.imag) * ac - (ac.real * ac.real + ac.imag * ac.imag) * ab
        rel /= 2j * cross
    r = np.abs(rel)
    r[np.abs(cross) < 5e-10] = np.nan
    return a + rel, r


def _fit_circle_lsq(pts: np.ndarray) -> tuple[float, float, float]:
    """Algebraic (Kasa) least-squares circle, solved in centred coordinates: the 2x2 normal
    equations in closed form (the same circle as a general least-squares solver, ~10x cheaper)."""
    mean = pts.mean(axis=0)
    d = pts - mean
    x, y = d[:, 0], d[:, 1]
    sxx, syy, sxy = float(x @ x), float(y @ y), float(x @ y)
    zz = x * x + y * y
    bx, by = 0.5 * float(x @ zz), 0.5 * float(y @ zz)
    det = sxx * syy - sxy * sxy
    if abs(det) <= 1e-12 * sxx * syy:  # (nearly) collinear: the general solver's minimum-norm answer
        a = np.column_stack([2 * pts[:, 0], 2 * pts[:, 1], np.ones(len(pts))])
        (cx, cy, c), *_ = np.linalg.lstsq(a, (pts**2).sum(axis=1), rcond=None)
        return float(cx), float(cy), float(math.sqrt(max(c + cx * cx + cy * cy, 1e-9)))
    ax, ay = (bx * syy - by * sxy) / det, (by * sxx - bx * sxy) / det
    r2 = ax * ax + ay * ay + float(zz.mean())
    return float(mean[0] + ax), float(mean[1] + ay), float(math.sqrt(max(r2, 1e-9)))


@functools.lru_cache(maxsize=1024)
def _triples(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Deterministic hypotheses for an n-point contour: index triples spaced a third, a quarter
    and a sixth of the contour apart (cached: they depend on n only)."""
    idx = []
    for step in {n // 3, n // 4, n // 6} - {0}:
        for start in range(0, n, max(1, n // 8)):
            idx.append((start, (start + step) % n, (start + 2 * step) % n))
    cols = np.array(idx).T.copy()
    cols.flags.writeable = False
    return cols[0], cols[1], cols[2]


def fit_arc(
    points: np.ndarray, r_max: float, tol: float = 1.0, rel_tol: float = 0.05
) -> tuple[float, float, float, float] | None:
    """Circle through the arc part of a contour: (cx, cy, r, arc fraction supported by inliers)."""
    n = len(points)
    if n < 6:
        return None
    i0, i1, i2 = _triples(n)
    z = np.ascontiguousarray(points, dtype=float).view(complex).ravel()  # x + iy, no copy
    centres, r = _circles_3pts(z[i0], z[i1], z[i2])
    ok = (r <= r_max) & (r >= 1.0)  # NaN compares False
    if not ok.any():
        return None
    centres, r = centres[ok], r[ok]
    dist = np.abs(z[None, :] - centres[:, None])
    # Off-axis a sphere images as an ellipse: the tolerance grows with the radius.
    inliers = np.abs(dist - r[:, None]) < np.maximum(tol, rel_tol * r)[:, None]
    counts = np.count_nonzero(inliers, axis=1)
    best = int(np.argmax(counts))
    if counts[best] < 5:
        return None
    best_in = inliers[best]
    cx, cy, radius = _fit_circle_lsq(points[best_in])
    ang = np.arctan2(points[best_in, 1] - cy, points[best_in, 0] - cx)
    bins = ((ang + math.pi) / (2 * math.pi) * 24).astype(int) % 24
    return cx, cy, radius, np.count_nonzero(np.bincount(bins, minlength=24)) / 24.0


class BallDetector:
    """Colour + shape + size ball detector; `detect` returns candidates, best first."""

    def __init__(self, config: BallDetectorConfig = BallDetectorConfig()):
        self.config = config

    def detect(
        self,
        image_rgb: np.ndarray,
        pose: CameraPose | None = None,
        intrinsics: CameraIntrinsics | None = None,
        hsv: np.ndarray | None = None,
        mask: np.ndarray | None = None,
    ) -> list[BallDetection]:
        """`mask`: this frame's `orange_mask` if a caller already made it."""
        cfg = self.config
        if mask is None:
            if hsv is None:
                hsv = cv2.cvtColor(image_rgb, cv2.COLOR_RGB2HSV)
            mask = orange_mask(hsv, cfg)
        h, w = mask.shape
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        out: list[BallDetection] = []
        for contour in contours:
            area = cv2.contourArea(contour) + 0.5 * len(contour)  # pixel area, boundary included
            if area < cfg.min_area_px:
                continue
            x, y, bw, bh = cv2.boundingRect(contour)
            touches_border = x <= 0 or y <= 0 or x + bw >= w or y + bh >= h
            det = self._candidate(contour.reshape(-1, 2).astype(float), area, w, h, pose, intrinsics, touches_border)
            if det is not None and det.confidence >= cfg.min_confidence:
                out.append(det)
        out.sort(key=lambda d: -d.confidence)
        return out

    def _candidate(
        self, pts: np.ndarray, area: float, w: int, h: int, pose, intr, touches_border: bool = True
    ) -> BallDetection | None:
        """`touches_border`: whether the blob's bounding box reaches the image border (False
        spares the per-point border test)."""
        cfg = self.config
        (ex, ey), er = cv2.minEnclosingCircle(pts.astype(np.float32))
        er += 0.5
        fill_enc = area / (math.pi * er * er)
        on_border = None
        if touches_border:
            on_border = (pts[:, 0] <= 0) | (pts[:, 1] <= 0) | (pts[:, 0] >= w - 1) | (pts[:, 1] >= h - 1)
            if not on_border.any():
                on_border = None
        arc = 1.0
        if fill_enc >= 0.8 and on_border is None:
            m = cv2.moments(pts.astype(np.float32))
            cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
            r = math.sqrt(area / math.pi)
        else:
            free = pts if on_border is None else pts[~on_border]
            fit = fit_arc(free, r_max=max(3.0 * er, 4.0)) if len(free) >= 6 else None
            if fit is None:
                if fill_enc < 0.6:
                    return None
                cx, cy, r, arc = ex, ey, er, 0.5
            else:
                cx, cy, r, arc = fit
                r += 0.5
                # The blob must lie inside its circle; a chord-plus-arc blob does, a bar does not.
                if np.mean(np.hypot(pts[:, 0] - cx, pts[:, 1] - cy) <= 1.1 * r + 1.5) < 0.9:
                    return None
        fill = area / (math.pi * r * r)
        if fill < cfg.min_fill or fill > 1.4:
            return None
        u, v = cx + 0.5, cy + 0.5  # contour coordinates are pixel indices; pixel i spans [i, i+1)
        confidence = min(1.0, fill) * (0.5 + 0.5 * arc)
        position = distance = None
        if pose is not None and intr is not None:
            on_plane, _, cam_dist = sphere_from_circle(pose, intr, u, v, r, cfg.ball_radius)
            px, py, pz = on_plane.tolist()
            if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
                return None  # above the horizon: not a ball on the ground
            ray_dist = math.dist((px, py, pz), pose.floats[1])
            expected_r = intr.fy * math.asin(min(1.0, cfg.ball_radius / max(ray_dist, cfg.ball_radius)))
            ratio = r / expected_r
            distance = math.hypot(px, py)
            if distance > cfg.max_range_m:
                return None
            # A partly hidden ball's fitted radius is less certain: allow more slack below.
            lo = cfg.size_ratio_min * (0.8 if arc < 0.6 else 1.0)
            if not lo <= ratio <= cfg.size_ratio_max:
                return None
            confidence *= max(0.0, 1.0 - abs(math.log(ratio)) / math.log(cfg.size_ratio_max) * 0.5)
            position = (px, py, pz)
        return BallDetection(
            u=u, v=v, radius_px=r, confidence=float(confidence), fill=float(fill), position=position, distance=distance
        )
