"""The motion layer drives a robot loaded from a model file (issue 16): the second humanoid
(1.3x legs, heavier, larger feet, stronger servos) walks and turns with the walk rescaled to it."""

import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "robot_models"))
from humanoid_urdf import second_humanoid  # noqa: E402

from gait.derived import manager_config_for, scale_of, walk_config_for  # noqa: E402
from gait.drills import DrillRobot, run_drill  # noqa: E402
from gait.walk import WalkConfig  # noqa: E402
from robot_models import DARWIN_OP, ActuatorSpec  # noqa: E402
from robot_models.file_robot import load_file_robot  # noqa: E402

SECOND_SERVO = ActuatorSpec(torque_limit=3.1, no_load_speed=6.2)


@pytest.fixture(scope="module")
def second(tmp_path_factory):
    robot = load_file_robot(second_humanoid(str(tmp_path_factory.mktemp("second"))), servo=SECOND_SERVO)
    return DrillRobot(robot, manager_config_for(robot), "second humanoid")


def test_the_built_in_robot_keeps_its_tuned_walk():
    assert walk_config_for(DARWIN_OP) == WalkConfig()


def test_a_longer_legged_robot_walks_higher_and_slower_stepping(second):
    scale = scale_of(second.model)
    assert scale.length > 1.2 and scale.com > 1.1
    walk = second.config.walk
    assert walk.com_height == pytest.approx(WalkConfig().com_height * scale.com)
    assert walk.single_support_duration > WalkConfig().single_support_duration


@pytest.mark.parametrize("seed", [0, 1])
def test_the_second_humanoid_walks_forward_without_falling(second, seed):
    out = run_drill("walk", seed, {"vx": 0.12, "duration": 10.0}, robot=second)
    assert out["robot"] == "second humanoid"
    assert out["falls"] == 0
    assert out["speed_mps"] >= 0.10


def test_the_second_humanoid_turns_on_the_spot(second):
    out = run_drill("turn", 0, {"wz": 0.8, "duration": 8.0}, robot=second)
    assert out["falls"] == 0
    assert abs(out["yaw_rate_rps"]) >= 0.6
