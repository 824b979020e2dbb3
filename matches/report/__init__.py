"""Self-contained HTML reports (inline SVG charts, no network) of a match, a tournament or an ablation.

    path = write_report("out/match")   # -> "out/match/report.html"

The kind is read off the files in the folder: ablation.json (an ablation), summary.json (a
tournament; each match's own report is written too), result.json (one match).
"""

from __future__ import annotations

import json
import os

from matches.report.match_report import build_match_report
from matches.report.stats_report import build_ablation_report, build_tournament_report
from matches.play.results import write_text_atomic
from matches.experiments.tournament import match_dir

REPORT_NAME = "report.html"
#: File that marks each kind of output folder, most specific first.
KINDS = (("ablation", "ablation.json"), ("tournament", "summary.json"), ("match", "result.json"))


def detect_kind(out_dir: str) -> str:
    if not os.path.isdir(out_dir):
        raise ValueError(f"{out_dir!r} is not a folder: give the --out folder of a match, tournament or ablation")
    for kind, name in KINDS:
        if os.path.isfile(os.path.join(out_dir, name)):
            return kind
    raise ValueError(
        f"{out_dir!r} has none of ablation.json, summary.json, result.json: give the --out folder "
        "of `hsm-soccer match`, `tournament` or `ablation`"
    )


def _load(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except ValueError as exc:
        raise ValueError(f"{path} is not valid JSON ({exc}); run the command that wrote it again") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path} holds no JSON object; run the command that wrote it again")
    return data


def write_match_report(folder: str) -> str:
    path = os.path.join(folder, REPORT_NAME)
    write_text_atomic(path, build_match_report(_load(os.path.join(folder, "result.json")), folder))
    return path


def _write_match_reports(match_dirs: list[str]) -> None:
    """Each finished (or partial) match of a batch gets its own report, linked from the batch's."""
    for folder in match_dirs:
        if os.path.isfile(os.path.join(folder, "result.json")):
            write_match_report(folder)


def write_report(out_dir: str) -> str:
    """Writes DIR/report.html for whatever DIR holds; returns its path. Bad input: ValueError."""
    kind = detect_kind(out_dir)
    path = os.path.join(out_dir, REPORT_NAME)
    if kind == "match":
        return write_match_report(out_dir)
    if kind == "tournament":
        summary = _load(os.path.join(out_dir, "summary.json"))
        _write_match_reports([match_dir(out_dir, r.get("seed")) for r in summary.get("per_match") or []])
        html = build_tournament_report(summary, out_dir)
    else:
        source = os.path.join(out_dir, "ablation.json")
        ablation = _load(source)
        _write_match_reports(
            [
                match_dir(os.path.join(out_dir, str(v.get("name"))), seed)
                for v in ablation.get("variants") or []
                if isinstance(v, dict)
                for seed in ablation.get("seeds") or []
            ]
        )
        html = build_ablation_report(ablation, source, out_dir)
    write_text_atomic(path, html)
    return path


__all__ = ["REPORT_NAME", "detect_kind", "write_match_report", "write_report"]
