"""A team of robots loaded from a model file plays the built-in team (issue 16): a team file
names the model, the world, the gait and perception take it, and the match runs without a fault."""

import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "robot_models"))
from humanoid_urdf import write_second_team  # noqa: E402

from matches.cli import main  # noqa: E402


def test_a_team_of_file_robots_plays_the_built_in_team_without_a_fault(tmp_path, capsys):
    team = write_second_team(str(tmp_path))
    out = tmp_path / "match"
    args = ["match", "--home", team, "--seconds", "20", "--seed", "3", "--perception", "camera"]
    assert main([*args, "--out", str(out), "--no-rerun"]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["config"]["home"]["robot_model"].endswith("kid_description/urdf/robot.urdf")
    assert result["config"]["away"]["robot_model"] == "built-in"
    home = {name: r for name, r in result["robots"].items() if r["team"] == "home"}
    assert len(home) == 3 and all(not r["faults"] and not r["removed"] for r in home.values())
    # They walked to their kick-off places on what they saw (camera perception), and to the ball.
    assert sum(r["distance_walked_m"] for r in home.values()) > 2.0
