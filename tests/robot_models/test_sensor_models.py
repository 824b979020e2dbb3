"""The robot's own sensors (robot_models/sensor_models.py, issue 17): noisy, biased gyro and
accelerometer, an orientation the robot filters itself (its heading drifts, its tilt does not),
and 12-bit encoders read a tick late."""

import math

import numpy as np
import pytest

from robot_models.proprioception import Proprioception, imu_yaw
from robot_models.sensor_models import OnRobotSensors, OrientationFilter, SensorNoise


def _standing(seconds: float, seed: int, config: SensorNoise = SensorNoise()) -> tuple[OnRobotSensors, Proprioception]:
    sensors = OnRobotSensors(config, np.random.default_rng(seed))
    true = Proprioception(time=0.0)
    for _ in range(int(round(seconds / sensors.dt))):
        seen = sensors.read(true)
    return sensors, seen


def test_ideal_sensors_pass_the_simulator_s_readings_through():
    true = Proprioception(time=1.0, joint_pos=np.linspace(-1, 1, 20))
    assert OnRobotSensors(SensorNoise(enabled=False), np.random.default_rng(0)).read(true) is true


def test_a_standing_robot_s_heading_drifts_but_its_tilt_does_not():
    drifts, tilts = [], []
    for seed in range(10):
        _, seen = _standing(60.0, seed)
        drifts.append(abs(math.degrees(imu_yaw(seen.imu_quat))))
        tilts.append(math.degrees(seen.tilt()))
    assert max(tilts) < 1.5  # the accelerometer's bias, not a drift
    assert np.median(drifts) > 0.2  # the heading has nothing to hold it
    assert max(drifts) < 15.0  # MEMS-class: degrees a minute, not tens


def test_the_same_seed_gives_the_same_noise():
    a, b = _standing(5.0, 3)[1], _standing(5.0, 3)[1]
    assert np.array_equal(a.imu_quat, b.imu_quat) and np.array_equal(a.imu_gyro, b.imu_gyro)


def test_the_filter_pulls_a_wrong_tilt_back_and_follows_a_turn():
    tilted = np.array([math.cos(math.radians(10)), math.sin(math.radians(10)), 0.0, 0.0])  # 20 deg off
    level = OrientationFilter(tilted, gain=1.0, accel_trust=2.0)
    for _ in range(500):
        q = level.update(np.zeros(3), np.array([0.0, 0.0, 9.81]), 0.01)
    assert math.degrees(Proprioception(0.0, imu_quat=q).tilt()) < 0.5
    turning = OrientationFilter(np.array([1.0, 0, 0, 0]), gain=1.0, accel_trust=2.0)
    for _ in range(100):  # 1 s at 1 rad/s about z
        q = turning.update(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 9.81]), 0.01)
    assert imu_yaw(q) == pytest.approx(1.0, abs=1e-6)


def test_encoders_read_whole_ticks_one_control_period_late():
    sensors = OnRobotSensors(SensorNoise(), np.random.default_rng(0))
    tick = 2 * math.pi / 4096
    seen = [sensors.read(Proprioception(time=0.01 * i, joint_pos=np.full(20, 0.1 * i))).joint_pos for i in range(4)]
    assert seen[0] == pytest.approx(np.full(20, 0.0))
    for i in (1, 2, 3):
        assert np.all(np.abs(seen[i] - 0.1 * (i - 1)) <= tick / 2 + 1e-12)  # the previous tick's angle
        assert np.allclose(seen[i] / tick, np.round(seen[i] / tick))


def _about(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    c, s = math.cos(angle / 2), math.sin(angle / 2)
    return np.array([c, s * axis[0], s * axis[1], s * axis[2]])


def test_a_move_by_hand_turns_the_estimate_as_a_real_gyro_would_have():
    """The simulation places a robot in one step (a penalty's re-entry, a drill laying it down, a
    kidnap), which MuJoCo's gyro never sees; the robot's estimate must follow at once, or with a
    slow filter it would believe itself lying (or upright) for tens of seconds."""
    sensors = OnRobotSensors(SensorNoise(), np.random.default_rng(0))
    for i in range(50):
        sensors.read(Proprioception(time=0.01 * i))
    lying = _about((0.0, 1.0, 0.0), math.pi / 2)  # laid on its front by hand
    seen = sensors.read(Proprioception(time=0.5, imu_quat=lying))
    assert math.degrees(seen.tilt()) == pytest.approx(90.0, abs=1.0)
    turned = _about((0.0, 0.0, 1.0), 1.5)  # set down upright again, turned
    seen = sensors.read(Proprioception(time=0.51, imu_quat=turned))
    assert math.degrees(seen.tilt()) < 1.0
    assert imu_yaw(seen.imu_quat) == pytest.approx(1.5, abs=0.02)


def test_a_turn_the_gyro_measures_is_not_counted_twice():
    sensors = OnRobotSensors(SensorNoise(), np.random.default_rng(1))
    rate, q = 3.0, np.array([1.0, 0.0, 0.0, 0.0])  # 3 rad/s about z, 1 s: a fast turn, not a hand
    for i in range(101):
        yaw = rate * 0.01 * i
        q = _about((0.0, 0.0, 1.0), yaw)
        seen = sensors.read(Proprioception(time=0.01 * i, imu_quat=q, imu_gyro=np.array([0.0, 0.0, rate])))
    assert math.remainder(imu_yaw(seen.imu_quat) - 3.0, 2 * math.pi) == pytest.approx(0.0, abs=0.05)
