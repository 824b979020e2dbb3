"""A robot's get-ups (gait.getup.GetupTuning): the built-in scripts retimed, the fold and the
throw deepened or eased, for a robot of another build; the built-in robot's are unchanged."""

import pytest

from gait.getup import FOLD_FROM, GETUP_RISE, GETUP_SCRIPTS, THROW_FROM, GetupTuning, make_getup
from gait.manager import ManagerConfig
from robot_models import DARWIN_OP


def test_no_tuning_is_the_built_in_script():
    plain = make_getup("front", DARWIN_OP)
    tuned = make_getup("front", DARWIN_OP, tuning=GetupTuning())
    assert [k.t for k in plain.keyframes] == [k.t for k in tuned.keyframes]
    assert [k.pose for k in plain.keyframes] == [k.pose for k in tuned.keyframes]


def test_a_tuning_retimes_the_script_and_offsets_the_fold_and_the_throw():
    base = GETUP_SCRIPTS["back"]
    tuning = GetupTuning(time_scale=1.2, fold_knee=0.1, fold_hip_roll=0.05, throw_shoulder_pitch=-0.3)
    script = tuning.script([(t, {k: v for k, v in p.items() if k != "ankle_roll"}) for t, p in base])
    assert [t for t, _ in script] == pytest.approx([1.2 * t for t, _ in base])
    for i, ((_, before), (_, after)) in enumerate(zip(base, script)):
        knee = before["knee"] + (0.1 if i >= FOLD_FROM else 0.0)
        assert after["knee"] == pytest.approx(knee)
        assert after["ankle_roll"] == pytest.approx(-after["hip_roll"])  # soles stay flat
        if i >= THROW_FROM:
            assert after["shoulder_pitch"] == pytest.approx(before["shoulder_pitch"] - 0.3)
    motion = make_getup("back", DARWIN_OP, tuning=GetupTuning(time_scale=1.2, rise_scale=2.0))
    assert motion.keyframes[-1].t == pytest.approx(1.2 * base[-1][0] + 2.0 * GETUP_RISE["back"])


def test_each_side_has_its_own_tuning():
    config = ManagerConfig().with_getup("back", GetupTuning(time_scale=0.9))
    assert config.getup("back").time_scale == 0.9 and config.getup("front") == GetupTuning()
