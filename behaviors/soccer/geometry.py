"""Plane geometry between the field frame and a robot frame (pure functions, no state)."""

from __future__ import annotations

import math

Vec2 = tuple[float, float]


def wrap(angle: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def field_to_robot(pose_field: tuple[float, float, float], p_field: Vec2) -> Vec2:
    """A field-frame point seen from a robot at ``pose_field`` = (x, y, yaw)."""
    x, y, yaw = pose_field
    dx, dy = p_field[0] - x, p_field[1] - y
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * dx + s * dy, -s * dx + c * dy)


def robot_to_field(pose_field: tuple[float, float, float], p_robot: Vec2) -> Vec2:
    """A robot-frame point in the field frame."""
    x, y, yaw = pose_field
    c, s = math.cos(yaw), math.sin(yaw)
    return (x + c * p_robot[0] - s * p_robot[1], y + s * p_robot[0] + c * p_robot[1])


def bearing(p: Vec2) -> float:
    return math.atan2(p[1], p[0])


def norm(p: Vec2) -> float:
    return math.hypot(p[0], p[1])


def closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2:
    """The point of the segment a-b nearest to ``p`` (``a`` itself for a segment of no length)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    L2 = dx * dx + dy * dy
    u = 0.0 if L2 < 1e-12 else clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2, 0.0, 1.0)
    return (a[0] + u * dx, a[1] + u * dy)


def distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> float:
    c = closest_on_segment(p, a, b)
    return math.hypot(p[0] - c[0], p[1] - c[1])
