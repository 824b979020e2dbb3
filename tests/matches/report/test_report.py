"""HTML reports: builders on fixtures (a match with goals, a tournament summary, an ablation.json),
the `hsm-soccer report` command, and the pages in headless Chromium (plots drawn, no JS errors)."""

import json
import os
import re

import pytest

from matches.cli import main
from matches.play.play_figures import SUMMARY_FIGURES
from matches.report import detect_kind, write_report
from matches.report.stats_report import ABLATION_MEASURES
from matches.report.svg import Bar, bar_chart, nice_ticks, run_spans
from matches.play.results import write_json_atomic
from matches.play.timeline import MatchTimeline, RobotSample
from matches.experiments.tournament import TournamentConfig, mean_interval, summarize, wilson_interval

# ---- fixtures ----------------------------------------------------------------------------------------


def _match_result(seed: int = 3, with_timeline: bool = True) -> dict:
    """A 20 s match: home_2 scores at 12.4 s, away_2 at 17.0 s; away_2 falls at 9.0 s."""
    tl = MatchTimeline(hz=5.0)
    for k in range(0, 2000):
        t = k * 0.01
        if not tl.due(t):
            continue
        phase = "READY" if t < 5 else "SET" if t < 6 else "PLAYING"
        robots = {}
        for name, team, x in (("home_2", "home", -0.3 - 0.02 * t), ("away_2", "away", 0.8)):
            role = "-" if t < 6 else "Attacker"
            state = "Game.Ready" if t < 6 else ("Attacker.ApproachBall" if t < 10 else "Attacker.Kick")
            status = "fallen" if name == "away_2" and 9.0 <= t < 11.0 else "playing"
            robots[name] = RobotSample(team, role, state, status, (x, 0.0), 0.1 * t)
        tl.sample(t, phase, (0.0, 0.0), robots)
    robot = {
        "falls": 0,
        "distance_walked_m": 2.0,
        "kicks": 1,
        "ball_touches": 2,
        "robot_contacts": 0,
        "role_changes": 0,
        "role_changes_per_minute": 0.0,
        "time_per_role_s": {"Attacker": 14.0},
        "time_per_state_s": {},
        "state_transitions": {},
        "flip_flops": {"Attacker": 1},
        "faults": [],
        "removed": False,
    }
    result = {
        "score": {"home": 1, "away": 1},
        "goals": [{"t": 12.4, "team": "home", "scorer": "home_2"}, {"t": 17.0, "team": "away", "scorer": "away_2"}],
        "robots": {"home_2": {"team": "home", **robot}, "away_2": {"team": "away", **robot, "falls": 1}},
        "events": [
            {"t": 0.0, "kind": "phase", "phase": "READY", "half": 1},
            {"t": 9.0, "kind": "fall", "robot": "away_2"},
            {"t": 12.4, "kind": "goal", "team": "home", "scorer": "home_2"},
        ],
        "final_phase": "FINISHED",
        "sim_seconds": 20.0,
        "wall_seconds": 11.0,
        "real_time_factor": 1.8,
        "seed": seed,
        "partial": False,
        "interrupted": None,
        "config": {"perception": "oracle", "home": {"source": "default"}, "away": {"source": "default"}},
    }
    if with_timeline:
        result["timeline"] = tl.as_dict()
    return result


def _tournament_dir(root) -> str:
    out = os.path.join(str(root), "tournament")
    records = []
    for seed, (h, a) in enumerate([(2, 0), (1, 1), (0, 1), (3, 1)]):
        records.append(
            {
                "seed": seed,
                "home_goals": h,
                "away_goals": a,
                "home_falls": seed,
                "away_falls": 1,
                "real_time_factor": 2.0,
                "sim_seconds": 20.0,
                "wall_seconds": 10.0,
            }
        )
        result = _match_result(seed)
        result["score"] = {"home": h, "away": a}
        write_json_atomic(os.path.join(out, "matches", f"seed_{seed}", "result.json"), result)
    summary = summarize(
        records, [], TournamentConfig(matches=4, seconds=20.0, perception="oracle", out_dir=out), 40.0, []
    )
    write_json_atomic(os.path.join(out, "summary.json"), summary)
    return out


def _rate(k: int, n: int) -> dict:
    return {"p": round(k / n, 4), "ci95": list(wilson_interval(k, n))}


ABLATION_VARIANTS = {  # name -> (wins, draws, losses, falls per match, CPU ms per tick)
    "hsm_fusion": (3, 1, 0, [1.0, 2.0, 0.0, 1.0], [0.21, 0.25, 0.22, 0.24]),
    "flat_fusion": (1, 1, 2, [3.0, 2.0, 4.0, 2.0], [0.61, 0.66, 0.58, 0.64]),
    "no_hysteresis": (0, 2, 2, [2.0, 2.0, 1.0, 3.0], [0.2, 0.2, 0.2, 0.2]),
}


def _ablation_dir(root) -> str:
    out = os.path.join(str(root), "ablation")
    variants = []
    for name, (w, d, lo, falls, cpu) in ABLATION_VARIANTS.items():
        n = w + d + lo
        variants.append(
            {
                "name": name,
                "description": f"the {name} variant",
                "team_file": f"matches/teams/ablation/{name}.toml",
                "matches": n,
                "failed": 0,
                "wins": w,
                "draws": d,
                "losses": lo,
                "win_rate": _rate(w, n),
                "draw_rate": _rate(d, n),
                "loss_rate": _rate(lo, n),
                "goals_for": mean_interval([1.0, 2.0, 0.0, 1.0]),
                "goals_against": mean_interval([0.0, 1.0, 1.0, 0.0]),
                "falls": mean_interval(falls),
                "robot_contacts": mean_interval([4.0, 5.0, 3.0, 6.0]),
                "flip_flops_per_min": mean_interval([0.5, 1.5, 1.0, 1.0]),
                "role_changes_per_min": mean_interval([2.0, 3.0, 2.5, 2.5]),
                "behavior_cpu_ms_per_tick": mean_interval(cpu),
                "active_behaviors_per_tick": mean_interval([9.0] * 4),
                "total_behaviors": 31,
                **{key: mean_interval([0.5, 1.0, 1.5, 1.0]) for key in SUMMARY_FIGURES},
            }
        )
    for name, seed in (("hsm_fusion", 0), ("flat_fusion", 2)):  # two of the matches' folders
        write_json_atomic(os.path.join(out, name, "matches", f"seed_{seed}", "result.json"), _match_result(seed))
    write_json_atomic(
        os.path.join(out, "ablation.json"),
        {
            "kind": "ablation",
            "opponent": "default",
            "perception": "camera",
            "match_seconds": 30.0,
            "seeds": [0, 1, 2, 3],
            "workers": 2,
            "wall_seconds": 1234.5,
            "variants": variants,
        },
    )
    return out


def _svgs(html: str) -> dict[str, str]:
    """Each chart's title -> its SVG markup."""
    return {m.group(1): m.group(0) for m in re.finditer(r'<svg class="chart".*?<title>(.*?)</title>.*?</svg>', html)}


def _assert_self_contained(html: str) -> None:
    for ref in re.findall(r'(?:src|href)="([^"]*)"', html):
        assert not re.match(r"^[a-z]+:|^//", ref), f"report loads {ref} from elsewhere"
    assert "<link" not in html and "@import" not in html


# ---- builders ----------------------------------------------------------------------------------------


def test_match_report_has_score_goals_timeline_and_each_robots_role_and_state(tmp_path):
    write_json_atomic(str(tmp_path / "result.json"), _match_result())
    assert detect_kind(str(tmp_path)) == "match"
    path = write_report(str(tmp_path))
    assert path == str(tmp_path / "report.html")
    html = open(path, encoding="utf-8").read()
    _assert_self_contained(html)
    assert "home 1 : 1 away" in html
    for t in ("12.4", "17"):  # the goals table rows seek the video
        assert f'data-t="{float(t):.2f}"' in html
    svgs = _svgs(html)
    timeline = svgs["game state and ball possession over time"]
    assert timeline.count("goal home (home_2)") == 1 and timeline.count("goal away (away_2)") == 1
    away = svgs["away_2: role, role-behavior state and status"]
    # state runs: Game.Ready, ApproachBall from 6 s, Kick from 10 s; status: the fall from 9 to 11 s
    assert re.findall(r"<title>state: ([^ ]+) \(", away) == ["Game.Ready", "Attacker.ApproachBall", "Attacker.Kick"]
    assert "status: fallen (9.0-11.0 s)" in away and "fall: away_2" in away
    # home_2 (x = -0.3 - 0.02 t) is within 0.5 m of the ball until 10 s, away_2 (0.8 m) never: half and half
    share = svgs["ball possession (% of the match)"]
    assert "<title>home: 50" in share and "<title>none: 50" in share and "<title>away: 0" in share
    assert "distance walked over time" in svgs and "distance walked (m)" in svgs
    assert "no video" in html and "<video" not in html


def test_match_report_embeds_the_video_when_there_is_one(tmp_path):
    write_json_atomic(str(tmp_path / "result.json"), _match_result())
    (tmp_path / "match.mp4").write_bytes(b"\x00")
    html = open(write_report(str(tmp_path)), encoding="utf-8").read()
    assert re.search(r'<video id="match-video"[^>]* src="match.mp4"', html) and "no video" not in html


def test_match_report_without_a_timeline_keeps_score_tables_and_distance(tmp_path):
    result = _match_result(with_timeline=False)
    result["partial"], result["interrupted"] = True, "interrupted (SIGINT)"
    write_json_atomic(str(tmp_path / "result.json"), result)
    html = open(write_report(str(tmp_path)), encoding="utf-8").read()
    assert "no timeline in this result.json" in html and "partial result: interrupted (SIGINT)" in html
    assert list(_svgs(html)) == ["distance walked (m)"]


def test_tournament_report_tables_ci_whiskers_and_per_match_reports(tmp_path):
    out = _tournament_dir(tmp_path)
    summary = json.load(open(os.path.join(out, "summary.json")))
    html = open(write_report(out), encoding="utf-8").read()
    _assert_self_contained(html)
    lo, hi = summary["win_rate_ci95"]
    assert f"[{lo:.3g}, {hi:.3g}]" in html  # 2 wins of 4, Wilson interval
    gd = summary["goal_difference"]
    assert f"[{gd['ci95'][0]:.3g}, {gd['ci95'][1]:.3g}]" in html
    svgs = _svgs(html)
    assert svgs["home win / draw / loss rate"].count('class="mark whisker"') == 3
    assert svgs["goals per match"].count('class="mark whisker"') == 2
    assert svgs["goal difference by seed (home - away)"].count('<rect class="mark"') == 4
    for seed in range(4):  # each match got its report, linked from the table
        assert os.path.isfile(os.path.join(out, "matches", f"seed_{seed}", "report.html"))
        assert f'href="matches/seed_{seed}/report.html"' in html


def test_ablation_report_has_every_variant_and_measure_with_its_interval(tmp_path):
    out = _ablation_dir(tmp_path)
    assert detect_kind(out) == "ablation"
    html = open(write_report(out), encoding="utf-8").read()
    _assert_self_contained(html)
    data = json.load(open(os.path.join(out, "ablation.json")))
    svgs = _svgs(html)
    for name, seed in (("hsm_fusion", 0), ("flat_fusion", 2)):  # each match's report, linked
        assert os.path.isfile(os.path.join(out, name, "matches", f"seed_{seed}", "report.html"))
        assert f'href="{name}/matches/seed_{seed}/report.html"' in html
    assert html.count('/report.html"') == 2
    for key, (label, _) in ABLATION_MEASURES.items():  # one bar and one whisker per variant
        assert svgs[label].count('<rect class="mark"') == 3, key
        assert svgs[label].count('class="mark whisker"') == 3, key
    for v in data["variants"]:
        assert v["name"] in html and v["description"] in html
        falls = v["falls"]
        assert f"{falls['mean']:.3g} [{falls['ci95'][0]:.3g}, {falls['ci95'][1]:.3g}]" in html


def test_bar_heights_and_whiskers_are_to_scale():
    svg = bar_chart([Bar("a", 1.0, (0.5, 1.5)), Bar("b", 2.0, (1.0, 3.0))], "t", y_range=(0.0, 4.0), height=246)
    heights = [float(h) for h in re.findall(r'<rect class="mark"[^>]* height="([\d.]+)"', svg)]
    assert heights[1] == pytest.approx(2 * heights[0], rel=0.01)
    ys = [float(y) for y in re.findall(r'<g class="mark whisker".*?y1="([\d.]+)" x2="[\d.]+" y2="([\d.]+)"', svg)[1]]
    assert abs(ys[0] - ys[1]) == pytest.approx(heights[1], rel=0.01)  # CI 1..3 spans two units, like bar b


def test_ticks_and_spans():
    assert nice_ticks(0, 20, 4) == [0, 5, 10, 15, 20]
    assert nice_ticks(-0.3, 0.3, 6) == pytest.approx([-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3])
    assert run_spans([[0.0, "a"], [2.0, "b"]], 5.0) == [(0.0, 2.0, "a"), (2.0, 5.0, "b")]


def test_bad_folders_get_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="is not a folder"):
        write_report(str(tmp_path / "missing"))
    with pytest.raises(ValueError, match="none of ablation.json, summary.json, result.json"):
        write_report(str(tmp_path))
    (tmp_path / "result.json").write_text("{ truncated")
    with pytest.raises(ValueError, match="result.json is not valid JSON"):
        write_report(str(tmp_path))
    write_json_atomic(str(tmp_path / "ablation.json"), {"kind": "ablation", "variants": []})
    with pytest.raises(ValueError, match="'variants' must be a non-empty list"):
        write_report(str(tmp_path))


def test_report_command_writes_the_report_or_says_what_is_wrong(tmp_path, capsys):
    write_json_atomic(str(tmp_path / "result.json"), _match_result())
    assert main(["report", str(tmp_path)]) == 0
    assert (tmp_path / "report.html").is_file()
    assert [p for p in os.listdir(tmp_path) if p.startswith(".tmp-")] == []  # written atomically
    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "is not a folder" in capsys.readouterr().err


# ---- in a browser ------------------------------------------------------------------------------------

_PROBE = """() => Array.from(document.querySelectorAll('svg.chart')).map(svg => {
    const box = svg.getBoundingClientRect();
    const marks = Array.from(svg.querySelectorAll('.mark'));
    const drawn = marks.filter(m => { const b = m.getBBox();  // a bar needs an area, a line a length
        return m.tagName === 'rect' ? b.width > 0 && b.height > 0 : b.width > 0 || b.height > 0; }).length;
    return {title: svg.querySelector('title').textContent, width: box.width, height: box.height,
            marks: marks.length, drawn: drawn};
})"""


def _render(browser, path: str) -> list[dict]:
    """Opens the report; asserts no script errors; returns each chart's size and drawn marks."""
    page = browser.new_page()
    errors = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
    page.on("request", lambda req: errors.append(f"request {req.url}") if not req.url.startswith("file:") else None)
    page.goto("file://" + os.path.abspath(path))
    page.wait_for_load_state("load")
    charts = page.evaluate(_PROBE)
    page.close()
    assert errors == []
    for chart in charts:
        assert chart["width"] > 0 and chart["height"] > 0 and chart["marks"] > 0, chart
        assert chart["drawn"] == chart["marks"], chart
    return charts


def test_reports_render_in_headless_chromium(tmp_path, browser):
    match_dir = tmp_path / "match"
    write_json_atomic(str(match_dir / "result.json"), _match_result())
    charts = _render(browser, write_report(str(match_dir)))
    assert len(charts) == 6  # timeline, possession share, two robots, two distance charts
    charts = _render(browser, write_report(_tournament_dir(tmp_path)))
    assert len(charts) == 5
    _render(browser, os.path.join(_tournament_dir(tmp_path), "matches", "seed_0", "report.html"))
    charts = _render(browser, write_report(_ablation_dir(tmp_path)))
    assert len(charts) == len(ABLATION_MEASURES) + 1  # every measure (play figures too) and the behaviour count


def test_a_real_short_match_report_renders_with_its_video(tmp_path, browser):
    from matches.play.match import MatchSetup, run_match

    run_match(
        MatchSetup(
            seconds=5,
            seed=2,
            out_dir=str(tmp_path),
            perception="oracle",
            video=True,
            rerun=False,
            ready_seconds=1.0,
            set_seconds=1.0,
        )
    )
    assert main(["report", str(tmp_path)]) == 0
    result = json.load(open(tmp_path / "result.json"))
    assert {r for r in result["timeline"]["robots"]} == set(result["robots"])
    charts = _render(browser, str(tmp_path / "report.html"))
    assert len(charts) == 2 + len(result["robots"]) + 2
    page = browser.new_page()
    page.goto("file://" + str(tmp_path / "report.html"))
    duration = page.evaluate("""() => new Promise(done => { const v = document.getElementById('match-video');
        if (v.readyState >= 1) { done(v.duration); } else { v.onloadedmetadata = () => done(v.duration);
        v.onerror = () => done(-1); } })""")
    page.close()
    assert duration == pytest.approx(result["sim_seconds"], abs=0.5)  # the browser plays the H.264 video
