"""Headless, perception-cheap MuJoCo rendering.

Software rendering (Mesa llvmpipe through EGL) is the platform's largest cost, and shadows alone
multiply a frame's cost ~25x, so every renderer made here has shadows, reflections and skybox off.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
# llvmpipe rasterises in the calling thread instead of its own pool of one thread per core: a
# match already renders on a thread of its own beside the match thread (perception/camera_rig.py),
# and a tournament runs one match per core, so the pool only adds contention (a camera match:
# 0.84x -> 0.96x real time on 2 cores). Images are bit-identical either way. Read when the GL
# driver loads, so it must be set before the first context is made.
os.environ.setdefault("LP_NUM_THREADS", "0")

import mujoco  # noqa: E402  (MUJOCO_GL must be set first)
import numpy as np  # noqa: E402

CHEAP_FLAGS_OFF = (
    mujoco.mjtRndFlag.mjRND_SHADOW,
    mujoco.mjtRndFlag.mjRND_REFLECTION,
    mujoco.mjtRndFlag.mjRND_SKYBOX,
    mujoco.mjtRndFlag.mjRND_HAZE,
)


def make_renderer(
    model: mujoco.MjModel,
    width: int,
    height: int,
    msaa_samples: int | None = None,
    slices: int | None = None,
    stacks: int | None = None,
) -> mujoco.Renderer:
    """A renderer of the given size with the expensive effects switched off.

    `msaa_samples` overrides the model's offscreen multisampling for this renderer only (0 halves
    the cost of a frame on llvmpipe); `slices`/`stacks` override the tessellation of spheres,
    capsules and cylinders (llvmpipe pays per vertex: 16/10 instead of 28/16 saves ~35%). None
    keeps the model's setting. All three are read once, when the GL context is made.
    """
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
        raise ValueError(
            f"image {width}x{height} exceeds the model's offscreen buffer "
            f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; raise visual/global offwidth"
        )
    quality = model.vis.quality
    saved = (quality.offsamples, quality.numslices, quality.numstacks)
    for attr, value in (("offsamples", msaa_samples), ("numslices", slices), ("numstacks", stacks)):
        if value is not None:
            setattr(quality, attr, int(value))
    try:
        renderer = mujoco.Renderer(model, height=height, width=width)
    finally:
        quality.offsamples, quality.numslices, quality.numstacks = saved
    for flag in CHEAP_FLAGS_OFF:
        renderer.scene.flags[flag] = False
    return renderer


def render_camera(renderer: mujoco.Renderer, data: mujoco.MjData, camera: str | int) -> np.ndarray:
    """An RGB uint8 image (H, W, 3) from a named or numbered camera."""
    renderer.update_scene(data, camera=camera)
    for flag in CHEAP_FLAGS_OFF:
        renderer.scene.flags[flag] = False
    return renderer.render()
