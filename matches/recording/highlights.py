"""Highlights: a short clip of each goal of a match, rendered from its log (`replay --highlights`),
and the list of them that reports link (DIR/highlights/index.json)."""

from __future__ import annotations

import json
import os
from dataclasses import replace

from matches.recording.output_dir import HIGHLIGHTS_DIR
from matches.play.results import write_text_atomic
from matches.recording.replay import ReplayOptions, replay

INDEX_NAME = "index.json"


def goals_of(folder: str) -> list[dict]:
    """The goals of the match in `folder` (its result.json), in the order they were scored."""
    try:
        with open(os.path.join(folder, "result.json")) as fh:
            result = json.load(fh)
    except (OSError, ValueError):
        return []
    return [g for g in result.get("goals", []) if isinstance(g, dict) and "t" in g]


def read_highlights(folder: str) -> list[dict]:
    """The clips `write_highlights` made for the match in `folder` that are still there."""
    try:
        with open(os.path.join(folder, HIGHLIGHTS_DIR, INDEX_NAME)) as fh:
            clips = json.load(fh)
    except (OSError, ValueError):
        return []
    return [c for c in clips if isinstance(c, dict) and isinstance(c.get("file"), str)
            and os.path.isfile(os.path.join(folder, c["file"]))] if isinstance(clips, list) else []


def write_highlights(folder: str, options: ReplayOptions = ReplayOptions(), before_s: float = 6.0,
                     after_s: float = 3.0) -> list[dict]:
    """One clip per goal, DIR/highlights/goal_N.mp4, from `before_s` before it to `after_s` after;
    the clips' list in DIR/highlights/index.json. Returns that list."""
    if before_s < 0 or after_s < 0:
        raise ValueError("--before and --after must not be negative")
    goals = goals_of(folder)
    out_dir = os.path.join(folder, HIGHLIGHTS_DIR)
    if goals:
        os.makedirs(out_dir, exist_ok=True)
    clips = []
    for number, goal in enumerate(goals, start=1):
        t = float(goal["t"])
        clip_options = replace(options, t_from=max(0.0, t - before_s), t_to=t + after_s)
        path = os.path.join(out_dir, f"goal_{number}.mp4")
        written = replay(folder, path, clip_options)
        clips.append({"path": path, "file": os.path.relpath(path, folder), "goal_t": t,
                      "team": goal.get("team"), "scorer": goal.get("scorer"), "half": goal.get("half"),
                      "frames": written["frames"], "camera": options.camera})
    if goals:
        write_text_atomic(os.path.join(out_dir, INDEX_NAME), json.dumps(clips, indent=1))
    return clips
