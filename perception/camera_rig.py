"""All head cameras of a match through one GL context, rendered on a background thread.

Rendering on llvmpipe is the platform's largest cost and is paid per vertex and per draw, not
per pixel, so the rig:

- keeps ONE offscreen GL context for every head camera of a match (six contexts cost ~20 % more
  per frame: context switches and six copies of the model's GL assets);
- draws only what can be in the camera's view: geoms and sites whose bounding sphere lies wholly
  outside the view frustum are left out of the scene (frustum culling; the image is
  pixel-identical, because a geom outside the frustum puts no pixel on the image: shadows and
  reflections are off);
- renders on its own thread: MuJoCo releases the GIL in mjr_render and mjr_readPixels, so the
  frames of one control tick are rasterised on the second core while the match thread runs the
  robots' detection, behaviors and gait. The scene is built on the match thread (mjv_updateScene
  reads MjData), so the render thread never touches MjData or MjModel.

    rig = CameraRig(model, CameraConfig())
    ticket = rig.request(data, cam_id)     # at the start of a control tick
    image = ticket.result()                # when that robot's perception needs it
    image = rig.render(data, cam_id)       # request + wait
"""

from __future__ import annotations

import math
import queue
import threading
from typing import Any

import mujoco
import numpy as np

from .camera import CameraConfig
from .rendering import CHEAP_FLAGS_OFF

#: The geom/site group that culled elements are moved to while the scene is built (hidden).
_HIDDEN_GROUP = 5


class RenderTicket:
    """One requested frame: its image once the render thread has drawn it."""

    __slots__ = ("sim_time", "_done", "_image", "_error", "_scene", "_rig")

    def __init__(self, rig: CameraRig, scene: mujoco.MjvScene, sim_time: float):
        self._rig, self._scene, self.sim_time = rig, scene, sim_time
        self._done = threading.Event()
        self._image: np.ndarray | None = None
        self._error: BaseException | None = None

    def result(self) -> np.ndarray:
        """The RGB uint8 image (H, W, 3), waiting for the render thread if needed."""
        self._done.wait()
        if self._error is not None:
            raise RuntimeError("head-camera render failed") from self._error
        assert self._image is not None  # set before _done, unless the render failed
        return self._image


class CameraRig:
    """Renders head-camera frames of one model, all at one resolution, through one GL context."""

    def __init__(
        self,
        model: mujoco.MjModel,
        config: CameraConfig = CameraConfig(),
        *,
        threaded: bool = True,
        cull: bool = True,
        max_in_flight: int = 8,
    ):
        if config.width > model.vis.global_.offwidth or config.height > model.vis.global_.offheight:
            raise ValueError(
                f"image {config.width}x{config.height} exceeds the model's offscreen buffer "
                f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; raise visual/global offwidth"
            )
        self.model = model
        self.config = config
        self.cull = cull
        self.threaded = threaded
        self.frames = 0
        self.drawn_geoms = 0  # scene geoms drawn, summed over frames (culling's effect)
        self._rect = mujoco.MjrRect(0, 0, config.width, config.height)
        self._option = mujoco.MjvOption()
        self._option.geomgroup[_HIDDEN_GROUP] = 0
        self._option.sitegroup[_HIDDEN_GROUP] = 0
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._geom_group = model.geom_group.copy()
        self._site_group = model.site_group.copy()
        self._geom_radius = model.geom_rbound.copy()
        self._geom_always = self._geom_radius <= 0  # planes: unbounded
        self._site_radius = np.linalg.norm(model.site_size, axis=1)
        self._scenes: queue.SimpleQueue[mujoco.MjvScene] = queue.SimpleQueue()
        for _ in range(max_in_flight):
            self._scenes.put(self._new_scene())
        self._jobs: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._gl: Any = None
        self._context: mujoco.MjrContext | None = None
        self._thread: threading.Thread | None = None
        if threaded:
            started = threading.Event()
            failure: list[BaseException] = []
            self._thread = threading.Thread(
                target=self._run, args=(started, failure), daemon=True, name="head-camera-render"
            )
            self._thread.start()
            started.wait()
            if failure:
                raise failure[0]
        else:
            self._open_gl()

    # ---- GL (only ever on one thread) -------------------------------------------------------------

    def _open_gl(self) -> None:
        c, quality = self.config, self.model.vis.quality
        self._gl = mujoco.GLContext(c.width, c.height)
        self._gl.make_current()
        saved = (quality.offsamples, quality.numslices, quality.numstacks)
        quality.offsamples, quality.numslices, quality.numstacks = c.msaa_samples, c.slices, c.stacks
        try:
            self._context = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_150)
        finally:
            quality.offsamples, quality.numslices, quality.numstacks = saved
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)

    def _close_gl(self) -> None:
        if self._context is not None:
            self._context.free()
            self._context = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None

    def _draw(self, ticket: RenderTicket) -> None:
        try:
            buffer = np.empty((self.config.height, self.config.width, 3), dtype=np.uint8)
            mujoco.mjr_render(self._rect, ticket._scene, self._context)
            mujoco.mjr_readPixels(buffer, None, self._rect, self._context)
            ticket._image = np.ascontiguousarray(buffer[::-1])  # GL's rows run bottom-up
        except BaseException as exc:  # handed to whoever waits on the ticket
            ticket._error = exc
        finally:
            self._scenes.put(ticket._scene)
            ticket._scene = None
            ticket._done.set()

    def _run(self, started: threading.Event, failure: list) -> None:
        try:
            self._open_gl()
        except BaseException as exc:
            failure.append(exc)
            started.set()
            return
        started.set()
        try:
            while True:
                ticket = self._jobs.get()
                if ticket is None:
                    break
                self._draw(ticket)
        finally:
            self._close_gl()

    # ---- the match thread -------------------------------------------------------------------------

    def _new_scene(self) -> mujoco.MjvScene:
        scene = mujoco.MjvScene(self.model, maxgeom=max(1000, 2 * (self.model.ngeom + self.model.nsite)))
        for flag in CHEAP_FLAGS_OFF:
            scene.flags[flag] = False
        return scene

    def _visible(self, cam_id: int, data: mujoco.MjData, pos: np.ndarray, radius: np.ndarray) -> np.ndarray:
        """Elements whose bounding sphere may reach into the camera's view frustum (conservative)."""
        tb = math.tan(math.radians(float(self.model.cam_fovy[cam_id])) / 2.0)
        ta = tb * self.config.width / self.config.height
        R = data.cam_xmat[cam_id].reshape(3, 3)
        p = (pos - data.cam_xpos[cam_id]) @ R  # camera frame: x right, y up, looking down -z
        depth = -p[:, 2]
        r = radius + 0.01  # 1 cm margin
        ka, kb = 1.0 / math.sqrt(1.0 + ta * ta), 1.0 / math.sqrt(1.0 + tb * tb)
        return (
            (depth > -r) & (np.abs(p[:, 0]) * ka - depth * ta * ka <= r) & (np.abs(p[:, 1]) * kb - depth * tb * kb <= r)
        )

    def request(self, data: mujoco.MjData, cam_id: int) -> RenderTicket:
        """Builds the camera's scene from `data` now and queues it for rendering."""
        scene = self._scenes.get()  # blocks only if max_in_flight frames are waiting
        model = self.model
        self._camera.fixedcamid = cam_id
        if self.cull:
            geoms = self._visible(cam_id, data, data.geom_xpos, self._geom_radius) | self._geom_always
            sites = self._visible(cam_id, data, data.site_xpos, self._site_radius)
            model.geom_group[:] = np.where(geoms, self._geom_group, _HIDDEN_GROUP)
            model.site_group[:] = np.where(sites, self._site_group, _HIDDEN_GROUP)
        try:
            mujoco.mjv_updateScene(model, data, self._option, None, self._camera, mujoco.mjtCatBit.mjCAT_ALL, scene)
        finally:
            if self.cull:
                model.geom_group[:] = self._geom_group
                model.site_group[:] = self._site_group
        for flag in CHEAP_FLAGS_OFF:
            scene.flags[flag] = False
        self.frames += 1
        self.drawn_geoms += scene.ngeom
        ticket = RenderTicket(self, scene, float(data.time))
        if self._thread is not None:
            if not self._thread.is_alive():
                raise RuntimeError("the head-camera render thread has stopped")
            self._jobs.put(ticket)
        else:
            self._draw(ticket)
        return ticket

    def render(self, data: mujoco.MjData, cam_id: int) -> np.ndarray:
        return self.request(data, cam_id).result()

    def close(self) -> None:
        if self._thread is not None:
            self._jobs.put(None)
            self._thread.join(timeout=10.0)
            self._thread = None
        else:
            self._close_gl()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
