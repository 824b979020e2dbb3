"""The broadcast view for the match video: the field from the side, with score, clock and labels."""

from __future__ import annotations

import math

import cv2
import mujoco
import numpy as np

from perception.rendering import make_renderer, render_camera

TEAM_BGR_TEXT = {"home": (255, 120, 40), "away": (230, 60, 210)}  # RGB order for the RGB frame


def project(model: mujoco.MjModel, data: mujoco.MjData, camera: int, point: np.ndarray,
            width: int, height: int) -> tuple[int, int] | None:
    """Pixel of a world point in a MuJoCo camera's image, or None if it is behind the camera."""
    rel = data.cam_xmat[camera].reshape(3, 3).T @ (np.asarray(point) - data.cam_xpos[camera])
    if rel[2] >= -1e-6:
        return None
    f = (height / 2) / math.tan(math.radians(model.cam_fovy[camera]) / 2)
    return int(width / 2 + f * rel[0] / -rel[2]), int(height / 2 - f * rel[1] / -rel[2])


class BroadcastView:
    def __init__(self, model: mujoco.MjModel, width: int = 960, height: int = 540, camera: str = "broadcast"):
        self.model = model
        self.width, self.height = width, height
        self.camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.camera < 0:
            raise ValueError(f"the world has no camera named {camera!r}")
        self.renderer = make_renderer(model, width, height)

    def frame(self, data: mujoco.MjData, header: str, labels: dict[str, str]) -> np.ndarray:
        """An RGB frame with `header` (score, clock, phase) on top and a label over each robot."""
        image = np.ascontiguousarray(render_camera(self.renderer, data, self.camera))
        cv2.rectangle(image, (0, 0), (self.width, 34), (20, 20, 20), thickness=-1)
        cv2.putText(image, header, (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2, cv2.LINE_AA)
        for robot, text in labels.items():
            body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"{robot}/trunk")
            if body < 0:
                continue
            pixel = project(self.model, data, self.camera, data.xpos[body] + [0, 0, 0.35],
                            self.width, self.height)
            if pixel is None:
                continue
            color = TEAM_BGR_TEXT.get(robot.split("_")[0], (255, 255, 255))
            u, v = pixel
            for line_no, line in enumerate(text.split("\n")):
                cv2.putText(image, line, (u - 40, v - 14 * (len(text.split("\n")) - 1 - line_no)),
                            cv2.FONT_HERSHEY_SIMPLEX, 0.38, color, 1, cv2.LINE_AA)
        return image

    def close(self) -> None:
        self.renderer.close()
