"""The robot's one fall detector (robot_models/fall.py), from the IMU alone: the gait and
perception both read it, so both must see a fall, its side, and the robot up again."""

import math

import numpy as np
import pytest

from robot_models.fall import FallDetector, FallStatus
from robot_models.proprioception import Proprioception

S = math.sin(math.pi / 4)
LYING_ON_BACK = np.array([S, 0.0, -S, 0.0])  # trunk pitched -90 deg


def test_fall_detector_from_imu_alone():
    det = FallDetector()
    up = Proprioception(time=0.0)
    assert det.update(up) is FallStatus.UPRIGHT
    s = math.sin(math.pi / 4)  # lying on the back: trunk pitched -90 deg
    lying = np.array([s, 0.0, -s, 0.0])
    for i in range(40):
        st = det.update(Proprioception(time=0.01 * (i + 1), imu_quat=lying))
    assert st is FallStatus.FALLEN and det.side == "back" and det.falls == 1


@pytest.mark.parametrize("roll,side", [(-90.0, "left"), (90.0, "right"), (-75.0, "left")])
def test_fall_detector_names_the_flank_lain_on(roll, side):
    det = FallDetector()
    a = math.radians(roll) / 2  # rotation about the trunk's x: -90 deg puts the left flank down
    quat = np.array([math.cos(a), math.sin(a), 0.0, 0.0])
    for i in range(40):
        st = det.update(Proprioception(time=0.01 * i, imu_quat=quat))
    assert st is FallStatus.FALLEN and det.side == side


def test_a_fallen_robot_counts_as_up_again_only_after_standing_for_half_a_second():
    det = FallDetector()
    t = 0.0
    for _ in range(40):
        t += 0.01
        det.update(Proprioception(time=t, imu_quat=LYING_ON_BACK))
    assert det.status is FallStatus.FALLEN
    half = math.radians(30.0) / 2  # half-way up: still 30 deg, above the 25 deg upright line
    for _ in range(100):
        t += 0.01
        det.update(Proprioception(time=t, imu_quat=np.array([math.cos(half), 0.0, math.sin(half), 0.0])))
    assert det.status is FallStatus.FALLEN
    upright = []
    for _ in range(80):
        t += 0.01
        upright.append(det.update(Proprioception(time=t)))
    assert upright[40] is FallStatus.FALLEN  # 0.4 s up: not yet
    assert upright[-1] is FallStatus.UPRIGHT and det.falls == 1  # standing is not a second fall


def test_a_stumble_caught_under_the_falling_tilt_is_no_fall():
    det = FallDetector()
    a = math.radians(35.0) / 2
    for i in range(100):
        assert det.update(Proprioception(time=0.01 * i, imu_quat=np.array([math.cos(a), 0.0, math.sin(a), 0.0]))) is (
            FallStatus.UPRIGHT
        )
    assert det.falls == 0
