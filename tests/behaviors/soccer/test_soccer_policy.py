"""PolicyBehavior: a callable observation -> action as a behavior, and a team TOML's [policies]."""

import os

import pytest

from behaviors import HSM, Behavior, Command, ControlState, Policy
from behaviors.soccer import BallBelief, PolicyBehavior, SoccerSensors, TeamConfig, actuator_set, build_soccer_robot
from behaviors.soccer.observation import INDEX, OBSERVATION, observe
from behaviors.soccer.policy import decode_action
from behaviors.soccer.sensors import DEFAULT_KICKS

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
EXAMPLE = os.path.join(ROOT, "docs", "examples", "policy_attacker.toml")


def _fused(policy, *siblings):
    root = Behavior("Root", [ControlState("Play", activates=[PolicyBehavior(policy), *siblings])])
    return HSM(root, actuator_set()).tick(SoccerSensors(), 0.0).commands


def test_the_observation_has_one_value_per_named_entry_within_its_bounds():
    s = SoccerSensors(ball=BallBelief(seen_recently=True, confidence=0.9, position_robot=(30.0, -0.2)))
    obs = observe(s)
    assert len(obs) == len(OBSERVATION) == len(INDEX)
    assert all(e.low <= v <= e.high for v, e in zip(obs, OBSERVATION))
    assert obs[INDEX["ball_known"]] == 1.0 and obs[INDEX["ball_y_robot"]] == -0.2
    assert obs[INDEX["ball_x_robot"]] == OBSERVATION[INDEX["ball_x_robot"]].high  # clipped


def test_gait_is_superposed_with_siblings_kick_voted_head_by_priority():
    seen = []

    def policy(obs):
        seen.append(obs)
        return {"gait": (0.1, 0.0, 0.2), "kick": 2, "head": (0.4, 0.5)}

    avoid = Behavior.leaf("AvoidObstacle", {"gait": Policy(lambda s, c: (0.0, 0.05, 0.0), priority=1.0)})
    track = Behavior.leaf("TrackBall", {"head": lambda s, c: Command((0.0, 0.2), priority=2.0)})
    out = _fused(policy, avoid, track)
    assert out["gait"] == pytest.approx((0.1, 0.05, 0.2))
    assert out["kick"] == DEFAULT_KICKS[1].name  # 2: the second of the robot's kicks
    assert tuple(out["head"]) == pytest.approx((0.4, 0.5))  # the policy outranks TrackBall
    assert len(seen) == 1 and len(seen[0]) == len(OBSERVATION)


def test_missing_keys_abstain_and_bad_actions_are_clear_errors():
    out = _fused(lambda obs: {"gait": (0.05, 0.0, 0.0)})
    assert out["kick"] is None and tuple(out["head"]) == (0.0, 0.3)  # the VAs' defaults
    with pytest.raises(ValueError, match="unknown kick 'scissor'"):
        decode_action({"kick": "scissor"}, DEFAULT_KICKS)
    with pytest.raises(ValueError, match=r"0 \(none\) or 1..4"):
        decode_action({"kick": 9}, DEFAULT_KICKS)
    with pytest.raises(ValueError, match="gait .* 3 finite numbers"):
        decode_action({"gait": (0.1, float("nan"), 0.0)}, DEFAULT_KICKS)
    with pytest.raises(ValueError, match="unknown action key 'legs'"):
        decode_action({"legs": 1}, DEFAULT_KICKS)
    with pytest.raises(TypeError, match="needs a callable"):
        PolicyBehavior("not a policy")


def test_the_example_team_plays_the_policy_in_the_attackers_approach_only():
    robot = build_soccer_robot(EXAMPLE)
    attacker = robot.hsm.behaviors["Attacker"]
    assert "WalkToBallPolicy" in attacker.state("ApproachBall").activates
    assert "WalkToBall" not in attacker.state("ApproachBall").activates
    assert "WalkToBall" in robot.hsm.behaviors["ClearBall"].state("Approach").activates  # untouched


def _team(tmp_path, text):
    p = tmp_path / "team.toml"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize(
    "text, message",
    [
        ('[policies]\nWalkToBall = "m:f"\n', "is not 'Behavior.State.SubBehavior'"),
        ('[policies]\n"Attacker.ApproachBall.WalkToBall" = "no_colon"\n', "is not 'module:callable'"),
        (
            '[policies]\n"Atacker.ApproachBall.WalkToBall" = "matches.learn.policies:walk_to_ball"\n',
            "no behavior 'Atacker'",
        ),
        (
            '[policies]\n"Attacker.Approach.WalkToBall" = "matches.learn.policies:walk_to_ball"\n',
            "has no state 'Approach'; its states: SearchBall, ApproachBall",
        ),
        (
            '[policies]\n"Attacker.ApproachBall.Dribble" = "matches.learn.policies:walk_to_ball"\n',
            "does not activate 'Dribble'; it activates WalkToBall, TrackBall, AvoidObstacle",
        ),
        (
            '[policies]\n"Attacker.ApproachBall.WalkToBall" = "matches.learn.policies:nothing"\n',
            "has no callable 'nothing'",
        ),
        ('[policies]\n"Attacker.ApproachBall.WalkToBall" = "no_such_module_x:f"\n', "cannot import"),
    ],
)
def test_bad_policies_entries_name_the_problem(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        build_soccer_robot(TeamConfig.load(_team(tmp_path, text)))


def test_a_nested_table_and_a_policy_file_next_to_the_toml(tmp_path):
    (tmp_path / "mine.py").write_text("def act(obs):\n    return {'gait': (0.1, 0.0, 0.0)}\n")
    robot = build_soccer_robot(_team(tmp_path, '[policies.Attacker.Dribble]\nDribbleBall = "mine.py:act"\n'))
    assert "DribbleBallPolicy" in robot.hsm.behaviors["Attacker"].state("Dribble").activates
