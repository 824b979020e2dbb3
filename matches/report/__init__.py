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
from matches.results import write_text_atomic

REPORT_NAME = "report.html"
#: File that marks each kind of output folder, most specific first.
KINDS = (("ablation", "ablation.json"), ("tournament", "summary.json"), ("match", "result.json"))


def detect_kind(out_dir: str) -> str:
    if not os.path.isdir(out_dir):
        raise ValueError(f"{out_dir!r} is not a folder: give the --out folder of a match, tournament or ablation")
    for kind, name in KINDS:
        if os.path.isfile(os.path.join(out_dir, name)):
            return kind
    raise ValueError(f"{out_dir!r} has none of ablation.json, summary.json, result.json: give the --out folder "
                     "of `hsm-soccer match`, `tournament` or `ablation`")


def _load(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except ValueError as exc:
        raise ValueError(f"{path} is not valid JSON ({exc}); run the command that wrote it again") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path} holds no JSON object; run the command that wrote it again")
    return data


def write_match_report(match_dir: str) -> str:
    path = os.path.join(match_dir, REPORT_NAME)
    write_text_atomic(path, build_match_report(_load(os.path.join(match_dir, "result.json")), match_dir))
    return path


def write_report(out_dir: str) -> str:
    """Writes DIR/report.html for whatever DIR holds; returns its path. Bad input: ValueError."""
    kind = detect_kind(out_dir)
    path = os.path.join(out_dir, REPORT_NAME)
    if kind == "match":
        return write_match_report(out_dir)
    if kind == "tournament":
        summary = _load(os.path.join(out_dir, "summary.json"))
        for record in summary.get("per_match") or []:
            match_dir = os.path.join(out_dir, "matches", f"seed_{record.get('seed')}")
            if os.path.isfile(os.path.join(match_dir, "result.json")):
                write_match_report(match_dir)
        html = build_tournament_report(summary, out_dir)
    else:
        source = os.path.join(out_dir, "ablation.json")
        html = build_ablation_report(_load(source), source)
    write_text_atomic(path, html)
    return path


__all__ = ["REPORT_NAME", "detect_kind", "write_match_report", "write_report"]
