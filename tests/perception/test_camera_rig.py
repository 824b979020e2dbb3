"""The shared, culled, threaded head-camera rig draws exactly what a camera's own renderer draws."""

import mujoco
import numpy as np
import pytest

from perception.camera import CameraConfig, HeadCamera, resolve_camera
from perception.camera_rig import CameraRig
from perception.rendering import make_renderer, render_camera


def test_rig_images_are_pixel_identical_to_a_plain_renderer(world_3v3):
    model = world_3v3.model
    data = world_3v3.make_data()
    mujoco.mj_forward(model, data)
    config = CameraConfig()
    plain = make_renderer(
        model, config.width, config.height, msaa_samples=config.msaa_samples, slices=config.slices, stacks=config.stacks
    )
    rig = CameraRig(model, config, threaded=True)
    try:
        cams = [resolve_camera(model, f"{team}_{k}") for team in ("home", "away") for k in (1, 2, 3)]
        for _ in range(3):
            mujoco.mj_step(model, data, 25)
            tickets = [rig.request(data, cam) for cam in cams]  # all in flight at once
            for cam, ticket in zip(cams, tickets):
                expected = render_camera(plain, data, cam)
                assert np.array_equal(ticket.result(), expected)
        assert rig.drawn_geoms < rig.frames * (model.ngeom + model.nsite)  # culling left some out
        camera = HeadCamera(model, "home_1", config, rig=rig)
        camera.prefetch(data)
        assert np.array_equal(camera.render(data), render_camera(plain, data, camera.cam_id))
    finally:
        rig.close()
        plain.close()


def test_a_phased_camera_fires_first_after_its_phase_then_at_its_rate(world_3v3):
    period = 1.0 / 15.0
    camera = HeadCamera(world_3v3.model, "home_2", CameraConfig(rate_hz=15.0, phase_s=period / 2))
    ticks = [k * 0.01 for k in range(100)]  # 1 s of 100 Hz control ticks
    fired = []
    for t in ticks:
        will = camera.would_fire(t)
        if camera.due(t):
            fired.append(t)
        assert will == (bool(fired) and fired[-1] == t)  # would_fire foretells due, without advancing it
    assert fired[0] == 0.04  # the first tick at or after half a period (33 ms)
    assert len(fired) == 15
    with pytest.raises(ValueError, match="phase_s"):
        CameraConfig(rate_hz=15.0, phase_s=period)
