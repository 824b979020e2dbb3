"""Two halves through the whole match: the teams change ends, the second half's goals go to the
right team, and result.json and the report give each half."""

import json

from matches.play.match import MatchSetup, run_match
from matches.report import write_report
from matches.play.results import without_machine_figures
from matches.play.team_file import TeamFile

#: Two robots a team (a goalie and a field player), oracle, 2 x 20 s of PLAYING: ~50 simulated s.
TWO = TeamFile(robots=2)
HALVES = dict(
    perception="oracle",
    rerun=False,
    home=TWO,
    away=TWO,
    halves=2,
    half_seconds=20.0,
    half_time_seconds=2.0,
    ready_seconds=1.0,
    set_seconds=1.0,
)


def test_two_halves_change_ends_and_credit_the_second_half_goal_to_the_team_attacking_it(tmp_path, goal_hook):
    teleported: list[float] = []
    result = run_match(
        MatchSetup(seed=1, out_dir=str(tmp_path), **HALVES), stop_when=goal_hook(teleported, half=2, playing_s=11.0)
    )
    assert result["final_phase"] == "FINISHED" and not result["partial"]
    first, second = result["halves"]
    assert first["attacks"] == {"home": "+x", "away": "-x"} and second["attacks"] == {"home": "-x", "away": "+x"}
    assert (first["kick_off"], second["kick_off"]) == ("home", "away")
    assert teleported
    put_in = [g for g in result["goals"] if 0 <= g["t"] - teleported[0] < 0.1]
    assert len(put_in) == 1 and put_in[0]["team"] == "away" and put_in[0] in second["goals"]
    for team in ("home", "away"):
        assert first["score"][team] + second["score"][team] == result["score"][team]
    phases = [e["phase"] for e in result["events"] if e["kind"] == "phase"]
    k = phases.index("HALF_TIME")
    assert phases[k - 1] == "PLAYING" and phases[k + 1] == "READY"
    # The robots were carried to their slots on the new side: the home goalie now stands at +x.
    every = result["timeline"]["distance_every_s"]
    goalie = result["timeline"]["robots"]["home_1"]["xy"]
    assert goalie[0][0] < -3.5 and goalie[int(second["start_t"] / every) + 1][0] > 3.5
    on_disk = json.loads((tmp_path / "result.json").read_text())
    assert [h["score"] for h in on_disk["halves"]] == [first["score"], second["score"]]
    write_report(str(tmp_path))
    html = (tmp_path / "report.html").read_text()
    assert "half 1" in html and "half 2" in html and "home -x, away +x" in html


def test_two_halves_are_deterministic():
    setup = MatchSetup(
        seed=4, **{**HALVES, "half_seconds": 3.0, "home": TeamFile(robots=1), "away": TeamFile(robots=1)}
    )
    first, second = run_match(setup), run_match(setup)
    assert len(first["halves"]) == 2
    assert without_machine_figures(first) == without_machine_figures(second)
