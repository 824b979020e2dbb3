"""Headless, perception-cheap MuJoCo rendering.

Software rendering (Mesa llvmpipe through EGL) is the platform's largest cost, and shadows alone
multiply a frame's cost ~25x, so every renderer made here has shadows, reflections and skybox off.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402  (MUJOCO_GL must be set first)

CHEAP_FLAGS_OFF = (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION,
                   mujoco.mjtRndFlag.mjRND_SKYBOX, mujoco.mjtRndFlag.mjRND_HAZE)


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """A renderer of the given size with the expensive effects switched off."""
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
        raise ValueError(
            f"image {width}x{height} exceeds the model's offscreen buffer "
            f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}; raise visual/global offwidth"
        )
    renderer = mujoco.Renderer(model, height=height, width=width)
    for flag in CHEAP_FLAGS_OFF:
        renderer.scene.flags[flag] = False
    return renderer


def render_camera(renderer: mujoco.Renderer, data: mujoco.MjData, camera: str | int) -> "object":
    """An RGB uint8 image (H, W, 3) from a named or numbered camera."""
    renderer.update_scene(data, camera=camera)
    for flag in CHEAP_FLAGS_OFF:
        renderer.scene.flags[flag] = False
    return renderer.render()
