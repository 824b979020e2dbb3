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


def pixel_rays(intr: CameraIntrinsics, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unnormalised ray directions (N, 3) in the camera frame for pixel coordinates u, v."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    return np.stack([np.ones_like(u), -(u - intr.cx) / intr.fx, -(v - intr.cy) / intr.fy], axis=-1)


def rays_to_robot(pose: CameraPose, rays_cam: np.ndarray) -> np.ndarray:
    return rays_cam @ pose.rotation.T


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

    The same arithmetic as `intersect_plane(pose, rays_to_robot(pose, pixel_rays(...)))` in half
    the array operations: the ray of pixel (u, v) in the robot frame is R[:, 0] + a R[:, 1] + b R[:, 2]
    with a, b its camera-frame slopes (the line detector calls this for every frame)."""
    a = (intr.cx - np.atleast_1d(np.asarray(u, dtype=float))) / intr.fx
    b = (intr.cy - np.atleast_1d(np.asarray(v, dtype=float))) / intr.fy
    r, t = pose.rotation, pose.translation
    rays = r[:, 0] + a[:, None] * r[:, 1] + b[:, None] * r[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (plane_z - t[2]) / rays[:, 2]
    pts = t + s[:, None] * rays
    pts[~(s > 0)] = np.nan
    return pts


def ground_point(pose: CameraPose, intr: CameraIntrinsics, u: float, v: float,
                 plane_z: float = 0.0) -> tuple[float, float, float] | None:
    """`pixel_to_ground` for one pixel in plain floats (a detector calls it per blob, where numpy's
    per-call overhead is most of the cost); None at or above the horizon of the plane."""
    r, t = pose.floats
    a, b = -(u - intr.cx) / intr.fx, -(v - intr.cy) / intr.fy
    dz = r[2][0] + r[2][1] * a + r[2][2] * b
    if dz == 0.0:
        return None
    s = (plane_z - t[2]) / dz
    if not s > 0:
        return None
    return (t[0] + s * (r[0][0] + r[0][1] * a + r[0][2] * b),
            t[1] + s * (r[1][0] + r[1][1] * a + r[1][2] * b), plane_z)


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


def project_point(pose: CameraPose, intr: CameraIntrinsics, x: float, y: float,
                  z: float) -> tuple[float, float] | None:
    """`project_points` for one point in plain floats; None behind the camera."""
    r, t = pose.floats
    dx, dy, dz = x - t[0], y - t[1], z - t[2]
    depth = dx * r[0][0] + dy * r[1][0] + dz * r[2][0]
    if depth <= 1e-6:
        return None
    return (intr.cx - intr.fx * (dx * r[0][1] + dy * r[1][1] + dz * r[2][1]) / depth,
            intr.cy - intr.fy * (dx * r[0][2] + dy * r[1][2] + dz * r[2][2]) / depth)


@functools.lru_cache(maxsize=8)
def _rim(samples: int) -> tuple[tuple[float, float], ...]:
    """(cos, sin) of `samples` angles around a circle (fixed per call site: cached)."""
    a = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    return tuple(zip(np.cos(a).tolist(), np.sin(a).tolist()))


def sphere_from_circle(pose: CameraPose, intr: CameraIntrinsics, u: float, v: float, r_px: float,
                       radius: float, samples: int = 16) -> tuple[np.ndarray, np.ndarray, float]:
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
    r, t = pose.floats
    bx = r[0][0] * ax + r[0][1] * ay + r[0][2] * az
    by = r[1][0] * ax + r[1][1] * ay + r[1][2] * az
    bz = r[2][0] * ax + r[2][1] * ay + r[2][2] * az
    # Where the axis meets z = radius (as intersect_plane, in floats); NaN at or above its horizon.
    s = (radius - t[2]) / bz if bz != 0.0 else math.nan
    on_plane = (t[0] + s * bx, t[1] + s * by, t[2] + s * bz) if s > 0 else (math.nan,) * 3
    return np.array(on_plane), np.array((t[0] + dist * bx, t[1] + dist * by, t[2] + dist * bz)), dist
