"""A robot carried by hand (a kidnap, a handler): its IMU feels a turn its gait did not make, and
its localization searches around the old estimate (perception/robot_perception.py)."""

import math

import mujoco
import numpy as np

from perception.field_model import FieldLandmarks
from perception.robot_perception import CARRY_TURN_RAD, RobotPerception
from perception.world_model import Odometry
from robot_models.bench import RobotBench


def _turn_robot(bench: RobotBench, yaw: float) -> None:
    """Turn the standing robot about the vertical by `yaw` in one step (a hand, not a gait)."""
    q = bench.data.qpos[bench.root_qadr + 3 : bench.root_qadr + 7].copy()
    turn = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    out = np.zeros(4)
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
