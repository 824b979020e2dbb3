"""Team TOML files: strict keys, VA fusion overrides, the guide's example team, hsm-graph."""

import os
import subprocess
import sys

import pytest

from behaviors import HierarchyError
from behaviors.soccer import SoccerSensors, TeamConfig, build_soccer_robot

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLES = os.path.join(ROOT, "docs", "examples")


def write(tmp_path, text):
    p = tmp_path / "team.toml"
    p.write_text(text)
    return str(p)


def test_unknown_key_names_section_and_known_keys(tmp_path):
    with pytest.raises(ValueError) as err:
        TeamConfig.load(write(tmp_path, "[attacker]\nclose_entr = 0.5\n"))
    msg = str(err.value)
    assert "unknown key 'close_entr' in [attacker]" in msg and "close_enter" in msg


def test_unknown_section_and_bad_type(tmp_path):
    with pytest.raises(ValueError, match=r"unknown section \[atacker\]"):
        TeamConfig.load(write(tmp_path, "[atacker]\nx = 1\n"))
    with pytest.raises(ValueError, match=r"\[gait\] max_forward must be a number"):
        TeamConfig.load(write(tmp_path, "[gait]\nmax_forward = 'fast'\n"))


def test_values_reach_the_behaviors(tmp_path):
    cfg = TeamConfig.load(write(tmp_path, "[attacker]\nclose_enter = 0.33\n[gait]\nmax_forward = 0.1\n"))
    robot = build_soccer_robot(cfg)
    assert robot.hsm.behaviors["Attacker"].params["close_enter"] == 0.33
    assert robot.hsm.behaviors["WalkToBall"].params["max_forward"] == 0.1


def test_fusion_override_changes_the_va(tmp_path):
    robot = build_soccer_robot(write(tmp_path, '[actuators.gait]\nfusion = { type = "priority" }\n'))
    assert robot.hsm.actuators["gait"].fusion.kind == "priority"
    with pytest.raises(HierarchyError, match="unknown fusion"):
        build_soccer_robot(write(tmp_path, '[actuators.gait]\nfusion = { type = "averaging" }\n'))
    with pytest.raises(HierarchyError, match="no virtual actuator 'legs'"):
        build_soccer_robot(write(tmp_path, '[actuators.legs]\nfusion = "priority"\n'))


def test_guide_example_team_loads_ticks_and_shoots_early():
    """The worked example of docs/researcher-guide.md: plugin behavior + fusion change."""
    from behaviors.soccer import BallBelief, PoseBelief, RobotId

    robot = build_soccer_robot(os.path.join(EXAMPLES, "long_shot.toml"))
    assert "ShootFromDistance" in robot.hsm.behaviors
    assert robot.hsm.actuators["gait"].fusion.kind == "priority"
    # ball in forward_left's region, goal 2 m ahead but 10 deg off, an opponent near enough that
    # nobody dribbles: the default team keeps lining up (not within align_enter_deg), the
    # example's ShootFromDistance already votes to kick.
    import math
    from behaviors.soccer import Obstacle

    def s(t):
        return SoccerSensors(
            now=t,
            me=RobotId("home_2", "home", 2),
            ball=BallBelief(True, 1.0, (0.15, 0.05), seconds_since_seen=0.0),
            pose=PoseBelief(2.5, 0.0, math.radians(-10), 0.9),
            obstacles=(Obstacle((0.6, 0.9), team_is_mine=False),),
        )

    default = build_soccer_robot()
    kicks_ex, kicks_def = [], []
    for i in range(6):
        c = robot.tick(s(i * 0.05), i * 0.05)
        kicks_ex.append(c.kick)
        kicks_def.append(default.tick(s(i * 0.05), i * 0.05).kick)
    assert c.result.state_of("Attacker") == "LineUp"
    assert "forward_left" in kicks_ex and set(kicks_def) == {None}


def test_example_plugin_rejects_unknown_plugin_keys(tmp_path):
    text = open(os.path.join(EXAMPLES, "long_shot.toml")).read().replace("max_range", "max_rnage")
    p = tmp_path / "t.toml"
    p.write_text(
        text.replace(
            'plugin = "shoot_from_distance.py"', f'plugin = "{os.path.join(EXAMPLES, "shoot_from_distance.py")}"'
        )
    )
    with pytest.raises(ValueError, match="unknown key 'max_rnage' in \\[plugin\\]"):
        build_soccer_robot(str(p))


@pytest.mark.parametrize("fmt,marker", [("text", "Attacker"), ("dot", "digraph HSM"), ("mermaid", "flowchart TD")])
def test_hsm_graph_prints_the_whole_hierarchy(fmt, marker):
    out = subprocess.run(
        [sys.executable, "-m", "matches.cli", "hsm-graph", "--format", fmt],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert marker in out.stdout
    for name in (
        "Game",
        "Team",
        "Attacker",
        "Supporter",
        "Defender",
        "Goalie",
        "WalkToBall",
        "TrackBall",
        "AvoidObstacle",
        "SearchBall",
        "LineUpForKick",
        "KickBall",
    ):
        assert name in out.stdout, name


def test_hsm_graph_of_the_example_team_shows_the_new_behavior_in_lineup():
    out = subprocess.run(
        [sys.executable, "-m", "matches.cli", "hsm-graph", "--team", os.path.join(EXAMPLES, "long_shot.toml")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "gait (priority)" in text
    lineup = text.index("state LineUp", text.index("  Attacker"))
    assert text.index("ShootFromDistance") > lineup
