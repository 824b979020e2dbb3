"""The learning environments (matches/learn): the PettingZoo and Gymnasium APIs, determinism,
clear option errors. Oracle perception and short matches keep them quick."""

import warnings

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

import gymnasium  # noqa: E402

import matches.learn as learn  # noqa: E402
from behaviors.soccer.observation import INDEX, OBSERVATION_NAMES  # noqa: E402
from matches.learn.policies import RandomPolicy  # noqa: E402

#: Half a second of READY and of SET: the first decision comes 1 s into the match.
QUICK = dict(perception="oracle", ready_seconds=0.5, set_seconds=0.5)


def test_parallel_env_passes_pettingzoo_parallel_api_test():
    from pettingzoo.test import parallel_api_test

    env = learn.parallel_env(seconds=2.5, **QUICK)
    try:
        assert env.possible_agents == ["home_1", "home_2", "home_3", "away_1", "away_2", "away_3"]
        parallel_api_test(env, num_cycles=15)
        obs, _ = env.reset(seed=4)
        assert all(obs[a] in env.observation_space(a) for a in env.agents)
    finally:
        env.close()


def test_gym_env_passes_gymnasium_check_env():
    from gymnasium.utils.env_checker import check_env

    env = learn.gym_env(seconds=2.5, **QUICK)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*symmetric and normalized.*")  # gait in m/s, rad/s
            check_env(env, skip_render_check=True)
    finally:
        env.close()


def _rollout(seed: int, steps: int) -> tuple[list, list]:
    env = learn.parallel_env(seconds=3.0, **QUICK)
    agents = env.possible_agents
    policies = {a: RandomPolicy(env.action_space(a), seed=k) for k, a in enumerate(agents)}
    try:
        obs, _ = env.reset(seed=seed)
        seen, rewards = [obs], []
        for _ in range(steps):
            obs, rew, term, trunc, _ = env.step({a: policies[a](obs[a]) for a in env.agents})
            seen.append(obs)
            rewards.append(rew)
            if not env.agents:
                break
        return seen, rewards
    finally:
        env.close()


def _first_difference(first: list, second: list) -> str | None:
    """Where two rollouts' observations part first: the step, the robot and the entries by name
    (so an intermittent failure says what to trace), or None when they agree."""
    for step, (a, b) in enumerate(zip(first, second)):
        if a.keys() != b.keys():
            return f"step {step}: agents {sorted(a)} against {sorted(b)}"
        for agent in a:
            differ = np.flatnonzero(a[agent] != b[agent])
            if differ.size:
                entries = ", ".join(f"{OBSERVATION_NAMES[i]} {a[agent][i]!r} vs {b[agent][i]!r}" for i in differ[:6])
                return f"step {step}, {agent}: {differ.size} entries differ: {entries}"
    return None


def test_the_same_seed_and_actions_give_the_same_observations_and_rewards():
    first, second = _rollout(7, 40), _rollout(7, 40)
    assert len(first[0]) == len(second[0]) == 41
    assert _first_difference(first[0], second[0]) is None
    assert first[1] == second[1]
    other = _rollout(8, 40)[0]
    assert any(not np.array_equal(a[k], b[k]) for a, b in zip(first[0], other) for k in a)  # the seed matters


def test_registered_with_gymnasium_one_robot_observes_its_beliefs_and_renders():
    env = gymnasium.make(learn.GYM_ID, seconds=2.5, controlled="away_2", render_mode="rgb_array", **QUICK)
    try:
        obs, info = env.reset(seed=1)
        assert obs.shape == (len(OBSERVATION_NAMES),) and info["team"] == "away" and info["phase"] == "PLAYING"
        # away_2 starts in its own half facing the ball at the centre: in its field frame (x toward
        # the goal it attacks) it stands at x < 0 and believes the ball in front of it.
        assert obs[INDEX["pose_x_field"]] < 0 and obs[INDEX["phase_playing"]] == 1.0
        assert obs[INDEX["ball_known"]] == 1.0 and obs[INDEX["ball_x_robot"]] > 0
        obs, reward, terminated, truncated, info = env.step({"gait": (0.1, 0.0, 0.0), "kick": 0, "head": (0.0, 0.4)})
        assert reward == 0.0 and not terminated and not truncated
        frame = env.render()
        assert frame.shape == (540, 960, 3) and frame.dtype == np.uint8 and frame.std() > 5
    finally:
        env.close()


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(controlled=("home_9",)), r"unknown robot 'home_9' in controlled: this match has home_1, home_2"),
        (dict(perception="xray"), r"unknown perception mode 'xray': pass perception= one of 'camera'"),
        (dict(seconds=-5), r"seconds is the match length .* positive number \(e.g. seconds=60\), got -5"),
        (dict(seconds=1.0), r"leaves no play after READY"),
        (dict(decision_hz=500), r"decision_hz must be in \(0, 100\]"),
        (dict(perceptoin="oracle"), r"unknown option 'perceptoin'; options: perception, seconds"),
    ],
)
def test_bad_options_are_clear_errors(options, message):
    with pytest.raises(ValueError, match=message):
        learn.parallel_env(**options)


def test_the_gym_env_controls_exactly_one_robot():
    with pytest.raises(ValueError, match="controls one robot"):
        learn.gym_env(controlled=("home_1", "home_2"))


def test_without_hsm_outside_play_the_policy_decides_from_the_first_tick_of_ready():
    env = learn.gym_env(seconds=2.5, hsm_outside_play=False, decision_hz=25, **QUICK)
    try:
        obs, info = env.reset(seed=2)
        # the first snapshot is tick 0's, taken before the referee called READY at the end of it
        assert info["phase"] == "READY" and info["in_control"] and obs[INDEX["phase_initial"]] == 1.0
        obs, _, _, _, info = env.step({"gait": (0.0, 0.0, 0.0), "kick": 0, "head": (0.0, 0.3)})
        assert info["sim_time"] == pytest.approx(0.01 + 0.04)  # one decision: 4 control ticks at 25 Hz
    finally:
        env.close()
