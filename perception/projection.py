"""Pixels to robot-relative ground positions and back, through the intrinsics and the camera pose.

The camera pose is the one the robot computes itself (kinematics.HeadKinematics). Camera frame: x
along the optical axis, y left, z up; image u to the right, v down, pixel i centred at i + 0.5.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .camera import CameraIntrinsics
from .kinematics import CameraPose


def intersect_plane(pose: CameraPose, rays_robot: np.ndarray, plane_z: float = 0.0) -> np.ndarray:
    """Points (N, 3) where robot-frame rays from the camera meet z = plane_z; NaN where they do not
    (the ray points at or above the horizon of that plane)."""
    rays_robot = np.atleast_2d(rays_robot)
    dz = rays_robot[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (plane_z - pose.translation[2]) / dz
    pts = pose.translation + s[:, None] * rays_robot
    pts[~(s > 0)] = np.nan
    return pts


def pixel_to_ground(pose: CameraPose, intr: CameraIntrinsics, u, v, plane_z: float = 0.0) -> np.ndarray:
    """Robot-frame points (N, 3) on the plane z = plane_z seen at pixels (u, v); NaN above the horizon.

    The ray of pixel (u, v) in the robot frame is R[:, 0] + a R[:, 1] + b R[:, 2], with a, b its
    camera-frame slopes: a few array operations (the line detector calls this for every frame)."""
    a = (intr.cx - np.atleast_1d(np.asarray(u, dtype=float))) / intr.fx
    b = (intr.cy - np.atleast_1d(np.asarray(v, dtype=float))) / intr.fy
    r = pose.rotation
    return intersect_plane(pose, r[:, 0] + a[:, None] * r[:, 1] + b[:, None] * r[:, 2], plane_z)


def _ray_to_plane(
    pose: CameraPose, x: float, y: float, z: float, plane_z: float
) -> tuple[tuple[float, float, float], float | None]:
    """A camera-frame direction (x, y, z) in the robot frame, in plain floats, and the scale s > 0
    at which it reaches the plane z = plane_z from the camera (None: at or above that plane's
    horizon). The one-ray form of `intersect_plane`."""
    r, t = pose.floats
    bx = r[0][0] * x + r[0][1] * y + r[0][2] * z
    by = r[1][0] * x + r[1][1] * y + r[1][2] * z
    bz = r[2][0] * x + r[2][1] * y + r[2][2] * z
    s = (plane_z - t[2]) / bz if bz != 0.0 else math.nan
    return (bx, by, bz), (s if s > 0 else None)


def ground_point(
    pose: CameraPose, intr: CameraIntrinsics, u: float, v: float, plane_z: float = 0.0
) -> tuple[float, float, float] | None:
    """`pixel_to_ground` for one pixel in plain floats (a detector calls it per blob, where numpy's
    per-call overhead is most of the cost); None at or above the horizon of the plane."""
    (bx, by, _), s = _ray_to_plane(pose, 1.0, -(u - intr.cx) / intr.fx, -(v - intr.cy) / intr.fy, plane_z)
    if s is None:
        return None
    t = pose.floats[1]
    return (t[0] + s * bx, t[1] + s * by, plane_z)


def project_points(pose: CameraPose, intr: CameraIntrinsics, points_robot: np.ndarray) -> np.ndarray:
    """Pixel coordinates (N, 2) of robot-frame points; NaN for points behind the camera."""
    p = np.atleast_2d(np.asarray(points_robot, dtype=float))
    cam = (p - pose.translation) @ pose.rotation
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intr.cx - intr.fx * cam[:, 1] / cam[:, 0]
        v = intr.cy - intr.fy * cam[:, 2] / cam[:, 0]
    out = np.stack([u, v], axis=-1)
    out[cam[:, 0] <= 1e-6] = np.nan
    return out


def project_point(pose: CameraPose, intr: CameraIntrinsics, x: float, y: float, z: float) -> tuple[float, float] | None:
    """`project_points` for one point in plain floats; None behind the camera."""
    r, t = pose.floats
    dx, dy, dz = x - t[0], y - t[1], z - t[2]
    depth = dx * r[0][0] + dy * r[1][0] + dz * r[2][0]
    if depth <= 1e-6:
        return None
    return (
        intr.cx - intr.fx * (dx * r[0][1] + dy * r[1][1] + dz * r[2][1]) / depth,
        intr.cy - intr.fy * (dx * r[0][2] + dy * r[1][2] + dz * r[2][2]) / depth,
    )


@functools.lru_cache(maxsize=8)
def _rim(samples: int) -> tuple[tuple[float, float], ...]:
    """(cos, sin) of `samples` angles around a circle (fixed per call site: cached)."""
    a = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    return tuple(zip(np.cos(a).tolist(), np.sin(a).tolist()))


def sphere_from_circle(
    pose: CameraPose, intr: CameraIntrinsics, u: float, v: float, r_px: float, radius: float, samples: int = 16
) -> tuple[np.ndarray, np.ndarray, float]:
    """The ball centre from its image circle.

    The rays through the circle's rim are tangent to the sphere; their mean is the cone axis (the
    direction of the centre, which differs from the ray through the circle centre off-axis), and
    their half-angle gives the distance R / sin(alpha). Returns (centre on the plane z = radius along
    the axis, centre from the apparent size, camera-to-centre distance from the size).
    Plain floats over the 16 rim rays: a detector calls it per ball candidate, where numpy's per-call
    overhead was most of the cost.
    """
    rays = []
    for c, s in _rim(samples):
        y, z = -(u + r_px * c - intr.cx) / intr.fx, -(v + r_px * s - intr.cy) / intr.fy
        n = math.sqrt(1.0 + y * y + z * z)
        rays.append((1.0 / n, y / n, z / n))
    ax, ay, az = (math.fsum(col) / samples for col in zip(*rays))
    n = math.sqrt(ax * ax + ay * ay + az * az)
    ax, ay, az = ax / n, ay / n, az / n
    alpha = math.fsum(math.acos(min(1.0, max(-1.0, x * ax + y * ay + z * az))) for x, y, z in rays) / samples
    dist = radius / max(math.sin(alpha), 1e-6)
    (bx, by, bz), along = _ray_to_plane(pose, ax, ay, az, radius)
    t = pose.floats[1]
    # Where the axis meets z = radius; NaN at or above its horizon.
    on_plane = (t[0] + along * bx, t[1] + along * by, t[2] + along * bz) if along is not None else (math.nan,) * 3
    return np.array(on_plane), np.array((t[0] + dist * bx, t[1] + dist * by, t[2] + dist * bz)), dist
