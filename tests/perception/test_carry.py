"""A robot carried by hand (a kidnap, a handler): its IMU feels a turn its gait did not make, and
its localization searches around the old estimate (perception/robot_perception.py)."""

import math

import mujoco
import numpy as np

from perception.field_model import FieldLandmarks
from perception.robot_perception import CARRY_CONFIRM_S, CARRY_TURN_RAD, RobotPerception
from perception.world_model import Odometry
from robot_models.bench import RobotBench
from robot_models.fall import FallStatus


def _turn_robot(
    bench: RobotBench, yaw: float, axis: tuple[float, float, float] = (0.0, 0.0, 1.0), body: bool = False
) -> None:
    """Turn the standing robot about ``axis`` (world, or the trunk's own with ``body``; the vertical)
    by `yaw` in one step (a hand, not a gait)."""
    q = bench.data.qpos[bench.root_qadr + 3 : bench.root_qadr + 7].copy()
    s = math.sin(yaw / 2)
    turn = np.array([math.cos(yaw / 2), axis[0] * s, axis[1] * s, axis[2] * s])
    out = np.zeros(4)
    if body:
        mujoco.mju_mulQuat(out, q, turn)
    else:
        mujoco.mju_mulQuat(out, turn, q)
    bench.data.qpos[bench.root_qadr + 3 : bench.root_qadr + 7] = out
    mujoco.mj_forward(bench.model, bench.data)


def _perception(bench: RobotBench) -> RobotPerception:
    return RobotPerception(bench.model, "robot", FieldLandmarks(), (0.0, 0.0, 0.0), rng=np.random.default_rng(0))


class _Standing:
    """A robot on the bench with its perception, stepped tick by tick (10 ms); ``turn_each`` turns
    it about the vertical by hand before every tick, ``planned`` is the gait's turn per tick."""

    def __init__(self) -> None:
        self.bench = RobotBench()
        self.perception = _perception(self.bench)
        self.t = 0.0

    def ticks(self, n: int, turn_each: float = 0.0, planned: float = 0.0) -> None:
        for _ in range(n):
            self.t += 0.01
            if turn_each:
                _turn_robot(self.bench, turn_each)
            self.perception.step(self.bench.data, self.t, Odometry(0.0, 0.0, planned))

    def falls_on_its_side(self) -> None:
        _turn_robot(self.bench, math.pi / 2, axis=(1.0, 0.0, 0.0), body=True)
        self.ticks(300)  # 3 s: down, and long past CARRY_CONFIRM_S


def test_a_turn_the_gait_did_not_make_is_a_carry_and_the_filter_searches():
    r = _Standing()
    r.ticks(5)  # standing: no turn at all
    assert r.perception.carries == 0 and not r.perception.world.localization.searching
    r.ticks(1, turn_each=math.pi / 2)
    assert r.perception.carries == 1 and r.perception.world.localization.searching
    # Still up CARRY_CONFIRM_S later: the search stands (a fall before then would undo it).
    r.ticks(int(CARRY_CONFIRM_S / 0.01) + 10)
    assert r.perception.carries == 1
    pose = r.perception.world.pose()
    assert abs(math.remainder(pose.theta - math.pi / 2, 2 * math.pi)) < 0.3  # the IMU's heading


def test_a_turn_the_gait_made_is_no_carry():
    r = _Standing()
    r.ticks(1)
    step = 0.05  # 5 rad/s: far past what the walk turns, but it is the gait's own turn
    r.ticks(int(2 * CARRY_TURN_RAD / step), turn_each=step, planned=step)
    assert r.perception.carries == 0 and not r.perception.world.localization.searching


def test_a_planned_turn_the_robot_did_not_make_is_no_carry():
    """Stuck against a robot, the gait plans a full-rate turn and the robot stays put: the
    difference grows, but the IMU measured no turn (a camera match: 0.77 rad/s planned, none made)."""
    r = _Standing()
    r.ticks(500, planned=-0.008)  # 5 s
    assert r.perception.carries == 0 and not r.perception.world.localization.searching


def test_a_turn_that_ends_in_a_fall_is_no_carry():
    """A dribbler tipping over against an opponent turned 1 rad, unplanned, 0.6 s before its fall
    detector called the fall (a camera match): taken for a carry, its search settled 3.9 m off."""
    r = _Standing()
    r.ticks(5)
    before = r.perception.world.pose()
    r.ticks(30, turn_each=0.04)  # the twist as it starts to go over, 4 rad/s for 0.3 s ...
    assert r.perception.carries == 1 and r.perception.world.localization.searching  # taken for a carry ...
    r.falls_on_its_side()  # ... but it goes down
    assert r.perception.fall.status is not FallStatus.UPRIGHT
    assert r.perception.carries == 0 and not r.perception.world.localization.searching
    after = r.perception.world.pose()
    assert math.hypot(after.x - before.x, after.y - before.y) < 0.05  # the cloud from before the turn
    assert abs(math.remainder(after.theta - before.theta - 1.2, 2 * math.pi)) < 0.1  # turned as the IMU felt


def test_a_kidnapped_robot_that_falls_keeps_the_turn_it_was_given():
    """The localization eval's kidnap (2 m, 90 deg) set a robot down that fell within
    CARRY_CONFIRM_S: the undo went back to the cloud from before the turn, and the robot played
    90 deg off for the rest of the eval. The undone search keeps the IMU's turn."""
    r = _Standing()
    r.ticks(5)
    before = r.perception.world.pose()
    r.ticks(10, turn_each=math.pi / 20)  # turned by hand over 0.1 s (in one step it is never undone)
    r.ticks(10)
    assert r.perception.carries == 1
    r.falls_on_its_side()
    assert r.perception.carries == 0
    after = r.perception.world.pose()
    assert abs(math.remainder(after.theta - before.theta - math.pi / 2, 2 * math.pi)) < 0.1


def test_a_turn_no_fall_makes_stays_a_carry_though_the_robot_falls_after_it():
    r = _Standing()
    r.ticks(5)
    r.ticks(1, turn_each=math.pi / 2)  # 90 deg in one step: the eval's kidnap
    searching = r.perception.world.localization.searching
    r.falls_on_its_side()  # set down, it falls
    assert searching and r.perception.carries == 1
