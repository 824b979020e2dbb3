"""The rerun recording draws each robot where MuJoCo has it (batched geometry must match the model),
and keeps the head-camera images its camera policy says (issue 19's recording budget)."""

import json

import mujoco
import numpy as np
import pytest

from matches.recording.camera_policy import (
    CAMERA_POLICIES,
    DEFAULT_CAMERA_POLICY,
    CameraPolicy,
    CameraSampler,
    camera_policy,
)
from matches.recording.rerun_log import MatchRecorder, quats_xyzw


def _random_rotations(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    mats = np.empty((n, 9))
    for i, q in enumerate(rng.normal(size=(n, 4))):
        q /= np.linalg.norm(q)
        mujoco.mju_quat2Mat(mats[i], q)
    return mats


def test_batched_quaternions_match_mujoco_for_any_rotation():
    mats = _random_rotations(500)
    # the awkward ones: half-turns about each axis (trace -1), where naive formulas divide by ~0
    for axis in np.eye(3):
        q = np.r_[0.0, axis]
        m = np.empty(9)
        mujoco.mju_quat2Mat(m, q)
        mats = np.vstack([mats, m])
    got = quats_xyzw(mats)
    for m, q in zip(mats, got):
        ref = np.empty(4)
        mujoco.mju_mat2Quat(ref, m)
        ref_xyzw = np.r_[ref[1:], ref[0]]
        assert min(np.abs(q - ref_xyzw).max(), np.abs(q + ref_xyzw).max()) < 1e-9  # q and -q: one rotation
        back = np.empty(9)
        mujoco.mju_quat2Mat(back, np.r_[q[3], q[:3]])
        np.testing.assert_allclose(back, m, atol=1e-9)


def test_recording_places_capsules_on_the_model_geoms(tmp_path, world_3v3):
    model = world_3v3.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    robots = sorted({model.geom(g).name.split("/")[0] for g in range(model.ngeom) if "/" in model.geom(g).name})
    rec = MatchRecorder(str(tmp_path / "m.rrd"), robots)
    rec.log_field(model, data)
    rec.log_truth(0.0, model, data, {})
    rec.close()
    assert (tmp_path / "m.rrd").stat().st_size > 1000
    geoms = rec._geoms[robots[0]]
    assert len(geoms.capsules) + len(geoms.boxes) > 5
    for g, half in zip(geoms.capsules, geoms.capsule_half_lengths):
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
        start = data.geom_xpos[g] - axis * half
        # rerun's capsule: from `start` along its local +z for `2 * half`; its end is MuJoCo's end
        q = quats_xyzw(data.geom_xmat[g][None])[0]
        m = np.empty(9)
        mujoco.mju_quat2Mat(m, np.r_[q[3], q[:3]])
        np.testing.assert_allclose(start + m.reshape(3, 3)[:, 2] * 2 * half, data.geom_xpos[g] + axis * half, atol=1e-9)


# ---- head-camera budget (issue 19: a full match's recording <= 150 MB by default) ----------------

CAMERA_HZ = 15.0  # perception.camera.CameraConfig.rate_hz


def _kept(
    policy: CameraPolicy, times: list[float], robot: str = "home_1", sampler: CameraSampler | None = None
) -> list[float]:
    sampler = sampler or CameraSampler(policy)
    return [t for t in times if sampler.take(robot, t)]


def test_the_default_keeps_two_images_a_second_of_a_15_hz_camera():
    assert DEFAULT_CAMERA_POLICY == "low" and CAMERA_POLICIES["low"].rate_hz == 2.0
    frames = [k / CAMERA_HZ for k in range(150)]  # 10 s of frames
    assert len(_kept(camera_policy("low"), frames)) == 20
    assert len(_kept(camera_policy("full"), frames)) == 150
    assert _kept(camera_policy("none"), frames) == []
    # The runner's frames: on 100 Hz control ticks, times summed from physics steps (not exact).
    ticks = np.cumsum(np.full(1000, 0.01)) - 0.01
    jittered = [float(ticks[round(k * 100 / CAMERA_HZ)]) for k in range(150)]
    assert len(_kept(camera_policy("low"), jittered)) == 20


def test_the_sampler_keeps_each_robot_apart_and_does_not_burst_after_a_gap():
    policy = camera_policy("low")
    sampler = CameraSampler(policy)
    frames = [k / CAMERA_HZ for k in range(45)]  # 3 s
    both = [(robot, t) for t in frames for robot in ("home_1", "away_2")]
    kept = [(robot, t) for robot, t in both if sampler.take(robot, t)]
    assert sum(r == "home_1" for r, _ in kept) == 6 and sum(r == "away_2" for r, _ in kept) == 6
    # Frames for 2 s, none for 3 s (a penalty), then 2 s again: 5 + 5, never two within 0.45 s.
    gap = [k / CAMERA_HZ for k in range(31)] + [5.0 + k / CAMERA_HZ for k in range(31)]
    kept_t = _kept(policy, gap)
    assert len(kept_t) == 10
    assert min(np.diff(kept_t)) > 0.45


def test_an_unknown_policy_name_or_bad_figures_are_refused():
    with pytest.raises(ValueError, match="unknown rerun camera policy 'hd'; choose one of none, low, full"):
        camera_policy("hd")
    with pytest.raises(ValueError, match="rate_hz"):
        CameraPolicy("x", rate_hz=-1.0)
    with pytest.raises(ValueError, match="jpeg_quality"):
        CameraPolicy("x", rate_hz=1.0, jpeg_quality=0)


def _camera_image(k: int) -> np.ndarray:
    """A frame with some texture (JPEG size depends on it), different each time."""
    rng = np.random.default_rng(k)
    base = np.zeros((240, 320, 3), np.uint8)
    base[120:] = (40, 140, 45)
    return np.clip(base + rng.integers(0, 40, base.shape), 0, 255).astype(np.uint8)


@pytest.mark.parametrize("name, per_robot", [("none", 0), ("low", 6), ("full", 45)])
def test_the_recorder_logs_the_images_its_policy_keeps(tmp_path, name, per_robot):
    robots = ["home_1", "away_1"]
    rec = MatchRecorder(str(tmp_path / "m.rrd"), robots, cameras=camera_policy(name))
    logged = 0
    for k in range(45):  # 3 s at 15 Hz
        for robot in robots:
            logged += rec.log_camera(k / CAMERA_HZ, robot, _camera_image(k), (160.0, 120.0, 8.0), [(10.0, 20.0)])
    rec.close()
    assert rec.images_logged == {r: per_robot for r in robots}
    assert logged == 2 * per_robot


def test_a_short_camera_match_records_fewer_images_by_default_than_full(tmp_path):
    from matches.play.match import MatchSetup, run_match

    counts, sizes = {}, {}
    for name in ("low", "full"):
        runners = []
        run_match(
            MatchSetup(
                seconds=2.0,
                seed=1,
                out_dir=str(tmp_path / name),
                perception="camera",
                rerun_cameras=name,
                ready_seconds=1.0,
            ),
            on_runner=runners.append,
        )
        counts[name] = runners[0].recorder.images_logged
        sizes[name] = (tmp_path / name / "match.rrd").stat().st_size
        assert json.loads((tmp_path / name / "result.json").read_text())["config"]["rerun_cameras"] == name
    assert len(counts["low"]) == 6
    # 2 s of a 15 Hz camera: ~30 frames a robot; the default keeps 2 a second (the first at t=0).
    for robot, n in counts["full"].items():
        assert n >= 25, counts
        assert 3 <= counts["low"][robot] <= 5, counts
    assert sizes["low"] < sizes["full"] * 0.6, sizes
