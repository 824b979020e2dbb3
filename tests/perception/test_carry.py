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


def test_a_turn_the_gait_did_not_make_is_a_carry_and_the_filter_searches():
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    for _ in range(5):  # standing: no turn at all
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert perception.carries == 0 and not perception.world.localization.searching
    _turn_robot(bench, math.pi / 2)
    t += 0.01
    perception.step(bench.data, t, Odometry())
    assert perception.carries == 1 and perception.world.localization.searching
    # Still up CARRY_CONFIRM_S later: the search stands (a fall before then would undo it).
    for _ in range(int(CARRY_CONFIRM_S / 0.01) + 10):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert perception.carries == 1
    pose = perception.world.pose()
    assert abs(math.remainder(pose.theta - math.pi / 2, 2 * math.pi)) < 0.3  # the IMU's heading


def test_a_turn_the_gait_made_is_no_carry():
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    perception.step(bench.data, t, Odometry())
    step = 0.05  # 5 rad/s: far past what the walk turns, but it is the gait's own turn
    for _ in range(int(2 * CARRY_TURN_RAD / step)):
        t += 0.01
        _turn_robot(bench, step)
        perception.step(bench.data, t, Odometry(0.0, 0.0, step))
    assert perception.carries == 0 and not perception.world.localization.searching


def test_a_planned_turn_the_robot_did_not_make_is_no_carry():
    """Stuck against a robot, the gait plans a full-rate turn and the robot stays put: the
    difference grows, but the IMU measured no turn (a camera match: 0.77 rad/s planned, none made)."""
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    for _ in range(500):  # 5 s
        t += 0.01
        perception.step(bench.data, t, Odometry(0.0, 0.0, -0.008))
    assert perception.carries == 0 and not perception.world.localization.searching


def test_a_turn_that_ends_in_a_fall_is_no_carry():
    """A dribbler tipping over against an opponent turned 1 rad, unplanned, 0.6 s before its fall
    detector called the fall (a camera match): taken for a carry, its search settled 3.9 m off."""
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    for _ in range(5):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    before = perception.world.pose()
    for _ in range(30):  # the twist as it starts to go over, 4 rad/s for 0.3 s ...
        t += 0.01
        _turn_robot(bench, 0.04)
        perception.step(bench.data, t, Odometry())
    assert perception.carries == 1 and perception.world.localization.searching  # taken for a carry ...
    _turn_robot(bench, math.pi / 2, axis=(1.0, 0.0, 0.0))  # ... but it goes down on its side
    for _ in range(300):  # 3 s: down, and long past CARRY_CONFIRM_S
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert perception.fall.status is not FallStatus.UPRIGHT
    assert perception.carries == 0 and not perception.world.localization.searching
    after = perception.world.pose()
    assert math.hypot(after.x - before.x, after.y - before.y) < 0.05  # the cloud from before the turn


def test_a_kidnapped_robot_that_falls_keeps_the_turn_it_was_given():
    """The localization eval's kidnap (2 m, 90 deg) set a robot down that fell within
    CARRY_CONFIRM_S: the undo went back to the cloud from before the turn, and the robot played
    90 deg off for the rest of the eval. The undone search keeps the IMU's turn."""
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    for _ in range(5):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    before = perception.world.pose()
    for _ in range(10):  # turned by hand, 0.5 s (a hand's turn in one step is never undone)
        t += 0.01
        _turn_robot(bench, math.pi / 20)
        perception.step(bench.data, t, Odometry())
    for _ in range(10):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert perception.carries == 1
    _turn_robot(bench, math.pi / 2, axis=(1.0, 0.0, 0.0), body=True)  # ... and it falls on its side
    for _ in range(300):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert perception.carries == 0
    after = perception.world.pose()
    assert abs(math.remainder(after.theta - before.theta - math.pi / 2, 2 * math.pi)) < 0.1


def test_a_turn_no_fall_makes_stays_a_carry_though_the_robot_falls_after_it():
    bench = RobotBench()
    perception = _perception(bench)
    t = 0.0
    for _ in range(5):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    _turn_robot(bench, math.pi / 2)  # 90 deg in one step: the eval's kidnap
    t += 0.01
    perception.step(bench.data, t, Odometry())
    searching = perception.world.localization.searching
    _turn_robot(bench, math.pi / 2, axis=(1.0, 0.0, 0.0), body=True)  # set down, it falls
    for _ in range(300):
        t += 0.01
        perception.step(bench.data, t, Odometry())
    assert searching and perception.carries == 1
