"""The report of one match (DIR/report.html from DIR/result.json): score (per half too), a
timeline of goals and game states, each robot's role, state and status over time, ball possession, distance walked,
and the broadcast video when there is one.

The time series come from result.json's `timeline` (matches/play/timeline.py); a result written
before timelines existed still gets the score, the tables and the distance bars.
"""

from __future__ import annotations

import os
from collections import defaultdict

from matches.report.page import Raw, charts, legend, page, section, table
from matches.report.svg import (
    PALETTE,
    TEAM_COLORS,
    Bar,
    Lane,
    LineChart,
    Marker,
    Series,
    bar_chart,
    color_map,
    esc,
    fmt,
    lanes_chart,
    line_chart,
    run_spans,
)

_UNSET = {"-": "#DDDDDD"}  # no role yet (before PLAYING), or no state
STATUS_COLORS = {"playing": "#9AD0A0", "fallen": "#E69F00", "penalized": "#D62728", "removed": "#333333"}
#: Robot events drawn on that robot's chart: kind -> (lane: 0 role, 1 state, 2 status; colour).
_ROBOT_EVENTS = {"fall": (2, "#B35900"), "penalty": (2, "#D62728"), "fault": (2, "#000000")}


def _end_time(result: dict) -> float:
    timeline = result.get("timeline") or {}
    return float(result.get("sim_seconds") or timeline.get("t_end") or 0.0)


def _team_of(name: str, robot: dict) -> str:
    return robot.get("team") or name.split("_")[0]


def durations(runs: list, t_end: float) -> dict[str, float]:
    """Seconds spent in each value of a run-length coded signal."""
    out: dict[str, float] = defaultdict(float)
    for start, end, value in run_spans(runs, t_end):
        out[value] += end - start
    return dict(out)


def _goal_markers(result: dict) -> list[Marker]:
    return [
        Marker(g["t"], f"goal {g['team']} ({g.get('scorer') or 'unknown scorer'})", TEAM_COLORS.get(g["team"], "#000"))
        for g in result.get("goals", [])
    ]


def _timeline_section(result: dict, t_end: float) -> str:
    timeline = result.get("timeline")
    if not timeline:
        return section(
            "Timeline",
            '<p class="none">no timeline in this result.json (written before matches '
            "recorded one): run the match again for the time plots</p>",
        )
    game_colors = color_map(v for _, v in timeline.get("game", []))
    lanes = [
        Lane("game state", timeline.get("game", []), game_colors),
        Lane("ball possession", timeline.get("possession", []), TEAM_COLORS),
    ]
    svg = lanes_chart(lanes, t_end, "game state and ball possession over time", _goal_markers(result))
    share = durations(timeline.get("possession", []), t_end)
    total = sum(share.values()) or 1.0
    bars = [
        Bar(team, 100.0 * share.get(team, 0.0) / total, None, TEAM_COLORS[team]) for team in ("home", "away", "none")
    ]
    shares = bar_chart(bars, "ball possession (% of the match)", "%", width=360, y_range=(0.0, 100.0))
    note = (
        f"<p>Possession: the team of the robot nearest to the ball within {fmt(timeline.get('possession_radius_m'))}"
        f" m (fallen, penalized and removed robots excluded); sampled at {fmt(timeline.get('hz'))} Hz. "
        "Triangles are goals; click one to see it in the video.</p>"
    )
    return section(
        "Timeline",
        legend(game_colors, "game state: "),
        legend(TEAM_COLORS, "possession: "),
        charts(svg),
        note,
        charts(shares),
    )


def _robot_section(result: dict, t_end: float) -> str:
    timeline = result.get("timeline") or {}
    tracks = timeline.get("robots") or {}
    if not tracks:
        return ""
    role_colors = color_map((v for tr in tracks.values() for _, v in tr.get("role", [])), _UNSET)
    state_colors = color_map((v for tr in tracks.values() for _, v in tr.get("state", [])), _UNSET)
    parts = [legend(role_colors, "role: "), legend(STATUS_COLORS, "status: "), legend(state_colors, "state: ")]
    for name, track in tracks.items():
        markers = [
            Marker(e["t"], f"{e['kind']}: {e.get('reason') or e.get('what') or name}", color, lane)
            for e in result.get("events", [])
            if e.get("robot") == name and e["kind"] in _ROBOT_EVENTS
            for lane, color in [_ROBOT_EVENTS[e["kind"]]]
        ]
        markers += [
            Marker(g["t"], f"scored for {g['team']}", TEAM_COLORS.get(g["team"], "#000"), 0)
            for g in result.get("goals", [])
            if g.get("scorer") == name
        ]
        lanes = [
            Lane("role", track.get("role", []), role_colors),
            Lane("state", track.get("state", []), state_colors),
            Lane("status", track.get("status", []), STATUS_COLORS),
        ]
        parts.append(f"<h3>{esc(name)} ({esc(track.get('team', ''))})</h3>")
        parts.append(
            charts(
                lanes_chart(
                    lanes,
                    t_end,
                    f"{name}: role, role-behavior state and status",
                    markers,
                    lane_height=16,
                    label_width=70,
                )
            )
        )
    return section("Robots over time", *parts)


def _robot_colors(names: list[str]) -> dict[str, str]:
    return {name: PALETTE[k % len(PALETTE)] for k, name in enumerate(names)}


def _distance_section(result: dict) -> str:
    robots = result.get("robots", {})
    if not robots:
        return ""
    colors = _robot_colors(list(robots))
    bars = [
        Bar(name, r.get("distance_walked_m"), None, TEAM_COLORS.get(_team_of(name, r), PALETTE[0]))
        for name, r in robots.items()
    ]
    svgs = [bar_chart(bars, "distance walked (m)", "m", width=420)]
    tracks = (result.get("timeline") or {}).get("robots") or {}
    every = float((result.get("timeline") or {}).get("distance_every_s") or 1.0)
    series = [
        Series(
            name,
            [k * every for k in range(len(tr.get("distance_m", [])))],
            tr.get("distance_m", []),
            colors.get(name, PALETTE[0]),
            dashed=tr.get("team") == "away",
        )
        for name, tr in tracks.items()
        if tr.get("distance_m")
    ]
    if series:
        svgs.append(line_chart(LineChart("distance walked over time", "simulated time (s)", "m", series, width=540)))
    return section("Distance walked", charts(*svgs))


def _stats_table(result: dict) -> str:
    rows = []
    for name, r in result.get("robots", {}).items():
        roles: dict[str, float] = r.get("time_per_role_s") or {}
        main_role = max(roles, key=roles.__getitem__) if roles else "-"
        rows.append(
            [
                name,
                _team_of(name, r),
                main_role,
                r.get("falls", 0),
                fmt(r.get("distance_walked_m")),
                r.get("kicks", 0),
                r.get("ball_touches", 0),
                r.get("robot_contacts", 0),
                fmt(r.get("role_changes_per_minute")),
                sum((r.get("flip_flops") or {}).values()),
                len(r.get("faults") or []),
                "yes" if r.get("removed") else "",
            ]
        )
    return table(
        [
            "robot",
            "team",
            "main role",
            "falls",
            "distance (m)",
            "kicks",
            "ball touches",
            "robot contacts",
            "role changes / min",
            "flip-flops",
            "faults",
            "removed",
        ],
        rows,
    )


def _halves_table(result: dict) -> str:
    """One row per half: which way each team attacked (positions are in the fixed field frame),
    the kick-off, the score and shots of that half."""
    halves = result.get("halves") or []
    if not halves:
        return ""
    rows = []
    for h in halves:
        score, shots = h.get("score") or {}, h.get("shots") or {}
        rows.append(
            [
                f"half {h.get('half')}",
                fmt(h.get("start_t"), 4),
                fmt(h.get("end_t"), 4),
                ", ".join(f"{team} {way}" for team, way in (h.get("attacks") or {}).items()),
                h.get("kick_off") or "-",
                f"{score.get('home', 0)} : {score.get('away', 0)}",
                f"{shots.get('home', 0)} : {shots.get('away', 0)}",
            ]
        )
    return table(["half", "from (s)", "to (s)", "attacks", "kick-off", "score home : away", "shots home : away"], rows)


def _half_scores(result: dict) -> str:
    """' (1 : 0, 0 : 2)' for a match of two halves; '' for one half."""
    halves = result.get("halves") or []
    if len(halves) < 2:
        return ""
    parts = [f"{(h.get('score') or {}).get('home', 0)} : {(h.get('score') or {}).get('away', 0)}" for h in halves]
    return f" ({', '.join(parts)})"


def _goals_and_events(result: dict) -> str:
    goals = result.get("goals", [])
    if goals:
        goal_table = table(
            ["t (s)", "half", "team", "scorer"],
            [[fmt(g["t"], 4), g.get("half", 1), g["team"], g.get("scorer") or "-"] for g in goals],
            [f'class="seek" data-t="{float(g["t"]):.2f}"' for g in goals],
        )
    else:
        goal_table = '<p class="none">no goals</p>'
    events = result.get("events", [])
    rows = [
        [fmt(e.get("t"), 4), e.get("kind", ""), ", ".join(f"{k}={v}" for k, v in e.items() if k not in ("t", "kind"))]
        for e in events
    ]
    event_table = (
        f"<details><summary>all {len(events)} events</summary>{table(['t (s)', 'event', 'details'], rows)}</details>"
    )
    return section("Goals and events", _halves_table(result), goal_table, event_table)


def _highlights(folder: str) -> list[dict]:
    """The goal clips of the match in `folder` (highlights/index.json), [] if none."""
    from matches.recording.highlights import read_highlights

    return read_highlights(folder)


def _clip_name(clip: dict) -> str:
    """ "goal 2", "shot 1": from the clip's file name (highlights/goal_2.mp4)."""
    return os.path.splitext(os.path.basename(clip["file"]))[0].replace("_", " ")


def _video_section(out_dir: str) -> str:
    parts = []
    has_log = os.path.isfile(os.path.join(out_dir, "match.mlog"))
    if os.path.isfile(os.path.join(out_dir, "match.mp4")):
        parts.append('<video id="match-video" controls preload="metadata" src="match.mp4"></video>')
    elif has_log:
        parts.append(
            '<p class="none">no video: <code>hsm-soccer replay DIR</code> renders one from this '
            "match's log (match.mlog)</p>"
        )
    else:
        parts.append('<p class="none">no video (run the match with --video for match.mp4)</p>')
    clips = _highlights(out_dir)
    if clips:
        items = "".join(
            f'<figure class="clip"><video controls preload="metadata" src="{esc(c["file"])}"></video>'
            f"<figcaption>{esc(_clip_name(c))}: {esc(c.get('team'))} at {fmt(c.get('t'), 4)} s "
            f"({esc(c.get('scorer') or '?')})</figcaption></figure>"
            for c in clips
        )
        parts.append(f"<h3>Highlights</h3>{items}")
    if os.path.isfile(os.path.join(out_dir, "match.rrd")):
        parts.append(
            "<p>The rerun recording is match.rrd in this folder (open it with <code>hsm-soccer view DIR</code>).</p>"
        )
    return section("Video", *parts)


def build_match_report(result: dict, out_dir: str) -> str:
    """The HTML of one match's report; `out_dir` is where the video (if any) lies beside it."""
    score = result.get("score") or {}
    config = result.get("config") or {}
    title = f"home {score.get('home', 0)} : {score.get('away', 0)} away{_half_scores(result)}"
    home, away = (config.get("home") or {}).get("source"), (config.get("away") or {}).get("source")
    subtitle = (
        f"seed {esc(result.get('seed'))}, {esc(config.get('perception', '?'))} perception, "
        f"{fmt(result.get('sim_seconds'), 4)} simulated seconds, final phase {esc(result.get('final_phase'))}; "
        f"home team {esc(home or 'default')}, away team {esc(away or 'default')}; "
        f"{fmt(result.get('real_time_factor'))}x real time"
    )
    banner = ""
    if result.get("partial"):
        banner = f'<p class="warn">partial result: {esc(result.get("interrupted") or "the match did not finish")}</p>'
    t_end = _end_time(result)
    sections = [
        banner,
        _video_section(out_dir),
        _goals_and_events(result),
        _timeline_section(result, t_end),
        section("Robots", _stats_table(result)),
        _robot_section(result, t_end),
        _distance_section(result),
    ]
    return page(f"Match: {title}", subtitle, sections)


def match_links(folder: str, rel: str) -> Raw:
    """Links to one match's report and result.json from a page `rel` folders above it."""
    links = [
        f'<a href="{esc(rel + "/" + name)}">{label}</a>'
        for name, label in (("report.html", "report"), ("result.json", "result.json"), ("match.mp4", "video"))
        if os.path.isfile(os.path.join(folder, name))
    ]
    links += [f'<a href="{esc(rel + "/" + c["file"])}">{esc(_clip_name(c))}</a>' for c in _highlights(folder)]
    return Raw(" ".join(links))
