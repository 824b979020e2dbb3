"""The head camera as a sensor: when it fires, what it sees, and the intrinsics it sees it with.

Renders with the perception-cheap settings of rendering.py (no shadows, reflections or
multisampling: software rendering on llvmpipe is the platform's largest cost). The intrinsics come
from the model's camera (its vertical field of view and the image size), not from a constant, so a
changed robot description changes what projection uses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from robot_models import HEAD_CAMERA

if TYPE_CHECKING:
    from .camera_rig import CameraRig, RenderTicket

from .rendering import make_renderer, render_camera


@dataclass(frozen=True)
class CameraConfig:
    """Resolution (pixels) and frame rate (Hz) of a robot's head camera."""

    width: int = 320
    height: int = 240
    rate_hz: float = 15.0
    msaa_samples: int = 0  # multisampling costs ~2x on llvmpipe; a real camera has no MSAA either
    slices: int = 16  # tessellation of round geoms (model default 28 x 16): fewer vertices, cheaper
    stacks: int = 10
    #: Delay (s) of the first frame after the camera's first `due` check. A match staggers its
    #: cameras by this so that about one frame is due per control tick instead of all at once:
    #: the render thread then draws each frame while the match thread runs the other robots.
    phase_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or value <= 0:
                raise ValueError(f"camera {name} must be a positive number of pixels, got {value!r}")
        if not (isinstance(self.rate_hz, (int, float)) and math.isfinite(self.rate_hz) and self.rate_hz > 0):
            raise ValueError(f"camera rate must be a positive number of Hz, got {self.rate_hz!r}")
        if self.msaa_samples < 0:
            raise ValueError(f"msaa_samples must not be negative, got {self.msaa_samples}")
        if not (math.isfinite(self.phase_s) and 0.0 <= self.phase_s < 1.0 / self.rate_hz):
            raise ValueError(
                f"camera phase_s must be in [0, 1/rate_hz) = [0, {1.0 / self.rate_hz:g}) s, got {self.phase_s!r}"
            )
        if self.slices < 8 or self.stacks < 6:
            raise ValueError(
                f"tessellation below 8 slices / 6 stacks makes the ball a polygon, got {self.slices}/{self.stacks}"
            )


@dataclass(frozen=True)
class CameraIntrinsics:
    """A pinhole with square pixels; (u, v) = (column, row), pixel i spans [i, i+1)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def from_fovy(cls, fovy_deg: float, width: int, height: int) -> CameraIntrinsics:
        f = (height / 2.0) / math.tan(math.radians(fovy_deg) / 2.0)
        return cls(f, f, width / 2.0, height / 2.0, width, height)

    def matrix(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


def camera_name(robot: str) -> str:
    """'home_1' -> 'home_1/head_camera' (a full camera name passes through)."""
    return robot if robot.endswith(HEAD_CAMERA) else f"{robot.rstrip('/')}/{HEAD_CAMERA}"


def resolve_camera(model: mujoco.MjModel, robot: str) -> int:
    """The camera id of a robot's head camera, or a ValueError naming the cameras that exist."""
    name = camera_name(robot)
    cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name)
    if cam_id < 0:
        known = [model.camera(i).name for i in range(model.ncam) if model.camera(i).name.endswith(HEAD_CAMERA)]
        raise ValueError(f"unknown camera {name!r}; head cameras in this model: {', '.join(known) or 'none'}")
    return cam_id


class HeadCamera:
    """One robot's head camera: fires at `rate_hz` of simulated time and renders RGB images."""

    def __init__(
        self,
        model: mujoco.MjModel,
        robot: str,
        config: CameraConfig = CameraConfig(),
        renderer: mujoco.Renderer | None = None,
        rig: CameraRig | None = None,
    ):
        self.model = model
        self.config = config
        self.cam_id = resolve_camera(model, robot)
        self.name = model.camera(self.cam_id).name
        physics_rate = 1.0 / model.opt.timestep
        if config.rate_hz > physics_rate + 1e-9:
            raise ValueError(
                f"camera rate {config.rate_hz} Hz is above the physics rate {physics_rate:.0f} Hz "
                f"(timestep {model.opt.timestep} s): a camera cannot fire between physics steps"
            )
        self.intrinsics = CameraIntrinsics.from_fovy(float(model.cam_fovy[self.cam_id]), config.width, config.height)
        self.period = 1.0 / config.rate_hz
        self._renderer = renderer
        #: A shared perception.camera_rig.CameraRig (one GL context for every head camera of a
        #: match, culled, rendered on a background thread); None: this camera's own renderer.
        self.rig = rig
        if rig is not None and (rig.config.width, rig.config.height) != (config.width, config.height):
            raise ValueError(
                f"camera rig renders {rig.config.width}x{rig.config.height}, this camera is "
                f"{config.width}x{config.height}"
            )
        self._ticket: RenderTicket | None = None
        self._next_time: float | None = None

    @property
    def renderer(self) -> mujoco.Renderer:
        if self._renderer is None:
            self._renderer = make_renderer(
                self.model,
                self.config.width,
                self.config.height,
                msaa_samples=self.config.msaa_samples,
                slices=self.config.slices,
                stacks=self.config.stacks,
            )
        return self._renderer

    def due(self, sim_time: float) -> bool:
        """True when a frame is due at `sim_time`; frames then follow every `period` seconds."""
        if self._next_time is None:
            self._next_time = sim_time + self.config.phase_s
        if sim_time + 1e-9 < self._next_time:
            return False
        while self._next_time <= sim_time + 1e-9:
            self._next_time += self.period
        return True

    def would_fire(self, sim_time: float) -> bool:
        """Whether `due(sim_time)` will say True, without advancing the schedule."""
        if self._next_time is None:
            return self.config.phase_s <= 1e-9
        return sim_time + 1e-9 >= self._next_time

    def prefetch(self, data: mujoco.MjData) -> None:
        """Starts rendering `data` now on the rig's thread; the next `render` at this time uses it."""
        if self.rig is not None:
            self._ticket = self.rig.request(data, self.cam_id)

    def discard_prefetch(self) -> None:
        """Forgets a prefetched frame (the world was moved after it was requested)."""
        self._ticket = None

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """An RGB uint8 image (H, W, 3) of what the camera sees in `data` now."""
        ticket, self._ticket = self._ticket, None
        if ticket is not None and ticket.sim_time == float(data.time):
            return ticket.result()
        if self.rig is not None:
            return self.rig.render(data, self.cam_id)
        return render_camera(self.renderer, data, self.cam_id)

    def close(self) -> None:
        self._ticket = None  # a shared rig is closed by whoever made it
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
