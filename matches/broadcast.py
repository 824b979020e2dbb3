"""The broadcast view for the match video: the field from the side, with score, clock and labels."""

from __future__ import annotations

import math

import cv2
import mujoco
import numpy as np


TEAM_BGR_TEXT = {"home": (255, 120, 40), "away": (230, 60, 210)}  # RGB order for the RGB frame


def project(model: mujoco.MjModel, data: mujoco.MjData, camera: int, point: np.ndarray,
            width: int, height: int) -> tuple[int, int] | None:
    """Pixel of a world point in a MuJoCo camera's image, or None if it is behind the camera."""
    rel = data.cam_xmat[camera].reshape(3, 3).T @ (np.asarray(point) - data.cam_xpos[camera])
    if rel[2] >= -1e-6:
        return None
    f = (height / 2) / math.tan(math.radians(model.cam_fovy[camera]) / 2)
    return int(width / 2 + f * rel[0] / -rel[2]), int(height / 2 - f * rel[1] / -rel[2])


class PendingFrame:
    """A broadcast frame whose image is being rendered; `BroadcastView.finish` completes it."""

    __slots__ = ("ticket", "header", "labels")

    def __init__(self, ticket, header: str, labels: list[tuple[str, tuple[int, int], str]]):
        self.ticket, self.header, self.labels = ticket, header, labels


class BroadcastView:
    """The broadcast camera with score, clock and labels drawn over it.

    Renders through a perception.camera_rig.CameraRig: no multisampling and 16/10 tessellation
    (on llvmpipe a 960x540 frame costs ~12 ms instead of ~40 ms with the model's 4x MSAA and
    28/16), culled to the camera's view; `threaded` renders on the rig's own thread.
    """

    def __init__(self, model: mujoco.MjModel, width: int = 960, height: int = 540, camera: str = "broadcast",
                 threaded: bool = False):
        from perception.camera import CameraConfig
        from perception.camera_rig import CameraRig

        self.model = model
        self.width, self.height = width, height
        self.camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.camera < 0:
            raise ValueError(f"the world has no camera named {camera!r}")
        self.rig = CameraRig(model, CameraConfig(width=width, height=height, msaa_samples=0, slices=16, stacks=10),
                             threaded=threaded, max_in_flight=4)
        self._trunks: dict[str, int] = {}

    def request(self, data: mujoco.MjData, header: str, labels: dict[str, str]) -> PendingFrame:
        """Starts a frame of `data` now (everything read from `data` is read here)."""
        placed = []
        for robot, text in labels.items():
            body = self._trunks.get(robot)
            if body is None:
                body = self._trunks[robot] = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"{robot}/trunk")
            if body < 0:
                continue
            pixel = project(self.model, data, self.camera, data.xpos[body] + [0, 0, 0.35],
                            self.width, self.height)
            if pixel is not None:
                placed.append((robot, pixel, text))
        return PendingFrame(self.rig.request(data, self.camera), header, placed)

    def finish(self, pending: PendingFrame) -> np.ndarray:
        """The RGB frame with the header on top and a label over each robot."""
        image = pending.ticket.result()
        cv2.rectangle(image, (0, 0), (self.width, 34), (20, 20, 20), thickness=-1)
        cv2.putText(image, pending.header, (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (255, 255, 255), 2,
                    cv2.LINE_AA)
        for robot, (u, v), text in pending.labels:
            color = TEAM_BGR_TEXT.get(robot.split("_")[0], (255, 255, 255))
            lines = text.split("\n")
            for line_no, line in enumerate(lines):
                cv2.putText(image, line, (u - 40, v - 14 * (len(lines) - 1 - line_no)),
                            cv2.FONT_HERSHEY_SIMPLEX, 0.38, color, 1, cv2.LINE_AA)
        return image

    def frame(self, data: mujoco.MjData, header: str, labels: dict[str, str]) -> np.ndarray:
        """An RGB frame with `header` (score, clock, phase) on top and a label over each robot."""
        return self.finish(self.request(data, header, labels))

    def close(self) -> None:
        self.rig.close()


class BackgroundVideo:
    """Broadcast frames rendered, labelled and H.264-encoded off the match thread.

    `submit` reads `data` at once (scene and label positions); rendering (GIL released in MuJoCo),
    drawing the labels and encoding (GIL released in OpenCV and libx264) run on a worker thread,
    in order. An error on the worker is raised by the next `submit` or by `close`.
    """

    def __init__(self, view: BroadcastView, writer, queue_size: int = 3):
        import queue
        import threading

        self.view, self.writer = view, writer
        self._queue: "queue.Queue[PendingFrame | None]" = queue.Queue(maxsize=queue_size)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, daemon=True, name="broadcast-video")
        self._thread.start()

    def _run(self) -> None:
        while True:
            pending = self._queue.get()
            if pending is None:
                return
            try:
                if self._error is None:
                    self.writer.write(self.view.finish(pending))
            except BaseException as exc:  # re-raised on the match thread
                self._error = exc

    def submit(self, data: mujoco.MjData, header: str, labels: dict[str, str]) -> None:
        if self._error is not None:
            raise RuntimeError("the broadcast video failed") from self._error
        self._queue.put(self.view.request(data, header, labels))

    def close(self) -> None:
        """Writes every submitted frame, then closes the view and the video file."""
        if self._thread is not None:
            self._queue.put(None)
            self._thread.join()
            self._thread = None
        try:
            self.view.close()
        finally:
            self.writer.close()
        if self._error is not None:
            raise RuntimeError("the broadcast video failed") from self._error
