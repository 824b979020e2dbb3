"""Kicks, fall detection, get-ups and the motion manager's arbitration."""

import math

import numpy as np
import pytest

from gait import MotionManager, MotionMode, Proprioception
from gait.kicks import KICK_TYPES
from gait.drills import run_drill
from gait.drills.runner import DrillRunner
from robot_models.bench import RobotBench


def test_every_kick_declares_a_region_and_direction():
    assert {"forward_left", "forward_right", "side_left", "side_right"} <= set(KICK_TYPES)
    for k in KICK_TYPES.values():
        assert math.isclose(math.hypot(*k.direction), 1.0)
        assert k.region.contains(*k.region.centre())
    assert KICK_TYPES["forward_left"].region.centre()[1] > 0 > KICK_TYPES["forward_right"].region.centre()[1]


def test_a_ball_centred_between_the_feet_lies_in_a_kick_region():
    # The walk stops with the ball there, and the dribble keeps it there: a gap between the
    # regions left the robot standing at the ball until its kick timed out.
    for y in (-0.02, -0.01, 0.0, 0.01, 0.02):
        assert any(k.region.contains(0.145, y) for k in KICK_TYPES.values()), y


@pytest.mark.parametrize("name", ["forward_left", "forward_right", "forward_inner_left", "forward_inner_right"])
def test_forward_kick_moves_ball_forward_without_falling(name):
    out = run_drill("kick", 0, {"kick": name})
    assert out["accepted"], out["refusal"]
    assert not out["fell"]
    assert out["ball_distance_m"] >= 0.8  # measured ~1.0 m; see docs/gait.md
    assert abs(out["ball_direction_error_deg"]) <= 10.0


@pytest.mark.parametrize("name", ["side_left", "side_right"])
def test_side_kick_moves_ball_sideways_without_falling(name):
    out = run_drill("kick", 0, {"kick": name})
    assert out["accepted"], out["refusal"]
    assert not out["fell"]
    sideways = out["ball_left_m"] if name == "side_left" else -out["ball_left_m"]
    assert sideways >= 0.6  # measured 0.71-0.77 m over 20 kicks; see docs/gait.md
    assert abs(out["ball_direction_error_deg"]) <= 10.0


def test_side_kick_is_an_inside_sweep_with_the_other_foot():
    # The ball lies ahead of the support foot; the foot on the far side sweeps it across.
    left, right = KICK_TYPES["side_left"], KICK_TYPES["side_right"]
    assert left.direction == (0.0, 1.0) and left.foot == "right" and left.region.centre()[1] > 0
    assert right.direction == (0.0, -1.0) and right.foot == "left" and right.region.centre()[1] < 0


def test_push_is_detected_as_a_fall_with_its_side():
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(1.0)
    r.force = np.array([60.0, 0.0, 0.0])  # 3 N*s forward: no stance survives it
    r.run(0.05)
    r.force = None
    seen = set()
    for _ in range(300):
        r.tick()
        seen.add(r.manager.mode)
    assert MotionMode.FALLEN in seen
    assert r.manager.state.fall_side == "front"
    assert r.manager.state.falls >= 1


@pytest.mark.parametrize("side", ["left", "right"])
def test_lying_on_a_flank_starts_a_roll_that_swings_the_other_way_after_a_failed_try(side):
    from gait.getup import make_getup
    from gait.proprioception import JOINTS, Proprioception
    from robot_models import DARWIN_OP

    upper = "right" if side == "left" else "left"

    def upper_arm_pitch(attempt: int) -> tuple[str, float]:
        m = make_getup(side, DARWIN_OP, attempt=attempt)
        assert 0.5 <= m.duration <= 2.0
        m.start(Proprioception(time=0.0))
        return m.name, m.step(Proprioception(time=0.0), m.duration)[JOINTS.index(f"{upper}_shoulder_pitch")]

    # First the arm on top swings forward with the legs, then (after a failed try) back over
    # the trunk, and so on in turn.
    assert upper_arm_pitch(0) == (f"roll_{side}_swung_forward", pytest.approx(-1.43))
    assert upper_arm_pitch(1) == (f"roll_{side}", pytest.approx(1.43))
    assert upper_arm_pitch(2)[0] == f"roll_{side}_swung_forward"


@pytest.mark.parametrize("side, behind_m", [("right", 0.12), ("left", 0.14)])
def test_a_robot_on_its_flank_with_a_ball_against_its_back_gets_up(side, behind_m):
    """The roll onto the back was stopped by the ball there, five times, until a "fallen for
    20 s" penalty (a 120 s match, seed 3); the first roll now swings forward."""
    sim = RobotBench(ball_xy=(-behind_m, 0.0))
    r = DrillRunner(sim)
    r.run(0.5)
    sim.lay_down(side)
    r.track.down = True
    for _ in range(1500):  # 15 s: the get-up from a flank took 9 s here
        r.tick()
        if r.manager.state.getups > 0 and r.manager.mode is MotionMode.STANDING:
            break
    assert r.manager.state.getups == 1, r.manager.state
    r.run(1.0)
    assert sim.trunk().z > 0.2 and r.manager.mode is MotionMode.STANDING


def test_manager_refuses_kick_while_walking_and_while_fallen():
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(1.0)
    r.run(1.0, (0.15, 0.0, 0.0))
    r.tick((0.15, 0.0, 0.0), kick="forward_left")
    st = r.manager.state
    assert st.mode is MotionMode.WALKING and "walking" in st.refusal
    r.tick((0.0, 0.0, 0.0), kick="no_such_kick")
    assert "unknown kick" in r.manager.state.refusal
    sim.lay_down("front")
    for _ in range(80):
        r.tick()
    r.tick(kick="forward_left")
    st = r.manager.state
    assert st.mode in (MotionMode.FALLEN, MotionMode.GETTING_UP)
    assert st.refusal is not None and ("fallen" in st.refusal or "getting_up" in st.refusal)


def test_kick_runs_to_done_and_manager_reports_it():
    sim = RobotBench()
    r = DrillRunner(sim)
    assert r.stand_until_stable(3.0)
    r.tick(kick="forward_right")
    assert r.manager.state.refusal is None and r.manager.mode is MotionMode.KICKING
    assert r.manager.state.kick == "forward_right"
    done = None
    for _ in range(400):
        r.tick((0.1, 0.0, 0.0))  # ignored while kicking: never two motions at once
        if r.manager.state.last_kick_done:
            done = r.manager.state.last_kick_done
            break
        assert r.manager.mode is MotionMode.KICKING
    assert done == "forward_right"


@pytest.mark.parametrize("side", ["front", "back"])
def test_getup_succeeds(side):
    out = run_drill("getup", 0, {"side": side})
    assert out["detected_side"] == side
    assert out["success"] and out["duration_s"] <= 8.0


@pytest.mark.parametrize("side", ["front", "back"])
def test_getup_is_started_for_the_side_lain_on(side):
    sim = RobotBench()
    r = DrillRunner(sim)
    r.settle(0.5)
    sim.lay_down(side)
    modes = []
    for _ in range(120):
        r.tick()
        modes.append(r.manager.mode)
    assert MotionMode.GETTING_UP in modes
    assert r.manager.state.fall_side == side


def test_a_getup_that_fails_lies_still_a_while_before_the_next_try():
    """A robot held down (its IMU reads lying on the front throughout): after each failed get-up
    it waits longer before trying again, so two robots entangled on the ground do not retry in step."""
    manager = MotionManager()
    front = np.array([math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0])  # pitched 90 deg forward
    modes, t = [], 0.0
    while t < 30.0:
        manager.tick(Proprioception(time=t, imu_quat=front))
        modes.append((t, manager.mode))
        t = round(t + manager.dt, 6)
    starts = [t for (t, m), (_, prev) in zip(modes[1:], modes) if m is MotionMode.GETTING_UP and prev is not m]
    ends = [t for (t, m), (_, prev) in zip(modes[1:], modes) if prev is MotionMode.GETTING_UP and m is not prev]
    assert len(starts) >= 3, starts
    waits = [s - e for e, s in zip(ends, starts[1:])]
    assert all(w >= 1.0 for w in waits), waits  # lies still at least a second ...
    assert waits[1] > waits[0] + 0.5, waits  # ... and longer after each failure
