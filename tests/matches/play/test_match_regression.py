"""Regression matches: whole matches through the runner, referee, agents and outputs."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from matches.play.match import MatchSetup, run_match
from matches.recording.video import probe_video
from matches.play.results import without_machine_figures
from matches.play.team_file import TeamFile

STAND = TeamFile(brain="stand")
#: Short phases: READY 1 s, SET 1 s, then PLAYING; the kick-off protection lasts 10 s.
QUICK = dict(ready_seconds=1.0, set_seconds=1.0)


def _teleport_ball_once(at: float, xyz, vel=(0.0, 0.0, 0.0)):
    done = []

    def hook(runner) -> bool:
        if not done and runner.data.time >= at:
            d, q, v = runner.data, runner.ball_qpos, runner.ball_qvel
            d.qpos[q : q + 3] = xyz
            d.qvel[v : v + 3] = vel
            d.qvel[v + 3 : v + 6] = 0
            done.append(True)
        return False

    return hook


def test_goal_is_counted_exactly_once_when_the_ball_is_put_over_the_line(tmp_path):
    setup = MatchSetup(
        seconds=20, seed=1, out_dir=str(tmp_path), perception="oracle", rerun=False, home=STAND, away=STAND, **QUICK
    )
    result = run_match(setup, stop_when=_teleport_ball_once(13.0, (4.5 + 0.2, 0.3, 0.0725)))
    assert result["score"] == {"home": 1, "away": 0}
    assert len(result["goals"]) == 1 and result["goals"][0]["team"] == "home"
    on_disk = json.loads((tmp_path / "result.json").read_text())
    assert on_disk["score"] == {"home": 1, "away": 0}
    phases = [e["phase"] for e in result["events"] if e["kind"] == "phase"]
    assert phases[:3] == ["READY", "SET", "PLAYING"] and "READY" in phases[3:]  # kick-off again


def test_ball_out_over_the_touch_line_is_placed_back_for_a_throw_in():
    placed = []

    def hook(runner) -> bool:
        t = runner.data.time
        if 13.0 <= t < 13.02:
            d, q, v = runner.data, runner.ball_qpos, runner.ball_qvel
            d.qpos[q : q + 3] = (1.0, 3.0 + 0.2, 0.0725)
            d.qvel[v : v + 6] = 0
        if t > 13.5 and not placed:
            placed.append(runner.data.xpos[runner.ball_body].copy())
        return False

    result = run_match(
        MatchSetup(seconds=14, seed=2, perception="oracle", rerun=False, home=STAND, away=STAND, **QUICK),
        stop_when=hook,
    )
    restarts = [e for e in result["events"] if e["kind"] == "restart"]
    assert restarts and restarts[0]["set_play"] == "THROW_IN"
    assert placed[0][:2] == pytest.approx([1.0, 3.0], abs=0.05)  # on the touch line, inside the field


def test_same_seed_gives_the_same_result():
    setup = MatchSetup(seconds=8, seed=5, perception="noisy-oracle", rerun=False, **QUICK)
    first, second = run_match(setup), run_match(setup)
    assert without_machine_figures(first) == without_machine_figures(second)
    assert "behavior_cpu_ms_per_tick" in json.dumps(first)  # the strip hides a real field, not a typo
    assert any(r["distance_walked_m"] > 0.2 for r in first["robots"].values())  # they did play


class _RaisingBrain:
    def tick(self, sensors, now):
        raise RuntimeError("behavior bug for the test")


def test_a_robot_whose_behavior_raises_is_removed_and_the_match_completes(tmp_path):
    def break_home_2(runner) -> bool:
        if runner.data.time >= 3.0 and not isinstance(runner.slots["home_2"].agent.brain, _RaisingBrain):
            runner.slots["home_2"].agent.brain = _RaisingBrain()
        return False

    result = run_match(
        MatchSetup(seconds=8, seed=3, out_dir=str(tmp_path), perception="oracle", rerun=False, **QUICK),
        stop_when=break_home_2,
    )
    assert result["sim_seconds"] == pytest.approx(8.0, abs=0.02)
    robot = result["robots"]["home_2"]
    assert robot["removed"] and "RuntimeError: behavior bug for the test" in robot["faults"][0]
    assert any(e["kind"] == "fault" and e["robot"] == "home_2" for e in result["events"])
    others = [r for name, r in result["robots"].items() if name != "home_2"]
    assert not any(r["removed"] for r in others)


def test_a_physics_blow_up_in_one_robot_resets_it_and_the_match_completes():
    broken = []

    def blow_up_away_3(runner) -> bool:
        if runner.data.time >= 3.0 and not broken:
            runner.data.qvel[runner.slots["away_3"].slices.qvel[8]] = float("nan")
            broken.append(True)
        return False

    result = run_match(
        MatchSetup(seconds=6, seed=4, perception="oracle", rerun=False, **QUICK), stop_when=blow_up_away_3
    )
    assert result["sim_seconds"] == pytest.approx(6.0, abs=0.02)
    faults = result["robots"]["away_3"]["faults"]
    assert faults and "blow-up" in faults[0]
    assert not result["robots"]["away_3"]["removed"]
    assert sum(1 for e in result["events"] if e["kind"] == "fault") == 1


def _start_match(out, seconds=120):
    env = dict(os.environ, MUJOCO_GL="egl")
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "matches.cli",
            "match",
            "--seconds",
            str(seconds),
            "--seed",
            "1",
            "--out",
            str(out),
            "--perception",
            "oracle",
            "--video",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )


def _wait_for_video_worker(out, timeout=120.0):
    """The match's video worker (its own process) ends after the match: after a kill, once it
    sees the match gone and has rendered what the log holds."""
    start = time.time()
    while True:
        workers = []
        for pid in os.listdir("/proc"):
            try:
                cmdline = open(f"/proc/{pid}/cmdline", "rb").read().decode(errors="replace")
            except (OSError, ValueError):
                continue
            if "video_worker" in cmdline and str(out) in cmdline:
                workers.append(pid)
        if not workers:
            return
        if time.time() - start > timeout:
            raise AssertionError(f"the video worker is still running {timeout:.0f} s after its match stopped")
        time.sleep(0.5)


def _wait_for(path, timeout=240.0):
    start = time.time()
    while not os.path.exists(path):
        if time.time() - start > timeout:
            raise AssertionError(f"{path} never appeared")
        time.sleep(0.5)


@pytest.mark.parametrize("how", ["SIGINT", "SIGKILL"])
def test_ctrl_c_or_kill_leaves_a_valid_partial_result_and_a_playable_video(tmp_path, how):
    proc = _start_match(tmp_path)
    try:
        _wait_for(tmp_path / "result.json")  # the first checkpoint: 5 simulated seconds
        time.sleep(2.0)
        proc.send_signal(signal.SIGINT if how == "SIGINT" else signal.SIGKILL)
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["partial"] is True
    assert 4.9 <= result["sim_seconds"] < 120
    if how == "SIGINT":
        assert result["interrupted"] == "interrupted (SIGINT)"
    _wait_for_video_worker(tmp_path)
    video = probe_video(str(tmp_path / "match.mp4"))
    assert video["codec"] == "h264" and video["frames"] >= 100  # at 25 fps: 4 s or more of play


def test_match_writes_video_recording_and_result(tmp_path):
    from matches.cli import main

    code = main(["match", "--seconds", "4", "--seed", "2", "--out", str(tmp_path), "--video"])
    assert code == 0
    result = json.loads((tmp_path / "result.json").read_text())
    for key in ("score", "goals", "robots", "sim_seconds", "wall_seconds", "real_time_factor", "seed", "config"):
        assert key in result
    assert result["config"]["perception"] == "camera"
    robot = result["robots"]["home_2"]
    for key in (
        "falls",
        "distance_walked_m",
        "kicks",
        "ball_touches",
        "time_per_role_s",
        "time_per_state_s",
        "state_transitions",
        "flip_flops",
    ):
        assert key in robot
    video = probe_video(str(tmp_path / "match.mp4"))
    assert video["codec"] == "h264" and (video["width"], video["height"]) == (960, 540)
    assert abs(video["frames"] - 25 * result["sim_seconds"]) <= 1  # 25 fps, the whole match
    rrd = tmp_path / "match.rrd"
    assert rrd.stat().st_size > 10_000
    stats = subprocess.run(
        [os.path.join(os.path.dirname(sys.executable), "rerun"), "rrd", "stats", str(rrd)],
        capture_output=True,
        text=True,
    )
    assert stats.returncode == 0, stats.stderr


def _score_against_stand_still(seed: int) -> dict:
    os.environ.setdefault("MUJOCO_GL", "egl")
    setup = MatchSetup(seconds=180, seed=seed, perception="camera", rerun=False, away=STAND)
    result = run_match(setup, stop_when=lambda runner: runner.referee.score["home"] > 0)
    return {"seed": seed, "scored": result["score"]["home"] > 0, "t": result["sim_seconds"]}


def _seeds_that_score(play, seeds: list[int], needed: int) -> list[dict]:
    """`play(seed)` (a dict with "scored") for seeds in order, two at a time in processes of their
    own (the CI box has two cores), until the verdict "at least `needed` score" is in.

    Deterministic (same seeds, same results, whichever process plays which). A seed is started
    only while the ones in play could not decide the verdict by themselves: when the first
    `needed` all score, the rest are never played.
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    seeds = list(seeds)
    allowed_misses = len(seeds) - needed
    outcomes: list[dict] = []
    playing: set = set()
    # spawn, not fork: this process already holds EGL contexts and rerun threads, which a forked
    # child inherits in a broken state (it hangs).
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as pool:
        while True:
            scored = sum(o["scored"] for o in outcomes)
            undecided = scored < needed and len(outcomes) - scored <= allowed_misses
            while undecided and seeds and len(playing) < 2 and scored + len(playing) < needed:
                playing.add(pool.submit(play, seeds.pop(0)))
            if not playing:
                break
            done, playing = wait(playing, return_when=FIRST_COMPLETED)
            outcomes += [f.result() for f in done]
    return sorted(outcomes, key=lambda o: o["seed"])


STAND_STILL_SEEDS, STAND_STILL_NEEDED = range(1, 6), 4


def test_our_team_scores_against_a_team_that_stands_still():
    """>= 4 of 5 seeds score within 3 simulated minutes, camera perception.

    docs/matches.md has the measured times."""
    outcomes = _seeds_that_score(_score_against_stand_still, list(STAND_STILL_SEEDS), STAND_STILL_NEEDED)
    assert sum(o["scored"] for o in outcomes) >= STAND_STILL_NEEDED, outcomes


@pytest.mark.parametrize("hz", [0.0, -5.0, 250.0, float("nan")])
def test_a_brain_rate_outside_the_control_rate_is_a_clear_error(hz):
    with pytest.raises(ValueError, match=r"behavior_hz must be in \(0, 100\] \(the control rate\)"):
        MatchSetup(behavior_hz=hz)


#: The pile-up guard's bounds (per 10 min of PLAYING), set from measurements with margin
#: (docs/matches.md, "Play"). This match measured 0 teammate contacts per team and 1.8 falls per
#: robot (two falls; 0.9 before the line-up turned to a ball behind it, 29 and 8.8 before the
#: play fixes). 600 s matches of 5f46433 (seeds 0-9): 3.0 teammate contacts per team and 2.7
#: falls per robot on average, the worst seeds 13.6 and 5.2. A bound of 3.5 falls lets this
#: match have three falls, not four.
PILE_UP_SEED = 3
MAX_TEAMMATE_CONTACTS_PER_TEAM = 10.0
MAX_FALLS_PER_ROBOT = 3.5


def test_two_default_teams_do_not_pile_up():
    """A 120 s oracle default-vs-default match: teammates keep apart and robots stay on their feet."""
    setup = MatchSetup(seconds=120, seed=PILE_UP_SEED, perception="oracle", rerun=False)
    play = run_match(setup)["play"]
    assert play["playing_seconds"] > 100
    assert play["teammate_contacts_per_team_per_10min"] <= MAX_TEAMMATE_CONTACTS_PER_TEAM, play
    assert play["falls_per_robot_per_10min"] <= MAX_FALLS_PER_ROBOT, play
    assert play["fallen_penalties"] == 0, play


#: A lone attacker near the centre with the ball against the opponents' goalie (the `finish`
#: drill, oracle). Measured: 8 of seeds 1-12 scored; before the dribble turned to the open side,
#: shot from range and the goalie kept to its area, 3 of 12 (seeds 2, 4, 9).
FINISH_SEEDS, FINISH_NEEDED = range(1, 13), 6


def _finish(seed: int) -> dict:
    from matches.drills import run_drill

    result = run_drill("finish", seed, {"perception": "oracle"})
    return {"seed": seed, "scored": result["scored"], "t": result["time_to_goal_s"]}


def test_a_lone_attacker_scores_past_a_goalie_from_the_centre():
    outcomes = _seeds_that_score(_finish, list(FINISH_SEEDS), FINISH_NEEDED)
    assert sum(o["scored"] for o in outcomes) >= FINISH_NEEDED, outcomes
