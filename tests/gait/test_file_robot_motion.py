"""The motion layer drives a robot loaded from a model file (issue 16): the second humanoid
(1.3x legs, heavier, larger feet, stronger servos) walks and turns with the walk rescaled to it."""

import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "robot_models"))
from humanoid_urdf import second_humanoid, write_second_team  # noqa: E402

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


@pytest.fixture(scope="module")
def second_team_robot(tmp_path_factory):
    """The second humanoid as its team fields it: with the kick and get-up tunings found for it."""
    from matches.play.robot_section import load_robot_config

    section = load_robot_config(write_second_team(str(tmp_path_factory.mktemp("team"))))
    return DrillRobot(section.robot(), section.manager_config(), "second humanoid")


@pytest.mark.parametrize("seed", [0, 1])
def test_the_second_humanoid_kicks_forward_at_least_0_6_m_and_stays_up(second_team_robot, seed):
    out = run_drill("kick", seed, {"kick": "forward_right"}, robot=second_team_robot)
    assert not out["fell"] and out["ball_forward_m"] >= 0.6
    assert abs(out["ball_direction_error_deg"]) <= 10


@pytest.mark.parametrize("side", ["front", "back"])
def test_the_second_humanoid_gets_up_from_the_front_and_the_back(second_team_robot, side):
    out = run_drill("getup", 0, {"side": side}, robot=second_team_robot)
    assert out["success"], out


def test_the_second_humanoid_has_no_side_kick(second_team_robot):
    with pytest.raises(ValueError, match="unknown kick 'side_left'"):
        run_drill("kick", 0, {"kick": "side_left"}, robot=second_team_robot)
