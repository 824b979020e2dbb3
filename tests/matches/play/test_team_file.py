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
