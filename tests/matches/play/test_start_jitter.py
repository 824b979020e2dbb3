"""The seed moves the kick-off formation a little, so oracle matches (no sensor noise) differ by
seed; the same seed starts the same way, explicit placements stay exact, and bad values are refused."""

import math

import pytest

from matches.arena import RobotPlacement, kickoff_formation
from matches.play.match import MatchSetup, _world


def _starts(setup: MatchSetup) -> dict[str, tuple[float, float, float]]:
    return {f"{t.name}_{r.number}": (r.x, r.y, r.yaw) for t in _world(setup).config.teams for r in t.robots}


def test_seeds_move_the_formation_within_the_jitter():
    setup = MatchSetup(perception="oracle", seed=1)
    a, b = _starts(setup), _starts(MatchSetup(perception="oracle", seed=2))
    assert a == _starts(MatchSetup(perception="oracle", seed=1))  # same seed, same start
    assert all(a[n] != b[n] for n in a)  # every robot starts elsewhere for another seed
    slots = {f"{team}_{p.number}": (p.x, p.y, p.yaw) for team in ("home", "away") for p in kickoff_formation(team)}
    for name, (x, y, yaw) in a.items():
        sx, sy, syaw = slots[name]
        assert abs(x - sx) <= setup.start_jitter_m and abs(y - sy) <= setup.start_jitter_m
        assert abs(math.remainder(yaw - syaw, 2 * math.pi)) <= math.radians(setup.start_jitter_deg)


def test_no_jitter_and_explicit_placements_are_exact():
    slots = {f"{team}_{p.number}": (p.x, p.y, p.yaw) for team in ("home", "away") for p in kickoff_formation(team)}
    assert _starts(MatchSetup(seed=3, start_jitter_m=0.0, start_jitter_deg=0.0)) == slots
    placed = {"home": (RobotPlacement(1, -1.0, 0.5, 0.3),), "away": (RobotPlacement(1, 1.0, -0.5, 3.0),)}
    assert _starts(MatchSetup(seed=3, placements=placed)) == {"home_1": (-1.0, 0.5, 0.3), "away_1": (1.0, -0.5, 3.0)}


def test_bad_jitter_is_refused():
    with pytest.raises(ValueError, match="start_jitter_m must be in"):
        MatchSetup(start_jitter_m=-0.1)
    with pytest.raises(ValueError, match="start_jitter_m must be in"):
        MatchSetup(start_jitter_m=float("nan"))
    with pytest.raises(ValueError, match="start_jitter_deg must be in"):
        MatchSetup(start_jitter_deg=90.0)


def test_oracle_matches_differ_by_seed():
    """Before the jitter every seed played the same oracle match; now the walks differ."""
    from matches.play.match import run_match

    walked = []
    for seed in (1, 2):
        result = run_match(MatchSetup(seconds=8.0, seed=seed, perception="oracle", rerun=False))
        walked.append({n: r["distance_walked_m"] for n, r in result["robots"].items()})
    assert walked[0] != walked[1]
