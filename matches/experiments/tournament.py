"""Many seeded matches between two teams, in parallel: a local process pool, or Ray for a cluster.

    summary = run_tournament(TournamentConfig(home="a.toml", away="b.toml", matches=20, workers=2,
                                              out_dir="out/t"))

Match k is seed `seed + k` and writes DIR/matches/seed_<seed+k>/result.json (atomically, and
checkpointed while it runs). The tournament is resumable: a seed whose result.json is valid, not
partial and was run with the same settings is not run again; one that does not parse, is not an
object, is partial or holds figures that are not numbers is played again (the log says so), never
trusted. A match that raises (or whose worker process dies) is recorded and retried once; the
others go on either way. DIR/summary.json holds wins/draws/losses (home's view), goals, falls, the
mean real-time factor and 95 % intervals: Wilson score intervals for the win/draw/loss rates,
Student-t intervals for the mean goal difference, goals and falls per match.

Each match runs in a fresh process (a pool with one task per child; Ray with max_calls=1), so a
crash or a leak in one match cannot touch another.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import os
import time
import traceback
from dataclasses import asdict, dataclass
from typing import Any
from collections.abc import Callable

from matches.recording.output_dir import read_result
from matches.play.play_figures import SUMMARY_FIGURES
from matches.play.results import write_json_atomic

BACKENDS = ("local", "ray")

#: Two-sided 97.5 % quantiles of Student's t for 1..30 degrees of freedom (then 40, 60, 120, inf).
_T975 = (
    12.706,
    4.303,
    3.182,
    2.776,
    2.571,
    2.447,
    2.365,
    2.306,
    2.262,
    2.228,
    2.201,
    2.179,
    2.160,
    2.145,
    2.131,
    2.120,
    2.110,
    2.101,
    2.093,
    2.086,
    2.080,
    2.074,
    2.069,
    2.064,
    2.060,
    2.056,
    2.052,
    2.048,
    2.045,
    2.042,
)
_T975_TAIL = ((40, 2.021), (60, 2.000), (120, 1.980), (math.inf, 1.960))


@dataclass(frozen=True)
class TournamentConfig:
    home: str | None = None  # team TOML files; None: the default team
    away: str | None = None
    matches: int = 10
    workers: int = 2
    backend: str = "local"
    seconds: float = 60.0
    perception: str = "camera"
    seed: int = 0  # match k plays seed + k
    out_dir: str = "out/tournament"
    rerun: bool = False
    video: bool = False
    retries: int = 1
    ray_address: str | None = None  # None: a local Ray instance; "auto" or host:port for a cluster
    entry: str = "formation"  # how robots start (matches.play.match.ENTRY_MODES)

    def __post_init__(self) -> None:
        if self.matches < 1:
            raise ValueError(f"--matches must be at least 1, got {self.matches}")
        if self.workers < 1:
            raise ValueError(f"--workers must be at least 1, got {self.workers}")
        if self.backend not in BACKENDS:
            raise ValueError(f"unknown backend {self.backend!r}; choose one of {', '.join(BACKENDS)}")
        if self.retries < 0:
            raise ValueError("retries must not be negative")
        if not (math.isfinite(self.seconds) and self.seconds > 0):
            raise ValueError(f"--seconds must be positive, got {self.seconds}")
        from matches.play.match import PERCEPTION_MODES

        if self.perception not in PERCEPTION_MODES:
            raise ValueError(f"unknown perception mode {self.perception!r}")
        from matches.play.match import ENTRY_MODES

        if self.entry not in ENTRY_MODES:
            raise ValueError(f"unknown entry {self.entry!r}; choose one of {', '.join(ENTRY_MODES)}")
        for path in (self.home, self.away):
            if path is not None and not os.path.isfile(path):
                raise ValueError(f"team file {path!r} does not exist")


@dataclass(frozen=True)
class MatchJob:
    """Everything one worker needs to play one match (plain data: it crosses process boundaries)."""

    seed: int
    out_dir: str
    home: str | None
    away: str | None
    seconds: float
    perception: str
    rerun: bool
    video: bool
    entry: str = "formation"


def match_dir(out_dir: str, seed: int) -> str:
    return os.path.join(out_dir, "matches", f"seed_{seed}")


def play_match(job: MatchJob) -> dict:
    """Plays one match (in a worker process); returns a compact record. Raises on failure."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    from matches.play.match import MatchSetup, run_match
    from matches.play.team_file import load_team_file

    setup = MatchSetup(
        seconds=job.seconds,
        seed=job.seed,
        out_dir=job.out_dir,
        perception=job.perception,
        video=job.video,
        rerun=job.rerun,
        home=load_team_file(job.home),
        away=load_team_file(job.away),
        entry=job.entry,
    )
    result = run_match(setup)
    if result.get("partial"):
        raise RuntimeError(f"match seed {job.seed} stopped early: {result.get('interrupted')}")
    return record_of(result)


def _safe_call(fn: Callable[[MatchJob], dict], job: MatchJob) -> dict:
    """Runs `fn(job)` and turns an exception into a record (so a pool never loses the error)."""
    try:
        return {"ok": True, **fn(job)}
    except BaseException as exc:  # noqa: BLE001 - the match's error is data for the summary
        return {
            "ok": False,
            "seed": job.seed,
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(limit=20),
        }


def record_of(result: dict) -> dict:
    """What the summary needs of one result.json."""
    robots = result.get("robots", {})
    falls = {"home": 0, "away": 0}
    for name, r in robots.items():
        team = "home" if name.startswith("home") else "away"
        falls[team] += int(r.get("falls", 0))
    score = result.get("score", {})
    return {
        "seed": result.get("seed"),
        "home_goals": int(score.get("home", 0)),
        "away_goals": int(score.get("away", 0)),
        "home_falls": falls["home"],
        "away_falls": falls["away"],
        "real_time_factor": result.get("real_time_factor"),
        "sim_seconds": result.get("sim_seconds"),
        "wall_seconds": result.get("wall_seconds"),
        "teams": result.get("teams", {}),
        "play": {key: (result.get("play") or {}).get(key) for key in SUMMARY_FIGURES},
    }


def play_summary(records: list[dict]) -> dict:
    """Each play figure (per 10 minutes of PLAYING, matches/play/play_figures.py) as a mean over the
    matches with its 95 % Student-t interval."""
    out = {}
    for key in SUMMARY_FIGURES:
        values = [(r.get("play") or {}).get(key) for r in records]
        out[key] = mean_interval([float(v) for v in values if v is not None])
    shutouts = sum(1 for r in records if r["home_goals"] == 0 and r["away_goals"] == 0)
    out["goalless_matches"] = {"count": shutouts, "of": len(records)}
    return out


def resume_state(job: MatchJob) -> tuple[dict | None, str]:
    """(the record of a finished match for this job, "") or (None, why it must be played: "" when
    its folder holds no result.json). Never trusts a result.json it cannot parse: truncated,
    corrupt, not an object, partial, or with figures that are not numbers is played again, and the
    match's atomic write replaces the file."""
    found = read_result(job.out_dir)
    if found.state == "missing":
        return None, ""
    if found.state != "finished" or found.result is None:
        return None, f"result.json {found.problem}"
    result = found.result
    config = result.get("config")
    home = config.get("home") if isinstance(config, dict) else None
    away = config.get("away") if isinstance(config, dict) else None
    if not (isinstance(config, dict) and isinstance(home, dict) and isinstance(away, dict)):
        return None, "result.json has no readable config"
    same = (
        result.get("seed") == job.seed
        and config.get("seconds") == job.seconds
        and config.get("perception") == job.perception
        and config.get("entry", "formation") == job.entry
        and home.get("source") == (job.home or "default")
        and away.get("source") == (job.away or "default")
    )
    if not same:
        return None, "result.json is of other settings"
    try:
        record = record_of(result)
    except (AttributeError, TypeError, ValueError, OverflowError) as exc:
        return None, f"result.json has unreadable figures ({type(exc).__name__}: {exc})"
    bad = _unreadable_figure(record)
    return (None, f"result.json has an unreadable figure ({bad})") if bad else (record, "")


def _is_figure(value: Any) -> bool:
    return value is None or (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value))


def _unreadable_figure(record: dict) -> str | None:
    """The first of a record's figures that the summaries could not average, or None."""
    for key in ("real_time_factor", "sim_seconds", "wall_seconds"):
        if not _is_figure(record.get(key)):
            return key
    for key, value in record["play"].items():
        if not _is_figure(value):
            return f"play.{key}"
    teams = record.get("teams")
    if not isinstance(teams, dict) or not all(isinstance(t, dict) for t in teams.values()):
        return "teams"
    for team, figures in teams.items():
        for key, value in figures.items():
            if not isinstance(value, (dict, list)) and not _is_figure(value):
                return f"teams.{team}.{key}"
    return None


# ---- statistics -----------------------------------------------------------------------------------


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float] | None:
    """95 % Wilson score interval of a binomial proportion (good at small n and near 0 or 1)."""
    if n <= 0:
        return None
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (round(max(0.0, centre - half), 4), round(min(1.0, centre + half), 4))


def t_quantile_975(dof: int) -> float:
    if dof <= 0:
        return math.nan
    if dof <= len(_T975):
        return _T975[dof - 1]
    previous: tuple[float, float] = (len(_T975), _T975[-1])  # (dof, quantile); the last dof is inf
    for d, q in _T975_TAIL:
        if dof <= d:  # linear in 1/dof between the table's rows
            a, b = 1.0 / previous[0], (0.0 if math.isinf(d) else 1.0 / d)
            f = (1.0 / dof - a) / (b - a) if b != a else 0.0
            return previous[1] + f * (q - previous[1])
        previous = (d, q)
    return 1.96


def mean_interval(values: list[float]) -> dict:
    """Mean with a 95 % Student-t confidence interval (None for the interval below two values)."""
    n = len(values)
    if n == 0:
        return {"mean": None, "ci95": None, "n": 0}
    mean = sum(values) / n
    if n < 2:
        return {"mean": round(mean, 4), "ci95": None, "n": n}
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = t_quantile_975(n - 1) * sd / math.sqrt(n)
    return {"mean": round(mean, 4), "ci95": [round(mean - half, 4), round(mean + half, 4)], "n": n}


def outcomes(records: list[dict]) -> tuple[int, int, int]:
    """Wins, draws and losses of the home team over match records (record_of)."""
    wins = sum(r["home_goals"] > r["away_goals"] for r in records)
    draws = sum(r["home_goals"] == r["away_goals"] for r in records)
    return wins, draws, len(records) - wins - draws


def summarize(
    records: list[dict], failed: list[dict], config: TournamentConfig, wall_seconds: float, skipped: list[int]
) -> dict:
    n = len(records)
    wins, draws, losses = outcomes(records)
    rtf = [r["real_time_factor"] for r in records if r.get("real_time_factor")]
    return {
        "home": config.home or "default",
        "away": config.away or "default",
        "matches_requested": config.matches,
        "matches_finished": n,
        "matches_failed": len(failed),
        "wins": wins,
        "draws": draws,
        "losses": losses,
        "win_rate": round(wins / n, 4) if n else None,
        "win_rate_ci95": wilson_interval(wins, n),
        "draw_rate_ci95": wilson_interval(draws, n),
        "loss_rate_ci95": wilson_interval(losses, n),
        "goals": {"home": sum(r["home_goals"] for r in records), "away": sum(r["away_goals"] for r in records)},
        "goal_difference": mean_interval([float(r["home_goals"] - r["away_goals"]) for r in records]),
        "home_goals_per_match": mean_interval([float(r["home_goals"]) for r in records]),
        "away_goals_per_match": mean_interval([float(r["away_goals"]) for r in records]),
        "falls": {
            "home": sum(r["home_falls"] for r in records),
            "away": sum(r["away_falls"] for r in records),
            "home_per_match": mean_interval([float(r["home_falls"]) for r in records]),
            "away_per_match": mean_interval([float(r["away_falls"]) for r in records]),
        },
        "play": play_summary(records),
        "real_time_factor_mean": round(sum(rtf) / len(rtf), 3) if rtf else None,
        "intervals": "95 %: Wilson score for the rates; Student t for the means (goal difference, goals, falls)",
        "wall_seconds": round(wall_seconds, 3),
        "skipped_finished": skipped,
        "failed": failed,
        "per_match": sorted(records, key=lambda r: r["seed"]),
        "config": asdict(config),
    }


# ---- backends -------------------------------------------------------------------------------------


def _local_pool(workers: int) -> cf.ProcessPoolExecutor:
    # spawn: a fresh interpreter per match (no GL or placo state inherited from this process).
    return cf.ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), max_tasks_per_child=1
    )


def _run_local(
    jobs: list[MatchJob], workers: int, fn: Callable[[MatchJob], dict], on_done: Callable[[MatchJob, dict], None]
) -> None:
    # A worker that dies (segfault, OOM kill) breaks the pool: every match still in it then
    # counts as one failed attempt, and run_tournament's retry round plays them in a new pool.
    pool = _local_pool(min(workers, len(jobs)))
    try:
        futures = {pool.submit(_safe_call, fn, job): job for job in jobs}
        for future in cf.as_completed(futures):
            job = futures[future]
            try:
                record = future.result()
            except BaseException as exc:  # noqa: BLE001 - BrokenProcessPool and the like
                record = {
                    "ok": False,
                    "seed": job.seed,
                    "error": f"worker process failed: {type(exc).__name__}: {exc}",
                    "traceback": "",
                }
            on_done(job, record)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _run_ray(
    jobs: list[MatchJob],
    workers: int,
    fn: Callable[[MatchJob], dict],
    on_done: Callable[[MatchJob, dict], None],
    address: str | None,
) -> None:
    try:
        import ray
    except ImportError:
        raise ValueError("the ray backend needs Ray: pip install 'hsm-soccer[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        if address:
            ray.init(address=address)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    try:
        remote = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(_safe_call)
        refs = {remote.remote(fn, job): job for job in jobs}
        waiting = list(refs)
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            for ref in done:
                job = refs[ref]
                try:
                    record = ray.get(ref)
                except Exception as exc:  # noqa: BLE001 - a worker crash is one failed attempt
                    record = {"ok": False, "seed": job.seed, "error": f"{type(exc).__name__}: {exc}", "traceback": ""}
                on_done(job, record)
    finally:
        if started_here:
            ray.shutdown()


def run_tournament(
    config: TournamentConfig,
    match_fn: Callable[[MatchJob], dict] = play_match,
    log: Callable[[str], None] = lambda line: None,
) -> dict:
    """Plays (or resumes) the tournament; writes and returns DIR/summary.json's content.

    `match_fn` plays one match and returns its record (`record_of`); it must be a module-level
    function so that it can be sent to a worker process.
    """
    t0 = time.perf_counter()
    os.makedirs(config.out_dir, exist_ok=True)
    jobs_all = [
        MatchJob(
            seed=config.seed + k,
            out_dir=match_dir(config.out_dir, config.seed + k),
            home=config.home,
            away=config.away,
            seconds=config.seconds,
            perception=config.perception,
            rerun=config.rerun,
            video=config.video,
            entry=config.entry,
        )
        for k in range(config.matches)
    ]
    played = play_jobs(jobs_all, config, match_fn, log)
    records = list(played.records.values())
    skipped = [job.seed for job in played.skipped]
    failed = [{"seed": job.seed, "attempts": len(errors), "errors": errors} for job, errors in played.failed]
    summary = summarize(records, failed, config, time.perf_counter() - t0, skipped)
    summary["retried_and_finished"] = sorted(job.seed for job in played.retried)
    write_json_atomic(os.path.join(config.out_dir, "summary.json"), summary)
    return summary


@dataclass
class PlayedJobs:
    """What `play_jobs` did: records by job, finished matches it skipped, failures, retries."""

    records: dict[MatchJob, dict]
    skipped: list[MatchJob]
    failed: list[tuple[MatchJob, list[str]]]  # (job, the error of each attempt)
    retried: list[MatchJob]  # failed once, then finished


def play_jobs(
    jobs: list[MatchJob],
    config: TournamentConfig,
    match_fn: Callable[[MatchJob], dict] = play_match,
    log: Callable[[str], None] = lambda line: None,
) -> PlayedJobs:
    """Plays the jobs on `config`'s backend and workers: a job whose out_dir already holds a
    finished result.json for the same settings is skipped; a failed one is retried
    `config.retries` times (its error.json records each attempt)."""
    records: dict[MatchJob, dict] = {}
    skipped: list[MatchJob] = []
    todo = []
    replays: list[tuple[MatchJob, str]] = []
    for job in jobs:
        record, why = resume_state(job)
        if record is not None:
            records[job] = record
            skipped.append(job)
        else:
            todo.append(job)
            if why:
                replays.append((job, why))

    def label(job: MatchJob) -> str:
        return f"seed {job.seed}" if len({j.seed for j in jobs}) == len(jobs) else job.out_dir

    if skipped:
        log(f"resuming: {len(skipped)} finished match(es) skipped")
    for job, why in replays:  # what is already there is not replaced without saying so
        log(f"{label(job)}: {why}; playing it again")
    attempts: dict[MatchJob, list[str]] = {}

    def on_done(job: MatchJob, record: dict) -> None:
        if record.get("ok"):
            record = {k: v for k, v in record.items() if k != "ok"}
            records[job] = record
            log(
                f"{label(job)}: home {record['home_goals']} : {record['away_goals']} away "
                f"({record['real_time_factor']}x real time)"
            )
            return
        attempts.setdefault(job, []).append(record["error"])
        write_json_atomic(
            os.path.join(job.out_dir, "error.json"),
            {
                "seed": job.seed,
                "attempt": len(attempts[job]),
                "error": record["error"],
                "traceback": record.get("traceback", ""),
            },
        )
        log(f"{label(job)}: FAILED (attempt {len(attempts[job])}): {record['error']}")

    round_jobs = todo
    for round_no in range(1 + config.retries):
        if not round_jobs:
            break
        if config.backend == "ray":
            _run_ray(round_jobs, config.workers, match_fn, on_done, config.ray_address)
        else:
            _run_local(round_jobs, config.workers, match_fn, on_done)
        round_jobs = [job for job in round_jobs if job not in records]
        if round_jobs and round_no < config.retries:
            log(f"retrying {len(round_jobs)} failed match(es)")
    return PlayedJobs(
        records=records,
        skipped=skipped,
        failed=[(job, attempts.get(job, [])) for job in round_jobs],
        retried=[job for job in attempts if job in records],
    )
