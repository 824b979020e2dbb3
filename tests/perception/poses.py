"""Camera poses for the geometry tests, from yaw, pitch and roll (z-y-x, the head's own order)."""

import math

import numpy as np

from perception.kinematics import CameraPose


def rotation_zyx(yaw: float, pitch: float, roll: float) -> np.ndarray:
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    return (
        np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    )


def camera_pose(yaw: float, pitch: float, roll: float, translation) -> CameraPose:
    return CameraPose(rotation=rotation_zyx(yaw, pitch, roll), translation=np.asarray(translation, dtype=float))
