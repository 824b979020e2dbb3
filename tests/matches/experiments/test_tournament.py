"""Tournaments (process pool and Ray), their statistics, the bench command and the stage timer."""

import json
import os

import pytest

from matches.play.profiler import NO_TIMER, StageTimer
from matches.play.results import write_json_atomic
from matches.experiments.tournament import (
    MatchJob,
    TournamentConfig,
    mean_interval,
    resume_state,
    run_tournament,
    t_quantile_975,
    wilson_interval,
)

SUMMARY_KEYS = {
    "wins",
    "draws",
    "losses",
    "win_rate",
    "win_rate_ci95",
    "goals",
    "goal_difference",
    "falls",
    "real_time_factor_mean",
    "matches_finished",
    "matches_failed",
    "failed",
    "per_match",
    "skipped_finished",
    "wall_seconds",
    "config",
}


# ---- fake matches for the failure paths (module level: they are sent to worker processes) ---------


def _fake_result(job: MatchJob) -> dict:
    record = {
        "seed": job.seed,
        "home_goals": job.seed % 3,
        "away_goals": 1,
        "home_falls": 0,
        "away_falls": 1,
        "real_time_factor": 2.0,
        "sim_seconds": job.seconds,
        "wall_seconds": job.seconds / 2,
    }
    write_json_atomic(
        os.path.join(job.out_dir, "result.json"),
        {
            "seed": job.seed,
            "partial": False,
            "score": {"home": record["home_goals"], "away": 1},
            "robots": {"home_1": {"falls": 0}, "away_1": {"falls": 1}},
            "real_time_factor": 2.0,
            "config": {
                "seconds": job.seconds,
                "perception": job.perception,
                "home": {"source": "default"},
                "away": {"source": "default"},
            },
        },
    )
    return record


def _first_attempt_marker(job: MatchJob) -> bool:
    """True on a seed's first attempt (each attempt is a fresh process: the mark is on disk)."""
    os.makedirs(job.out_dir, exist_ok=True)
    mark = os.path.join(job.out_dir, "attempted")
    first = not os.path.exists(mark)
    open(mark, "a").close()
    return first


def flaky_match(job: MatchJob) -> dict:
    if job.seed == 1 and _first_attempt_marker(job):
        raise RuntimeError("injected failure")
    return _fake_result(job)


def broken_match(job: MatchJob) -> dict:
    if job.seed == 1:
        raise RuntimeError("this match always fails")
    return _fake_result(job)


def crashing_match(job: MatchJob) -> dict:
    if job.seed == 1 and _first_attempt_marker(job):
        os._exit(3)  # the worker process dies: the pool breaks
    return _fake_result(job)


# ---- real matches ---------------------------------------------------------------------------------


def test_tournament_plays_matches_in_parallel_writes_summary_and_resumes(tmp_path):
    config = TournamentConfig(matches=2, workers=2, seconds=3.0, perception="oracle", out_dir=str(tmp_path))
    summary = run_tournament(config)
    assert SUMMARY_KEYS <= set(summary)
    assert summary["matches_finished"] == 2 and summary["failed"] == []
    assert summary["wins"] + summary["draws"] + summary["losses"] == 2
    for seed in (0, 1):
        result = json.loads((tmp_path / "matches" / f"seed_{seed}" / "result.json").read_text())
        assert result["seed"] == seed and result["partial"] is False
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["matches_finished"] == 2
    assert on_disk["goal_difference"]["n"] == 2

    again = run_tournament(config)  # resumed: nothing left to play
    assert again["skipped_finished"] == [0, 1]
    assert again["per_match"] == summary["per_match"]


def test_ray_backend_runs_on_a_local_ray_instance(tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        config = TournamentConfig(
            matches=2, workers=2, seconds=3.0, perception="oracle", backend="ray", out_dir=str(tmp_path)
        )
        summary = run_tournament(config)
    finally:
        ray.shutdown()
    assert summary["matches_finished"] == 2 and summary["failed"] == []
    assert {r["seed"] for r in summary["per_match"]} == {0, 1}
    assert (tmp_path / "matches" / "seed_1" / "result.json").exists()


# ---- failures -------------------------------------------------------------------------------------


def test_a_failed_match_is_retried_once_and_the_others_finish(tmp_path):
    config = TournamentConfig(matches=3, workers=2, seconds=1.0, perception="oracle", out_dir=str(tmp_path))
    summary = run_tournament(config, match_fn=flaky_match)
    assert summary["matches_finished"] == 3 and summary["failed"] == []
    assert summary["retried_and_finished"] == [1]
    error = json.loads((tmp_path / "matches" / "seed_1" / "error.json").read_text())
    assert "injected failure" in error["error"] and error["attempt"] == 1


def test_a_match_that_keeps_failing_is_recorded_after_one_retry(tmp_path):
    config = TournamentConfig(matches=3, workers=2, seconds=1.0, perception="oracle", out_dir=str(tmp_path))
    summary = run_tournament(config, match_fn=broken_match)
    assert summary["matches_finished"] == 2 and summary["matches_failed"] == 1
    assert summary["failed"] == [{"seed": 1, "attempts": 2, "errors": ["RuntimeError: this match always fails"] * 2}]
    assert {r["seed"] for r in summary["per_match"]} == {0, 2}
    # Resuming plays only the failed one again.
    again = run_tournament(config, match_fn=flaky_match)
    assert again["skipped_finished"] == [0, 2] and again["matches_finished"] == 3


def test_a_worker_process_that_dies_loses_no_other_match(tmp_path):
    config = TournamentConfig(matches=3, workers=2, seconds=1.0, perception="oracle", out_dir=str(tmp_path))
    summary = run_tournament(config, match_fn=crashing_match)
    assert summary["matches_finished"] == 3 and summary["failed"] == []
    assert 1 in summary["retried_and_finished"]


def test_a_corrupt_or_partial_result_json_is_played_again_and_the_tournament_completes(tmp_path):
    config = TournamentConfig(matches=4, workers=2, seconds=1.0, perception="oracle", out_dir=str(tmp_path))
    first = run_tournament(config, match_fn=_fake_result)
    seed_dir = tmp_path / "matches"
    truncated = (seed_dir / "seed_1" / "result.json").read_text()
    (seed_dir / "seed_1" / "result.json").write_text(truncated[: len(truncated) // 2])  # killed mid-write
    (seed_dir / "seed_2" / "result.json").write_text("[1, 2]\n")  # parses, but is no result
    partial = json.loads((seed_dir / "seed_3" / "result.json").read_text())
    (seed_dir / "seed_3" / "result.json").write_text(json.dumps({**partial, "partial": True}))
    log = []
    again = run_tournament(config, match_fn=_fake_result, log=log.append)
    assert again["skipped_finished"] == [0]
    assert again["matches_finished"] == 4 and again["failed"] == []
    scores = [[(r["seed"], r["home_goals"], r["away_goals"]) for r in s["per_match"]] for s in (first, again)]
    assert scores[0] == scores[1] and len(scores[1]) == 4
    for seed in (1, 2, 3):  # each replaced by the replay's (atomic) write
        result = json.loads((seed_dir / f"seed_{seed}" / "result.json").read_text())
        assert result["partial"] is False and result["seed"] == seed
    text = "\n".join(log)
    assert "seed 1: result.json cannot be read" in text and "seed 2: result.json is not a JSON object" in text
    assert "seed 3: result.json is partial" in text and "playing it again" in text


_GOOD = {
    "seed": 0,
    "partial": False,
    "score": {"home": 1, "away": 0},
    "robots": {"home_1": {"falls": 0}},
    "real_time_factor": 2.0,
    "teams": {"home": {"falls": 0}},
    "config": {"seconds": 1.0, "perception": "oracle", "home": {"source": "default"}, "away": {"source": "default"}},
}


@pytest.mark.parametrize(
    "text, why",
    [
        ("", "cannot be read"),
        ('{"seed": 0, "partial": fal', "cannot be read"),
        ("null", "not a JSON object"),
        ('"done"', "not a JSON object"),
        (json.dumps({**_GOOD, "partial": True}), "is partial"),
        (json.dumps({k: v for k, v in _GOOD.items() if k != "partial"}), 'no "partial"'),
        (json.dumps({**_GOOD, "config": ["oracle"]}), "no readable config"),
        (json.dumps({**_GOOD, "config": {**_GOOD["config"], "home": "default"}}), "no readable config"),
        (json.dumps({**_GOOD, "score": {"home": "two", "away": 0}}), "unreadable figures"),
        (json.dumps({**_GOOD, "score": [1, 0]}), "unreadable figures"),
        (json.dumps({**_GOOD, "robots": ["home_1"]}), "unreadable figures"),
        (json.dumps({**_GOOD, "real_time_factor": "fast"}), "unreadable figure (real_time_factor)"),
        (json.dumps({**_GOOD, "teams": {"home": {"falls": "many"}}}), "unreadable figure (teams.home.falls)"),
        (json.dumps({**_GOOD, "score": {"home": float("inf"), "away": 0}}), "unreadable figures"),
    ],
)
def test_resume_never_trusts_a_result_json_it_cannot_read(tmp_path, text, why):
    job = MatchJob(
        seed=0, out_dir=str(tmp_path), home=None, away=None, seconds=1.0, perception="oracle", rerun=False, video=False
    )
    (tmp_path / "result.json").write_text(json.dumps(_GOOD))
    assert resume_state(job)[0]["home_goals"] == 1  # the good one counts as done
    (tmp_path / "result.json").write_text(text)
    record, reason = resume_state(job)
    assert record is None and why in reason


def test_a_match_of_another_entry_is_played_again(tmp_path):
    """A tournament with touch-line entry does not resume from formation-start results."""
    job = MatchJob(
        seed=0,
        out_dir=str(tmp_path),
        home=None,
        away=None,
        seconds=1.0,
        perception="oracle",
        rerun=False,
        video=False,
        entry="touchline",
    )
    (tmp_path / "result.json").write_text(json.dumps(_GOOD))  # no entry: a formation start
    assert resume_state(job) == (None, "result.json is of other settings")
    touchline = {**_GOOD, "config": {**_GOOD["config"], "entry": "touchline"}}
    (tmp_path / "result.json").write_text(json.dumps(touchline))
    assert resume_state(job)[0]["home_goals"] == 1


def test_bad_tournament_settings_are_refused(tmp_path):
    with pytest.raises(ValueError, match="--matches"):
        TournamentConfig(matches=0, out_dir=str(tmp_path))
    with pytest.raises(ValueError, match="unknown entry 'sideline'; choose one of formation, touchline"):
        TournamentConfig(entry="sideline", out_dir=str(tmp_path))
    with pytest.raises(ValueError, match="backend"):
        TournamentConfig(backend="slurm", out_dir=str(tmp_path))
    with pytest.raises(ValueError, match="does not exist"):
        TournamentConfig(home=str(tmp_path / "missing.toml"), out_dir=str(tmp_path))


# ---- statistics -----------------------------------------------------------------------------------


def test_wilson_interval_and_t_interval():
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-3) and hi == pytest.approx(0.7634, abs=1e-3)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-3)
    assert wilson_interval(0, 0) is None
    assert t_quantile_975(1) == pytest.approx(12.706) and t_quantile_975(1000) == pytest.approx(1.962, abs=0.003)
    m = mean_interval([1.0, 2.0, 3.0])
    assert m["mean"] == 2.0 and m["ci95"] == pytest.approx([2 - 4.303 / 3**0.5, 2 + 4.303 / 3**0.5], abs=1e-3)
    assert mean_interval([1.0])["ci95"] is None


# ---- stage timer ----------------------------------------------------------------------------------


def test_stage_timer_charges_each_stage_its_own_time():
    timer = StageTimer()
    with timer.stage("perception.world_model"):
        with timer.stage("perception.render"):
            sum(range(20000))
        with timer.stage("perception.render"):
            pass
    report = timer.report()
    assert list(report) == ["perception.render", "perception.world_model"]
    assert report["perception.render"]["calls"] == 2
    assert timer.total() == pytest.approx(sum(timer.seconds.values()))
    assert all(v >= 0 for v in timer.seconds.values())
    with NO_TIMER.stage("physics"):
        pass
    assert NO_TIMER.report() == {}


# ---- bench ----------------------------------------------------------------------------------------


def test_bench_prints_every_configuration(tmp_path, capsys):
    from matches.cli import main

    out = tmp_path / "bench.json"
    assert main(["bench", "--seconds", "0.3", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    for name in ("physics", "oracle", "camera", "camera+outputs", "where the wall time goes"):
        assert name in text
    report = json.loads(out.read_text())
    assert set(report["configs"]) == {"physics", "oracle", "camera", "camera+outputs"}
    camera = report["configs"]["camera"]
    assert camera["peak_rss_mb"] > 0 and camera["real_time_factor"] > 0
    assert "perception.render" in camera["stages"] and "perception.detect" in camera["stages"]
    assert "match log" in report["configs"]["camera+outputs"]["stages"]  # the video renders from it, elsewhere
