"""Hysteresis latches, dwell and hold times under noisy signals."""

import random

import pytest

from behaviors import (
    HSM,
    Behavior,
    ControlState,
    HierarchyError,
    Hysteresis,
    Threshold,
    Transition,
    VirtualActuator,
    Voting,
    condition,
)

DT = 0.02


def noisy_distance(seed=7, noise=0.08):
    """Ball distance: 1.0 -> 0.0 over 10 s, then back to 1.0; two real crossings of 0.5."""
    rng = random.Random(seed)
    out = []
    for k in range(1000):
        t = k * DT
        base = 1.0 - t / 10.0 if t < 10.0 else (t - 10.0) / 10.0
        out.append((t, base + rng.uniform(-noise, noise)))
    return out


def count_flips(near, far, **tr_kwargs):
    b = Behavior(
        "B",
        [
            ControlState("Far", transitions=[Transition("Near", near, **tr_kwargs)]),
            ControlState("Near", transitions=[Transition("Far", far, **tr_kwargs)]),
        ],
    )
    hsm = HSM(b, [])
    for t, d in noisy_distance():
        hsm.tick({"d": d}, t)
    return [r.time for r in hsm.transition_log]


@condition
def below_half(s, c):
    return s["d"] < 0.5


@condition
def above_half(s, c):
    return s["d"] > 0.5


def test_noise_flip_flops_without_hysteresis_and_not_with_it():
    plain = count_flips(below_half, above_half)
    assert len(plain) > 10, "the test signal must be noisy enough to make a plain threshold flip-flop"

    close = Threshold("close", lambda s, c: s["d"], enter_below=0.4, leave_above=0.6)
    flips = count_flips(close, ~close)
    assert len(flips) == 2  # one flip per real crossing, none from noise
    assert 4.0 < flips[0] < 7.0 and 13.0 < flips[1] < 16.0


def test_min_dwell_on_a_plain_transition_bounds_the_flip_rate():
    flips = count_flips(below_half, above_half, min_dwell=1.0)
    plain = count_flips(below_half, above_half)
    assert 2 <= len(flips) < len(plain)
    assert all(b - a >= 1.0 - 1e-9 for a, b in zip(flips, flips[1:]))


def test_hold_debounces_a_condition():
    flips = count_flips(below_half, above_half, hold=0.5)
    assert len(flips) == 2


def _latch_hsm(latch):
    b = Behavior(
        "L",
        [ControlState("S", policies={"out": lambda s, c: "on" if c.latch(latch.name) else "off"})],
        writes=("out",),
        latches=[latch],
    )
    return HSM(b, [VirtualActuator("out", Voting())])


def test_threshold_latch_switches_on_enter_and_off_on_leave():
    hsm = _latch_hsm(Threshold("high", lambda s, c: s["x"], enter_above=0.5, leave_below=0.3))
    seq = [(0.4, "off"), (0.6, "on"), (0.4, "on"), (0.31, "on"), (0.2, "off"), (0.45, "off"), (0.51, "on")]
    got = [hsm.tick({"x": x}, i * DT).commands["out"] for i, (x, _) in enumerate(seq)]
    assert got == [want for _, want in seq]


def test_latch_min_dwell_and_none_signal():
    hsm = _latch_hsm(Threshold("high", lambda s, c: s["x"], enter_above=0.5, leave_below=0.3, min_dwell=0.5))
    assert hsm.tick({"x": 0.9}, 0.0).commands["out"] == "on"  # the first switch is immediate
    assert hsm.tick({"x": 0.0}, 0.2).commands["out"] == "on"  # dwelling
    assert hsm.tick({"x": None}, 0.6).commands["out"] == "on"  # no information: unchanged
    assert hsm.tick({"x": 0.0}, 0.7).commands["out"] == "off"


def test_generic_hysteresis_with_predicates():
    lt = Hysteresis("armed", enter=lambda s, c: s["button"], leave=lambda s, c: s["reset"], initial=False)
    hsm = _latch_hsm(lt)
    outs = [
        hsm.tick(s, i).commands["out"]
        for i, s in enumerate(
            [
                {"button": False, "reset": False},
                {"button": True, "reset": False},
                {"button": False, "reset": False},
                {"button": False, "reset": True},
            ]
        )
    ]
    assert outs == ["off", "on", "on", "off"]


@pytest.mark.parametrize(
    "kwargs",
    [
        {"enter_above": 0.5},  # half a pair
        {"enter_above": 0.5, "leave_below": 0.3, "enter_below": 0.1},
        {"enter_above": 0.3, "leave_below": 0.5},  # gap the wrong way
        {"enter_below": 0.5, "leave_above": 0.3},
        {"enter_above": 0.5, "leave_below": 0.3, "min_dwell": -1},
    ],
)
def test_threshold_rejects_bad_thresholds(kwargs):
    with pytest.raises(HierarchyError, match="'t'"):
        Threshold("t", lambda s, c: 0.0, **kwargs)


def test_two_latches_with_one_name_in_a_behavior_are_an_error():
    a = Threshold("x", lambda s, c: 0.0, enter_above=1, leave_below=0)
    b = Threshold("x", lambda s, c: 0.0, enter_above=2, leave_below=0)
    with pytest.raises(HierarchyError, match="two different latches named 'x'"):
        Behavior("B", [ControlState("S", transitions=[Transition("S", a), Transition("S", b)])])
