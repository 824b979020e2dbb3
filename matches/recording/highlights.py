"""Highlights: a short clip of each goal and each shot of a match, rendered from its log
(`replay --highlights`), and the list of them that reports link (DIR/highlights/index.json).

A shot is a kick whose path crosses the goal line between the posts (matches/play/play_figures.py);
one that a goal followed within its clip is left to the goal's clip."""

from __future__ import annotations

import json
import os
from dataclasses import replace

from matches.recording.output_dir import HIGHLIGHTS_DIR
from matches.play.results import write_text_atomic
from matches.recording.replay import ReplayOptions, replay

INDEX_NAME = "index.json"


def _result(folder: str) -> dict:
    try:
        with open(os.path.join(folder, "result.json")) as fh:
            result = json.load(fh)
    except (OSError, ValueError):
        return {}
    return result if isinstance(result, dict) else {}


def goals_of(folder: str) -> list[dict]:
    """The goals of the match in `folder` (its result.json), in the order they were scored."""
    return [g for g in _result(folder).get("goals", []) if isinstance(g, dict) and "t" in g]


def moments_of(folder: str, before_s: float) -> list[dict]:
    """Goals and shots, in time order, each {"kind", "t", "team", ...}; a shot that a goal of its
    team followed within `before_s` is dropped (the goal's clip shows it)."""
    goals = [{"kind": "goal", **g} for g in goals_of(folder)]
    shots = [{"kind": "shot", **s} for s in _result(folder).get("shot_events", []) if isinstance(s, dict) and "t" in s]
    shots = [
        s for s in shots if not any(g.get("team") == s.get("team") and 0 <= g["t"] - s["t"] <= before_s for g in goals)
    ]
    return sorted(goals + shots, key=lambda m: m["t"])


def read_highlights(folder: str) -> list[dict]:
    """The clips `write_highlights` made for the match in `folder` that are still there."""
    try:
        with open(os.path.join(folder, HIGHLIGHTS_DIR, INDEX_NAME)) as fh:
            clips = json.load(fh)
    except (OSError, ValueError):
        return []
    return (
        [
            c
            for c in clips
            if isinstance(c, dict)
            and isinstance(c.get("file"), str)
            and os.path.isfile(os.path.join(folder, c["file"]))
        ]
        if isinstance(clips, list)
        else []
    )


def write_highlights(
    folder: str, options: ReplayOptions = ReplayOptions(), before_s: float = 6.0, after_s: float = 3.0
) -> list[dict]:
    """One clip per goal and per shot, DIR/highlights/goal_N.mp4 and shot_N.mp4, from `before_s`
    before it to `after_s` after; the clips' list in DIR/highlights/index.json. Returns that list."""
    if before_s < 0 or after_s < 0:
        raise ValueError("--before and --after must not be negative")
    moments = moments_of(folder, before_s)
    out_dir = os.path.join(folder, HIGHLIGHTS_DIR)
    if moments:
        os.makedirs(out_dir, exist_ok=True)
    clips = []
    counts = {"goal": 0, "shot": 0}
    for moment in moments:
        kind, t = moment["kind"], float(moment["t"])
        counts[kind] += 1
        clip_options = replace(options, t_from=max(0.0, t - before_s), t_to=t + after_s)
        path = os.path.join(out_dir, f"{kind}_{counts[kind]}.mp4")
        written = replay(folder, path, clip_options)
        clips.append(
            {
                "kind": kind,
                "path": path,
                "file": os.path.relpath(path, folder),
                "t": t,
                "team": moment.get("team"),
                "scorer": moment.get("scorer") or moment.get("robot"),
                "half": moment.get("half"),
                "frames": written["frames"],
                "camera": options.camera,
            }
        )
    if moments:
        write_text_atomic(os.path.join(out_dir, INDEX_NAME), json.dumps(clips, indent=1))
    return clips
