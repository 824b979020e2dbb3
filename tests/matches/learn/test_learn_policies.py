"""Policies in the environments and in a match: the scripted walk to the ball touches it, a
random policy plays a whole 60 s episode, and a team whose Attacker approaches the ball with a
PolicyBehavior scores against a team that stands still (oracle here; camera figures:
tests/benchmarks/bench_learn.py score, docs/performance.md)."""

import math
import os

import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

import matches.learn as learn  # noqa: E402
from matches.learn.policies import RandomPolicy, walk_to_ball  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def _touches_the_ball(env, seed: int) -> bool:
    """Plays the scripted policy until home_2 touches the ball (or the 60 s episode ends)."""
    obs, info = env.reset(seed=seed)
    while True:
        obs, _, terminated, truncated, info = env.step(walk_to_ball(obs))
        if info["ball_touches"] > 0:
            return True
        if terminated or truncated:
            return False


def test_the_scripted_policy_touches_the_ball_in_at_least_8_of_10_seeds():
    env = learn.gym_env(perception="oracle", seconds=60, ready_seconds=0.5, set_seconds=0.5)
    try:
        touched = [seed for seed in range(10) if _touches_the_ball(env, seed)]
    finally:
        env.close()
    print("touched in seeds", touched)
    assert len(touched) >= 8, touched


def test_a_random_policy_plays_a_whole_60_s_episode():
    env = learn.gym_env(perception="oracle", seconds=60, end_on_goal=False, ball_progress=0.1, decision_hz=10)
    policy = RandomPolicy(env.action_space, seed=3)
    try:
        obs, info = env.reset(seed=3)
        steps, total = 0, 0.0
        while True:
            obs, reward, terminated, truncated, info = env.step(policy(obs))
            steps, total = steps + 1, total + reward
            assert obs in env.observation_space and math.isfinite(reward)
            if terminated or truncated:
                break
    finally:
        env.close()
    assert truncated and not terminated and info["sim_time"] == pytest.approx(60.0, abs=0.05)
    # 10 decisions per second of play; none in READY, SET or a penalty (the HSM's)
    assert 250 <= steps <= 581


def test_an_attacker_approaching_with_a_policy_behavior_scores_against_a_standing_team():
    from matches.play.match import MatchSetup, run_match
    from matches.play.team_file import TeamFile, load_team_file

    setup = MatchSetup(
        seconds=180,
        seed=1,
        perception="oracle",
        rerun=False,
        home=load_team_file(os.path.join(ROOT, "docs", "examples", "policy_attacker.toml")),
        away=TeamFile(brain="stand"),
    )
    states = set()

    def stop(runner) -> bool:
        for slot in runner.slots.values():
            if slot.team == "home" and slot.last_tick is not None:
                states.update(slot.last_tick.states)
        return runner.referee.score["home"] > 0

    result = run_match(setup, stop_when=stop)
    assert result["score"]["home"] == 1, result["score"]
    assert "WalkToBallPolicy" in states  # the policy did the approaching
