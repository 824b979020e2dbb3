"""A distance map of the field's line markings, for scoring line points against a pose.

Built once from `FieldLandmarks.line_segments()` and the centre circle: a grid (default 2 cm) whose
cell holds the distance to the nearest line centre, via OpenCV's distance transform. Looking up N
points for P particles is N*P array reads, no association needed.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from .field_model import FieldLandmarks


class LineMap:
    def __init__(self, landmarks: FieldLandmarks, resolution: float = 0.02, margin: float = 1.0):
        if resolution <= 0 or margin < 0:
            raise ValueError("line map resolution must be positive and margin non-negative")
        self.resolution = resolution
        self.x0 = -(landmarks.half_length + margin)
        self.y0 = -(landmarks.half_width + margin)
        nx = int(math.ceil(2 * (landmarks.half_length + margin) / resolution)) + 1
        ny = int(math.ceil(2 * (landmarks.half_width + margin) / resolution)) + 1
        img = np.full((ny, nx), 255, np.uint8)

        def cell(x: float, y: float) -> tuple[int, int]:
            return int(round((x - self.x0) / resolution)), int(round((y - self.y0) / resolution))

        for a, b in landmarks.line_segments():
            cv2.line(img, cell(*a), cell(*b), 0, 1)
        cx, cy = cell(0.0, 0.0)
        cv2.circle(img, (cx, cy), int(round(landmarks.centre_circle_radius / resolution)), 0, 1)
        self.distance = (cv2.distanceTransform(img, cv2.DIST_L2, 5) * resolution).astype(np.float32)
        self.shape = self.distance.shape

    def lookup(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Distance (m) from field points to the nearest line; points off the map get the border's."""
        i = np.clip(np.rint((x - self.x0) / self.resolution).astype(np.intp), 0, self.shape[1] - 1)
        j = np.clip(np.rint((y - self.y0) / self.resolution).astype(np.intp), 0, self.shape[0] - 1)
        return self.distance[j, i]
