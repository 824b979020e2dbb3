"""Reports of many matches: a tournament (DIR/summary.json) and an ablation (DIR/ablation.json).

Tables give every figure with its 95 % interval (Wilson for rates, Student t for means, as the
tournament and ablation commands compute them); bar charts draw the intervals as whiskers.
"""

from __future__ import annotations

import os

from matches.play.play_figures import PLAY_UNITS, SUMMARY_FIGURES
from matches.report.match_report import match_links
from matches.report.page import charts, interval, page, section, table
from matches.report.svg import PALETTE, TEAM_COLORS, Bar, bar_chart, esc, fmt
from matches.experiments.tournament import match_dir

#: Ablation measures in report order: key -> (label, unit). Keys the schema adds later are shown too.
ABLATION_MEASURES = {
    "win_rate": ("win rate", ""),
    "draw_rate": ("draw rate", ""),
    "loss_rate": ("loss rate", ""),
    "goals_for": ("goals for per match", "goals"),
    "goals_against": ("goals against per match", "goals"),
    "falls": ("falls per match", "falls"),
    "robot_contacts": ("robot contacts per match", "contacts"),
    "flip_flops_per_min": ("state flip-flops per minute", "per min"),
    "role_changes_per_min": ("role changes per minute", "per min"),
    "behavior_cpu_ms_per_tick": ("behaviour CPU per robot per tick", "ms"),
    "active_behaviors_per_tick": ("active behaviours per robot per tick", "behaviours"),
    **{key: (label, PLAY_UNITS.get(key, "per 10 min")) for key, label in SUMMARY_FIGURES.items()},
}
_RATES = ("win_rate", "draw_rate", "loss_rate")


def _ci(pair) -> list | None:
    return list(pair) if pair and None not in pair else None


# ---- tournament -----------------------------------------------------------------------------------


def build_tournament_report(summary: dict, out_dir: str) -> str:
    n = summary.get("matches_finished", 0)
    config = summary.get("config") or {}
    title = f"Tournament: {summary.get('home', 'default')} (home) vs {summary.get('away', 'default')} (away)"
    first = config.get("seed", 0)
    subtitle = (
        f"{n} of {summary.get('matches_requested', n)} matches finished "
        f"(seeds {esc(first)}..{esc(first + summary.get('matches_requested', n) - 1)}), "
        f"{fmt(config.get('seconds'))} simulated seconds each, {esc(config.get('perception', '?'))} perception, "
        f"{fmt(summary.get('wall_seconds'), 4)} s wall time, mean {fmt(summary.get('real_time_factor_mean'))}x "
        "real time"
    )
    parts = []
    if summary.get("failed"):
        seeds = ", ".join(str(f.get("seed")) for f in summary["failed"])
        parts.append(
            f'<p class="warn">failed after a retry: seeds {esc(seeds)} (see matches/seed_&lt;k&gt;/error.json)</p>'
        )
    falls = summary.get("falls") or {}
    rates = [
        ("home wins", summary.get("wins"), summary.get("win_rate_ci95")),
        ("draws", summary.get("draws"), summary.get("draw_rate_ci95")),
        ("home losses", summary.get("losses"), summary.get("loss_rate_ci95")),
    ]
    rows = [[label, f"{count} of {n}", fmt(count / n if n else None), _fmt_ci(ci), n] for label, count, ci in rates]
    means = [
        ("goal difference per match (home - away)", summary.get("goal_difference")),
        ("home goals per match", summary.get("home_goals_per_match")),
        ("away goals per match", summary.get("away_goals_per_match")),
        ("home falls per match", falls.get("home_per_match")),
        ("away falls per match", falls.get("away_per_match")),
    ]
    play = summary.get("play") or {}
    means += [(ABLATION_MEASURES[key][0], play.get(key)) for key in SUMMARY_FIGURES]
    rows += [
        [label, "", fmt((s or {}).get("mean")), _fmt_ci((s or {}).get("ci95")), (s or {}).get("n", 0)]
        for label, s in means
    ]
    goalless = play.get("goalless_matches")
    if goalless:
        rows.append(["matches 0:0", f"{goalless['count']} of {goalless['of']}", "", "", goalless["of"]])
    parts.append(
        section(
            "Results (home's view)",
            table(["measure", "count", "value", "95 % CI", "n"], rows),
            f"<p>{esc(summary.get('intervals', ''))}</p>",
        )
    )
    rate_bars = [
        Bar(label.split()[-1], count / n if n else None, _ci(ci), color)
        for (label, count, ci), color in zip(rates, ("#009E73", "#999999", "#D55E00"))
    ]

    def mean_bar(label: str, stat: dict | None, color: str) -> Bar:
        return Bar(label, (stat or {}).get("mean"), _ci((stat or {}).get("ci95")), color)

    svgs = [
        bar_chart(rate_bars, "home win / draw / loss rate", "rate", y_range=(0.0, 1.0)),
        bar_chart(
            [
                mean_bar("home", summary.get("home_goals_per_match"), TEAM_COLORS["home"]),
                mean_bar("away", summary.get("away_goals_per_match"), TEAM_COLORS["away"]),
            ],
            "goals per match",
            "goals",
        ),
        bar_chart(
            [
                mean_bar("home", falls.get("home_per_match"), TEAM_COLORS["home"]),
                mean_bar("away", falls.get("away_per_match"), TEAM_COLORS["away"]),
            ],
            "falls per match",
            "falls",
        ),
        bar_chart(
            [mean_bar("home - away", summary.get("goal_difference"), PALETTE[2])], "goal difference per match", "goals"
        ),
    ]
    parts.append(section("Charts (whiskers: 95 % CI)", charts(*svgs)))
    parts.append(_per_match_section(summary, out_dir))
    return page(title, subtitle, parts)


def _fmt_ci(ci) -> str:
    return f"[{fmt(ci[0])}, {fmt(ci[1])}]" if ci and None not in ci else "n/a"


def _per_match_section(summary: dict, out_dir: str) -> str:
    records = summary.get("per_match") or []
    rows = []
    for r in records:
        seed = r.get("seed")
        rel = match_dir("", seed).replace(os.sep, "/")  # relative to the tournament folder
        rows.append(
            [
                seed,
                f"{r.get('home_goals')} : {r.get('away_goals')}",
                r.get("home_goals", 0) - r.get("away_goals", 0),
                r.get("home_falls"),
                r.get("away_falls"),
                fmt(r.get("real_time_factor")),
                match_links(match_dir(out_dir, seed), rel),
            ]
        )
    bars = [
        Bar(str(r.get("seed")), float(r.get("home_goals", 0) - r.get("away_goals", 0)), None, PALETTE[2])
        for r in records
    ]
    parts = [table(["seed", "score", "goal difference", "home falls", "away falls", "x real time", "files"], rows)]
    if bars:
        parts.append(
            charts(
                bar_chart(bars, "goal difference by seed (home - away)", "goals", width=max(460, 24 * len(bars) + 80))
            )
        )
    return section("Matches", *parts)


# ---- ablation -------------------------------------------------------------------------------------


def _measures(variants: list[dict]) -> list[str]:
    """The known measures in order, then any other interval-valued key a variant has."""
    keys = [k for k in ABLATION_MEASURES if any(k in v for v in variants)]
    for v in variants:
        for k, value in v.items():
            if k not in keys and isinstance(value, dict) and ("mean" in value or "p" in value):
                keys.append(k)
    return keys


def check_ablation(ablation: dict, path: str) -> list[dict]:
    variants = ablation.get("variants")
    if not isinstance(variants, list) or not variants or not all(isinstance(v, dict) and "name" in v for v in variants):
        raise ValueError(
            f"{path}: 'variants' must be a non-empty list of objects with a 'name', as "
            "`hsm-soccer ablation` writes it; run that command again"
        )
    return variants


def build_ablation_report(ablation: dict, path: str = "ablation.json", out_dir: str | None = None) -> str:
    """`out_dir`: the ablation's folder, for links to each match's report (None: no links)."""
    variants = check_ablation(ablation, path)
    colors = {v["name"]: PALETTE[k % len(PALETTE)] for k, v in enumerate(variants)}
    seeds = ablation.get("seeds") or []
    title = f"Ablation: {len(variants)} variants against the {ablation.get('opponent', '?')} team"
    subtitle = (
        f"{len(seeds)} seeds per variant, {fmt(ablation.get('match_seconds'))} simulated seconds per match, "
        f"{esc(ablation.get('perception', '?'))} perception, {esc(ablation.get('workers', '?'))} workers, "
        f"{fmt(ablation.get('wall_seconds'), 4)} s wall time"
    )
    about = table(
        ["variant", "description", "team file", "matches", "failed", "W / D / L", "behaviours per robot"],
        [
            [
                v["name"],
                v.get("description", ""),
                v.get("team_file", ""),
                v.get("matches", ""),
                v.get("failed", ""),
                f"{v.get('wins', '?')} / {v.get('draws', '?')} / {v.get('losses', '?')}",
                v.get("total_behaviors", ""),
            ]
            for v in variants
        ],
    )
    keys = _measures(variants)
    rows = [[ABLATION_MEASURES.get(k, (k, ""))[0]] + [interval(v.get(k)) for v in variants] for k in keys]
    results = table(["measure (mean or rate [95 % CI])"] + [v["name"] for v in variants], rows)
    svgs = []
    for k in keys:
        label, unit = ABLATION_MEASURES.get(k, (k, ""))
        bars = []
        for v in variants:
            stat = v.get(k) or {}
            bars.append(Bar(v["name"], stat.get("p", stat.get("mean")), _ci(stat.get("ci95")), colors[v["name"]]))
        svgs.append(bar_chart(bars, label, unit or "rate", y_range=(0.0, 1.0) if k in _RATES else None))
    if any("total_behaviors" in v for v in variants):
        svgs.append(
            bar_chart(
                [Bar(v["name"], v.get("total_behaviors"), None, colors[v["name"]]) for v in variants],
                "behaviours in the hierarchy per robot",
                "behaviours",
            )
        )
    failed = [v["name"] for v in variants if v.get("failed")]
    warn = f'<p class="warn">variants with failed matches: {esc(", ".join(failed))}</p>' if failed else ""
    sections = [
        warn,
        section("Variants", about),
        section("Results", results),
        section("Charts (whiskers: 95 % CI)", charts(*svgs)),
    ]
    if out_dir is not None and seeds:
        rows = [
            [seed]
            + [
                match_links(
                    match_dir(os.path.join(out_dir, v["name"]), seed), match_dir(v["name"], seed).replace(os.sep, "/")
                )
                for v in variants
            ]
            for seed in seeds
        ]
        sections.append(section("Matches", table(["seed"] + [v["name"] for v in variants], rows)))
    return page(title, subtitle, sections)
