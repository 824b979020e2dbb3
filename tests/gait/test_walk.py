"""The walk: forward, turning, standing still, odometry, limits and bad input."""

import math

import numpy as np
import pytest

from gait import InvalidGaitVector, MotionManager, MotionMode
from gait.limits import GaitLimits, clip
from gait.drills import run_drill
from gait.drills.runner import DrillRunner
from robot_models.bench import RobotBench


def test_walks_two_metres_forward_without_falling():
    out = run_drill("walk", 0, {"vx": 0.2, "duration": 11.0})
    assert not out["fell"]
    assert out["forward_m"] >= 2.0
    assert abs(out["left_m"]) < 0.3


def test_turns_on_the_spot():
    out = run_drill("turn", 0, {"wz": 1.0, "duration": 6.0})
    assert not out["fell"]
    assert abs(out["yaw_rate_rps"]) >= 0.6
    assert out["distance_m"] < 0.15


def test_zero_vector_stands_still_feet_do_not_move():
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(1.0)
    feet = [sim.model.site(sim.prefix + f"{s}_foot").id for s in ("left", "right")]
    before = sim.data.site_xpos[feet].copy()
    for _ in range(300):
        r.tick((0.0, 0.0, 0.0))
        assert r.manager.mode is MotionMode.STANDING
    moved = np.linalg.norm(sim.data.site_xpos[feet] - before, axis=1)
    assert moved.max() < 0.003, moved
    assert r.manager.walk.replans == 0


def test_starts_and_stops_on_command_then_holds():
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(1.0)
    r.run(3.0, (0.15, 0.0, 0.0))
    assert r.manager.mode is MotionMode.WALKING
    r.run(2.0, (0.0, 0.0, 0.0))
    assert r.manager.mode is MotionMode.STANDING
    x = sim.trunk().x
    r.run(1.0, (0.0, 0.0, 0.0))
    assert abs(sim.trunk().x - x) < 0.01
    assert r.track.falls == 0


def test_odometry_roughly_matches_true_displacement():
    for name, params in (("walk", {"vx": 0.15, "duration": 8.0}), ("sidestep", {"duration": 8.0})):
        out = run_drill(name, 1, params)
        true = math.hypot(out["forward_m"], out["left_m"])
        odo = out["odometry"]
        assert out["odometry"]["error_m"] <= 0.2 * true + 0.05, (name, out)
        assert math.copysign(1, odo["forward_m"] if name == "walk" else odo["left_m"]) == math.copysign(
            1, out["forward_m"] if name == "walk" else out["left_m"]
        )


def test_nan_and_infinite_gait_vectors_are_refused():
    sim = RobotBench()
    m = MotionManager()
    p = sim.read()
    for bad in ((math.nan, 0, 0), (0, math.inf, 0), (0, 0, -math.inf), (1, 2), "fast"):
        with pytest.raises(InvalidGaitVector):
            m.tick(p, bad)
    # a good vector still works afterwards
    assert np.all(np.isfinite(m.tick(p, (0.0, 0.0, 0.0))))


def test_limits_are_reported_not_silently_exceeded():
    lim = GaitLimits()
    c = clip((1.0, 0.0, 0.0), lim)
    assert c.clipped and c.command[0] == pytest.approx(lim.max_vx_forward)
    c = clip((0.0, 0.0, -5.0), lim)
    assert c.clipped and c.command[2] == pytest.approx(-lim.max_wz)
    assert clip((0.004, 0.0, 0.01), lim).is_zero
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(0.6)
    r.tick((1.0, 0.0, 0.0))
    st = r.manager.state
    assert st.gait_clipped and st.gait_requested[0] == 1.0 and st.gait_command[0] <= lim.max_vx_forward


def test_same_seed_same_metrics():
    a = run_drill("omni", 7, {"duration": 4.0})
    b = run_drill("omni", 7, {"duration": 4.0})
    assert a == b
    c = run_drill("omni", 8, {"duration": 4.0})
    assert c["commands"] != a["commands"]


def test_a_command_change_too_small_to_move_a_footstep_is_not_replanned():
    from gait.walk import WalkConfig, WalkEngine

    def replans_after_change(new_vx: float) -> int:
        engine = WalkEngine(config=WalkConfig(accel_v=10.0))  # no ramp: the command jumps
        for _ in range(150):
            engine.step((0.10, 0.0, 0.0))
        count = engine.replans
        while engine.replans == count:  # just after a replan: the next refresh is 0.6 s away
            engine.step((0.10, 0.0, 0.0))
        before = engine.replans
        for _ in range(40):  # 0.4 s
            engine.step((new_vx, 0.0, 0.0))
        return engine.replans - before

    assert replans_after_change(0.10) == 0
    # 0.006 m/s is above the command tolerance but moves the next footsteps by < 2 mm.
    assert replans_after_change(0.106) == 0
    assert replans_after_change(0.14) >= 1  # 12 mm a step: replanned
