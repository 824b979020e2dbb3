"""The ablation of the paper's design (Hurdus & Hong 2009, sec. 3 and 5): each variant team plays
the default team over the same seeds; DIR/ablation.json (schema: docs/ablation.md) and DIR/ablation.md.

    doc = run_ablation(AblationConfig(matches=20, workers=2, out_dir="out/ablation"))

Variants are team files shipped in the package (matches/teams/ablation/<name>.toml), each the
default team with one thing changed. Every variant plays home against the default team away, on
seeds SEED .. SEED+N-1; match k of variant v writes DIR/<v>/matches/seed_<k>/result.json. All
4 x N matches share one pool (matches.experiments.tournament.play_jobs): finished matches are skipped on a
rerun, a failed one is retried once.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from importlib import resources
from collections.abc import Callable

from matches.play.play_figures import SUMMARY_FIGURES
from matches.play.results import write_json_atomic, write_text_atomic
from matches.experiments.tournament import (
    MatchJob,
    TournamentConfig,
    match_dir,
    mean_interval,
    outcomes,
    play_jobs,
    play_match,
    wilson_interval,
)


@dataclass(frozen=True)
class Variant:
    name: str
    description: str

    @property
    def team_file(self) -> str:
        """Where the file lies in the source tree (what ablation.json names)."""
        return f"matches/teams/ablation/{self.name}.toml"

    def path(self) -> str:
        """The installed file."""
        return str(resources.files("matches") / "teams" / "ablation" / f"{self.name}.toml")


VARIANTS: tuple[Variant, ...] = (
    Variant("hsm_fusion", "the paper's design: HSM arbitration + per-VA fusion"),
    Variant("arbitration_only", "the same hierarchy, every VA winner-take-all: the highest-priority request wins"),
    Variant("flat_fusion", "no hierarchy: every behaviour active every tick, all requests fused"),
    Variant("no_hysteresis", "the paper's design with enter = leave thresholds and no dwell times"),
)

#: Simulated seconds per match (5 s READY + 1 s SET + play). Measured: 4 x 20 camera
#: matches on 2 workers take under an hour on a quiet 2-core machine (docs/ablation.md).
DEFAULT_SECONDS = 60.0

#: Per-match figures of the variant (home) team: ablation.json key -> the key in result.json's teams.home.
TEAM_FIGURES = {
    "robot_contacts": "robot_contacts",
    "flip_flops_per_min": "flip_flops_per_minute",
    "role_changes_per_min": "role_changes_per_minute",
    "behavior_cpu_ms_per_tick": "behavior_cpu_ms_per_tick",
    "active_behaviors_per_tick": "active_behaviors_per_tick",
}


@dataclass(frozen=True)
class AblationConfig:
    matches: int = 20
    workers: int = 2
    seconds: float = DEFAULT_SECONDS
    seed: int = 0
    perception: str = "camera"
    backend: str = "local"
    out_dir: str = "out/ablation"
    retries: int = 1
    ray_address: str | None = None

    def tournament(self) -> TournamentConfig:
        """The play settings (checked there: counts, seconds, perception, backend)."""
        return TournamentConfig(
            matches=self.matches,
            workers=self.workers,
            backend=self.backend,
            seconds=self.seconds,
            perception=self.perception,
            seed=self.seed,
            out_dir=self.out_dir,
            retries=self.retries,
            ray_address=self.ray_address,
        )

    @property
    def seeds(self) -> list[int]:
        return [self.seed + k for k in range(self.matches)]


def jobs_of(config: AblationConfig, variant: Variant) -> list[MatchJob]:
    return [
        MatchJob(
            seed=seed,
            out_dir=match_dir(os.path.join(config.out_dir, variant.name), seed),
            home=variant.path(),
            away=None,
            seconds=config.seconds,
            perception=config.perception,
            rerun=False,
            video=False,
        )
        for seed in config.seeds
    ]


def run_ablation(
    config: AblationConfig,
    match_fn: Callable[[MatchJob], dict] = play_match,
    log: Callable[[str], None] = lambda line: None,
) -> dict:
    """Plays (or resumes) every variant's matches; writes and returns ablation.json's content."""
    play = config.tournament()  # checks the settings
    t0 = time.perf_counter()
    os.makedirs(config.out_dir, exist_ok=True)
    jobs = {v.name: jobs_of(config, v) for v in VARIANTS}
    played = play_jobs([job for js in jobs.values() for job in js], play, match_fn, log)
    failed = {job for job, _ in played.failed}
    variants = []
    for v in VARIANTS:
        records = [played.records[job] for job in jobs[v.name] if job in played.records]
        variants.append(variant_summary(v, records, sum(job in failed for job in jobs[v.name])))
    doc = {
        "kind": "ablation",
        "opponent": "default",
        "perception": config.perception,
        "match_seconds": float(config.seconds),
        "seeds": config.seeds,
        "workers": config.workers,
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "variants": variants,
    }
    write_json_atomic(os.path.join(config.out_dir, "ablation.json"), doc)
    write_text_atomic(os.path.join(config.out_dir, "ablation.md"), render_markdown(doc))
    return doc


def _rate(k: int, n: int) -> dict:
    ci = wilson_interval(k, n)
    return {"p": round(k / n, 4) if n else None, "ci95": list(ci) if ci else None}


def _figure(values: list) -> dict:
    return mean_interval([float(x) for x in values if x is not None])


def variant_summary(variant: Variant, records: list[dict], failed: int) -> dict:
    """One variant's entry of ablation.json from its finished matches' records (record_of)."""
    n = len(records)
    wins, draws, losses = outcomes(records)
    home = [(r.get("teams") or {}).get("home", {}) for r in records]
    out = {
        "name": variant.name,
        "description": variant.description,
        "team_file": variant.team_file,
        "matches": n,
        "failed": failed,
        "wins": wins,
        "draws": draws,
        "losses": losses,
        "win_rate": _rate(wins, n),
        "draw_rate": _rate(draws, n),
        "loss_rate": _rate(losses, n),
        "goals_for": _figure([r["home_goals"] for r in records]),
        "goals_against": _figure([r["away_goals"] for r in records]),
        "falls": _figure([r["home_falls"] for r in records]),
    }
    for key, result_key in TEAM_FIGURES.items():
        out[key] = _figure([t.get(result_key) for t in home])
    for key in SUMMARY_FIGURES:  # the whole match's play, per 10 minutes of PLAYING
        out[key] = _figure([(r.get("play") or {}).get(key) for r in records])
    out["goalless_matches"] = sum(1 for r in records if r["home_goals"] == 0 and r["away_goals"] == 0)
    out["total_behaviors"] = max((int(t.get("total_behaviors") or 0) for t in home), default=0)
    return out


# ---- the Markdown report --------------------------------------------------------------------------


def _fmt(fig: dict, digits: int = 2) -> str:
    if fig.get("mean") is None:
        return "-"
    text = f"{fig['mean']:.{digits}f}"
    if fig.get("ci95"):
        lo, hi = fig["ci95"]
        text += f" [{lo:.{digits}f}, {hi:.{digits}f}]"
    return text


def _pct(rate: dict) -> str:
    if rate.get("p") is None:
        return "-"
    lo, hi = rate["ci95"]
    return f"{100 * rate['p']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def render_markdown(doc: dict) -> str:
    """ablation.md: one table row per variant, then what the numbers say (generated from them)."""
    lines = [
        "# Ablation: HSM arbitration + per-VA fusion and its alternatives",
        "",
        f"Each variant (home) against the default team (away), {len(doc['seeds'])} seeds "
        f"({doc['seeds'][0] if doc['seeds'] else '-'}..{doc['seeds'][-1] if doc['seeds'] else '-'}), "
        f"{doc['match_seconds']:g} s simulated per match (READY and SET included), "
        f"{doc['perception']} perception, {doc['workers']} workers, {doc['wall_seconds']:.0f} s wall. "
        "Means per match with 95 % Student-t intervals; rates with 95 % Wilson intervals. "
        "Per-minute figures are team totals per simulated minute; CPU and active behaviours are per "
        "robot per tick.",
        "",
        "| variant | matches | goals for | goals against | W/D/L | win | draw | loss | falls | robot contacts "
        "| flip-flops/min | role changes/min | behaviour CPU ms/tick | active behaviours/tick |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for v in doc["variants"]:
        failed = f" ({v['failed']} failed)" if v["failed"] else ""
        lines.append(
            f"| {v['name']} | {v['matches']}{failed} | {_fmt(v['goals_for'])} | {_fmt(v['goals_against'])} "
            f"| {v['wins']}/{v['draws']}/{v['losses']} | {_pct(v['win_rate'])} | {_pct(v['draw_rate'])} "
            f"| {_pct(v['loss_rate'])} | {_fmt(v['falls'])} | {_fmt(v['robot_contacts'])} "
            f"| {_fmt(v['flip_flops_per_min'])} | {_fmt(v['role_changes_per_min'])} "
            f"| {_fmt(v['behavior_cpu_ms_per_tick'], 3)} | {_fmt(v['active_behaviors_per_tick'], 1)} "
            f"of {v['total_behaviors']} |"
        )
    lines += [
        "",
        "Play of the whole match (both teams), per 10 minutes of PLAYING:",
        "",
        "| variant | 0:0 matches | " + " | ".join(SUMMARY_FIGURES.values()) + " |",
        "|---|---|" + "---|" * len(SUMMARY_FIGURES),
    ]
    for v in doc["variants"]:
        lines.append(
            f"| {v['name']} | {v.get('goalless_matches', '-')} of {v['matches']} | "
            + " | ".join(_fmt(v.get(key) or {}) for key in SUMMARY_FIGURES)
            + " |"
        )
    lines += ["", "## What it found", "", findings(doc), ""]
    return "\n".join(lines)


def _differs(a: dict, b: dict) -> str | None:
    """'higher' / 'lower' when the two 95 % intervals do not overlap; None when they do (or are missing)."""
    if not a.get("ci95") or not b.get("ci95"):
        return None
    if a["ci95"][0] > b["ci95"][1]:
        return "higher"
    if a["ci95"][1] < b["ci95"][0]:
        return "lower"
    return None


def _ratio(a: dict, b: dict) -> str:
    if a.get("mean") is None or not b.get("mean"):
        return ""
    return f" ({a['mean'] / b['mean']:.2f}x)"


def findings(doc: dict) -> str:
    """Sentences comparing every variant with hsm_fusion, figure by figure, from the intervals."""
    by_name = {v["name"]: v for v in doc["variants"]}
    base = by_name.get("hsm_fusion")
    if base is None or base["matches"] == 0:
        return "No finished hsm_fusion matches: nothing to compare."
    out = [
        f"hsm_fusion (the paper's design) against the default team is the control: it won "
        f"{base['wins']}, drew {base['draws']} and lost {base['losses']} of {base['matches']} "
        f"(the same team on both sides, so any imbalance is the seeds and the side)."
    ]
    labels = [
        ("goals_for", "goals for"),
        ("goals_against", "goals against"),
        ("falls", "falls"),
        ("shots_per_10min", "shots per 10 min"),
        ("idle_ball_share", "idle-ball share"),
        ("robot_contacts", "robot contacts"),
        ("flip_flops_per_min", "flip-flops per minute"),
        ("role_changes_per_min", "role changes per minute"),
        ("behavior_cpu_ms_per_tick", "behaviour CPU per tick"),
        ("active_behaviors_per_tick", "active behaviours per tick"),
    ]
    for v in doc["variants"]:
        if v["name"] == "hsm_fusion":
            continue
        if v["matches"] == 0:
            out.append(f"{v['name']}: no finished matches.")
            continue
        diffs, same = [], []
        for key, label in labels:
            d = _differs(v[key], base[key])
            if d is None:
                same.append(label)
            else:
                ratio = (
                    _ratio(v[key], base[key])
                    if key in ("behavior_cpu_ms_per_tick", "active_behaviors_per_tick")
                    else ""
                )
                diffs.append(f"{d} {label} ({_fmt(v[key])} vs {_fmt(base[key])}){ratio}")
        text = f"{v['name']} ({v['description']}) won {v['wins']}, drew {v['draws']}, lost {v['losses']}"
        text += ("; at 95 % it had " + "; ".join(diffs)) if diffs else "; at 95 % no figure differs"
        if diffs and same:
            text += f"; its {', '.join(same)} are not distinguishable from hsm_fusion's"
        out.append(text + ".")
    out.append(
        '"Differs" means the two 95 % intervals do not overlap (a conservative test); with '
        f"{base['matches']} matches per variant, overlapping intervals show no difference, not "
        "equality."
    )
    return " ".join(out[:1]) + "\n\n" + "\n\n".join(out[1:])
