"""KidSize starts: robots stand on the touch line of their own half, walk to their kick-off
positions at READY, and READY ends once all of them stand still on the field."""

import math

from matches.arena import kickoff_formation, touchline_entry
from matches.play.match import MatchSetup, run_match
from matches.referee.game_state import GamePhase

ENTRY = dict(perception="oracle", rerun=False, match_log=False, entry="touchline", seconds=50.0)


def test_touchline_entry_spots_are_in_the_own_half_on_one_touch_line_facing_in():
    for team, side in (("home", -1.0), ("away", 1.0)):
        spots = touchline_entry(team, 4)
        assert all(math.copysign(1, s.x) == side and s.y == 3.0 * side for s in spots)
        assert all(abs(math.remainder(s.yaw - math.atan2(-s.y, 0.0), 2 * math.pi)) < 1e-9 for s in spots)
        xs = sorted(s.x for s in spots)
        assert min(b - a for a, b in zip(xs, xs[1:])) >= 0.75  # lanes that do not cross


def test_robots_walk_in_from_the_touch_line_and_ready_ends_when_they_stand(tmp_path):
    result = run_match(MatchSetup(seed=2, **ENTRY), stop_when=lambda r: r.referee.phase == GamePhase.PLAYING)
    phases = {e["phase"]: e["t"] for e in result["events"] if e["kind"] == "phase"}
    assert 8.0 < phases["SET"] < 45.0, phases  # ended early, after the walk in
    assert result["config"]["entry"] == "touchline"
    every = result["timeline"]["distance_every_s"]
    at_set = int(phases["SET"] / every)
    for team in ("home", "away"):
        start = {f"{team}_{p.number}": p for p in touchline_entry(team)}
        slots = {f"{team}_{p.number}": p for p in kickoff_formation(team)}
        for name, xy in ((n, result["timeline"]["robots"][n]["xy"]) for n in start):
            assert math.hypot(xy[0][0] - start[name].x, xy[0][1] - start[name].y) < 0.2  # began on the line
            x, y = xy[at_set]
            assert abs(y) < 2.7 and math.copysign(1, x) == math.copysign(1, slots[name].x), (name, x, y)


def test_a_team_that_cannot_walk_in_is_set_down_at_its_kick_off_positions():
    """A standing team (brain "stand") has no legs to enter with: it stands in its own half, as
    the rules' manual placement puts robots not in place at SET; the other team walks in."""
    from matches.play.match import _world
    from matches.play.team_file import TeamFile

    world = _world(MatchSetup(**ENTRY, away=TeamFile(brain="stand")))
    teams = {t.name: t.robots for t in world.config.teams}
    on_the_line = [(p.x, p.y) for p in touchline_entry("home", 3)]
    in_formation = [(p.x, p.y) for p in kickoff_formation("away", 3)]
    for robots, expected in ((teams["home"], on_the_line), (teams["away"], in_formation)):
        assert all(math.hypot(r.x - x, r.y - y) < 0.1 for r, (x, y) in zip(robots, expected))
