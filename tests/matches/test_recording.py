"""The rerun recording draws each robot where MuJoCo has it (batched geometry must match the model)."""

import mujoco
import numpy as np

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
        np.testing.assert_allclose(start + m.reshape(3, 3)[:, 2] * 2 * half, data.geom_xpos[g] + axis * half,
                                   atol=1e-9)
