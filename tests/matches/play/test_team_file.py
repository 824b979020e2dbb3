"""Team files: a mistake names the key and the fix, before any match starts."""

import pytest

from gait import GaitLimits
from matches.play.team_file import load_team_file


def test_a_lineup_key_outside_its_table_says_where_it_belongs(tmp_path):
    team = tmp_path / "stand.toml"
    team.write_text('brain = "stand"\n')
    with pytest.raises(ValueError, match=r"'brain' belongs in the \[lineup\] table"):
        load_team_file(str(team))


def test_a_team_may_walk_slower_than_the_robot_but_not_faster(tmp_path):
    team = tmp_path / "team.toml"
    team.write_text("[gait]\nmax_turn = 0.5\nmax_side = 0.05\n")
    assert load_team_file(str(team)).behavior.gait.max_turn == 0.5
    beyond = GaitLimits().max_wz + 0.2
    team.write_text(f"[gait]\nmax_turn = {beyond}\n")
    with pytest.raises(ValueError, match=r"\[gait\] max_turn = .* beyond what the robot walks"):
        load_team_file(str(team))


def test_a_team_s_robot_comes_from_its_model_file_relative_to_the_toml(tmp_path):
    team = tmp_path / "team.toml"
    team.write_text('[robot]\nmodel = "robots/kid.urdf"\n[robot.servo]\nstall_torque = 3.1\ndamping = 0.5\n')
    section = load_team_file(str(team)).robot
    assert section.model == str(tmp_path / "robots" / "kid.urdf")
    servo = section.actuator()
    assert servo.torque_limit == 3.1 and servo.damping == pytest.approx(0.5)
    with pytest.raises(ValueError, match=r"robot model .*kid.urdf' does not exist"):
        section.robot()


@pytest.mark.parametrize(
    "text, message",
    [
        ('[robot]\nmodl = "a.urdf"\n', r"unknown key 'modl' in \[robot\]; known keys: model"),
        ("[robot.servo]\nstall = 2\n", r"unknown key 'stall' in \[robot.servo\]; known keys: stall_torque"),
        ("[robot.servo]\nno_load_speed = 5\ndamping = 0.4\n", "give no_load_speed or damping, not both"),
        ("[robot.walk]\ncom_height = -1\n", r"\[robot.walk\] com_height must be a positive number"),
    ],
)
def test_a_robot_table_mistake_names_the_key(tmp_path, text, message):
    team = tmp_path / "team.toml"
    team.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_team_file(str(team))


def test_a_team_without_a_robot_table_fields_the_built_in_robot():
    from robot_models import DARWIN_OP

    assert load_team_file(None).robot.robot() is DARWIN_OP


def test_a_robot_camera_s_resolution_sets_its_aspect_and_a_conflicting_aspect_is_refused(tmp_path):
    team = tmp_path / "team.toml"
    team.write_text("[robot.camera]\nwidth = 400\nheight = 200\nhorizontal_fov_deg = 70\n")
    section = load_team_file(str(team)).robot
    assert (section.camera_config().width, section.camera_config().height) == (400, 200)
    assert section.camera_spec().aspect == pytest.approx(2.0) and section.camera_spec().horizontal_fov_deg == 70
    team.write_text("[robot.camera]\nwidth = 400\nheight = 200\naspect = 1.3333\n")
    with pytest.raises(ValueError, match="aspect 1.3333 is not width / height"):
        load_team_file(str(team)).robot.camera_spec()


def test_a_team_s_sensors_are_its_own_unless_it_says_off(tmp_path):
    assert load_team_file(None).sensors.enabled and load_team_file(None).describe()["sensors"] == "on"
    team = tmp_path / "team.toml"
    team.write_text("[lineup]\nrobots = 3\n")
    assert load_team_file(str(team)).sensors.enabled
    team.write_text('[sensors]\nnoise = "off"\n')
    assert not load_team_file(str(team)).sensors.enabled
    assert load_team_file(str(team)).describe()["sensors"] == "off"
    team.write_text('[sensors]\nnoise = "some"\n')
    with pytest.raises(ValueError, match=r'\[sensors\] noise must be "on" or "off"'):
        load_team_file(str(team))
