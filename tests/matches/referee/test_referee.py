"""The referee's rules, checked with plain numbers (no simulator)."""

import math

import pytest

from matches.referee import (
    EndsChanged,
    FallCounted,
    GamePhase,
    Goal,
    Penalty,
    PhaseChange,
    PlaceBall,
    PlaceRobot,
    Referee,
    RefereeConfig,
    Restart,
    RobotTruth,
    SetPlay,
)

FAST = RefereeConfig(half_seconds=60, halves=2, ready_seconds=2, set_seconds=1)
R = 0.0725


def robots(fallen=()):
    return [
        RobotTruth("home_1", "home", -1, 0, "home_1" in fallen),
        RobotTruth("away_1", "away", 1, 0, "away_1" in fallen),
    ]


def to_playing(ref, t=0.0):
    """Steps the referee through INITIAL, READY and SET; returns the time PLAYING began."""
    while ref.phase != GamePhase.PLAYING:
        ref.update(t, (0, 0, R), robots(), [])
        t += 0.01
    return t


def test_phases_run_initial_ready_set_playing():
    ref = Referee(("home", "away"), FAST)
    seen = []
    t = 0.0
    while ref.phase != GamePhase.PLAYING:
        ref.update(t, (0, 0, R), robots(), [])
        if not seen or seen[-1] != ref.phase:
            seen.append(ref.phase)
        t += 0.01
    assert seen == [GamePhase.READY, GamePhase.SET, GamePhase.PLAYING]
    assert ref.view(t).kicking_team == "home"


def test_goal_counts_once_and_restarts_with_kickoff_for_the_other_team():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    ref.update(t, (1.0, 0, R), robots(), ["home_1"])  # ball in play, touched by home_1
    ref.update(t + 0.01, (2.0, 0, R), robots(), ["away_1"])  # and by an opponent: not direct
    goals = []
    for i in range(50):  # the ball sits in the goal for half a second
        out = ref.update(t + 0.02 + i * 0.01, (4.5 + R + 0.05, 0.3, R), robots(), [])
        goals += [e for e in out.events if isinstance(e, Goal)]
    assert len(goals) == 1
    assert goals[0].team == "home" and goals[0].scorer == "away_1"
    assert ref.score == {"home": 1, "away": 0}
    assert ref.phase == GamePhase.READY and ref.kicking_team == "away"


def test_ball_on_the_line_is_not_a_goal():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    ref.update(t, (4.5 + R - 0.01, 0.0, R), robots(), ["home_1", "away_1"])
    assert ref.score["home"] == 0 and ref.phase == GamePhase.PLAYING


def test_ball_wide_of_the_posts_or_over_the_bar_is_not_a_goal():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    out = ref.update(t, (4.7, 1.5, R), robots(), ["home_1", "away_1"])
    assert ref.score["home"] == 0
    assert any(isinstance(e, Restart) for e in out.events)


def test_no_goal_directly_from_kickoff():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    out = ref.update(t, (4.7, 0, R), robots(), ["home_1"])
    assert ref.score["home"] == 0
    restart = next(e for e in out.events if isinstance(e, Restart))
    assert restart.kind == SetPlay.GOAL_KICK and restart.team == "away"


def test_throw_in_for_the_other_team_where_the_ball_left():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    out = ref.update(t, (1.5, 3.0 + R + 0.01, R), robots(), ["home_1"])
    restart = next(e for e in out.events if isinstance(e, Restart))
    assert restart.kind == SetPlay.THROW_IN and restart.team == "away"
    place = next(p for p in out.placements if isinstance(p, PlaceBall))
    assert (place.x, place.y) == pytest.approx((1.5, 3.0))
    assert ref.view(t).set_play == SetPlay.THROW_IN


def test_the_ball_is_put_back_clear_of_a_robot_standing_at_the_spot():
    """Placed into the feet of the robot that knocked it out, the ball went out again at once
    (five throw-ins in one second): the spot slides along the touch line until it is clear."""
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    at_line = [RobotTruth("home_1", "home", 1.55, 2.9, False), RobotTruth("away_1", "away", 1, 0, False)]
    out = ref.update(t, (1.5, 3.0 + R + 0.01, R), at_line, ["home_1"])
    place = next(p for p in out.placements if isinstance(p, PlaceBall))
    assert place.y == pytest.approx(3.0)
    assert abs(place.x - 1.5) <= 0.5
    assert ((place.x - 1.55) ** 2 + (place.y - 2.9) ** 2) ** 0.5 >= FAST.placement_clearance_m


def test_goal_line_out_corner_when_defenders_touched_last_else_goal_kick():
    ref = Referee(("home", "away"), FAST)
    t = to_playing(ref)
    out = ref.update(t, (4.7, -2.0, R), robots(), ["home_1", "away_1"])  # away defends +x
    restart = next(e for e in out.events if isinstance(e, Restart))
    assert restart.kind == SetPlay.CORNER_KICK and restart.team == "home"
    assert (restart.x, restart.y) == pytest.approx((4.5, -3.0))
    out = ref.update(t + 0.01, (-4.7, 2.0, R), robots(), ["away_1"])  # home defends -x
    restart = next(e for e in out.events if isinstance(e, Restart))
    assert restart.kind == SetPlay.GOAL_KICK and restart.team == "home"
    assert restart.x == pytest.approx(-3.5)


def test_dropped_ball_when_stuck():
    ref = Referee(("home", "away"), RefereeConfig(half_seconds=600, ready_seconds=1, set_seconds=1, stuck_seconds=5))
    t = to_playing(ref)
    kinds = []
    for i in range(700):
        out = ref.update(t + i * 0.01, (1.0, 1.0, R), robots(), [])
        kinds += [e.kind for e in out.events if isinstance(e, Restart)]
    assert kinds == [SetPlay.DROPPED_BALL]


def test_fall_counted_then_removal_after_twenty_seconds_and_return():
    ref = Referee(("home", "away"), RefereeConfig(half_seconds=600, ready_seconds=1, set_seconds=1))
    t = to_playing(ref)
    events, placements = [], []
    for i in range(3300):  # 33 s lying down
        out = ref.update(t + i * 0.01, (0, 0, R), robots(fallen=("home_1",)), [])
        events += out.events
        placements += out.placements
    falls = [e for e in events if isinstance(e, FallCounted)]
    penalties = [e for e in events if isinstance(e, Penalty)]
    assert len(falls) >= 1 and falls[0].robot == "home_1"
    assert penalties and penalties[0].t == pytest.approx(t + 20.0, abs=0.02)
    assert any(isinstance(p, PlaceRobot) and p.penalized and p.robot == "home_1" for p in placements)
    ret = [p for p in placements if isinstance(p, PlaceRobot) and not p.penalized]
    assert ret and ret[0].x == pytest.approx(-3.0) and abs(ret[0].y) == pytest.approx(3.0)


def test_halves_and_finish():
    ref = Referee(
        ("home", "away"), RefereeConfig(half_seconds=3, halves=2, ready_seconds=1, set_seconds=1, half_time_seconds=1)
    )
    t = 0.0
    phases = []
    while ref.phase != GamePhase.FINISHED and t < 30:
        ref.update(t, (0, 0, R), robots(), [])
        if not phases or phases[-1] != (ref.phase, ref.half):
            phases.append((ref.phase, ref.half))
        t += 0.01
    assert (GamePhase.PLAYING, 2) in phases and phases[-1] == (GamePhase.FINISHED, 2)
    assert 10.5 < t < 12  # 2 x (1 s READY + 1 s SET + 3 s play) + 1 s break


HALVES = RefereeConfig(half_seconds=3, halves=2, ready_seconds=1, set_seconds=1, half_time_seconds=2)


def to_second_half(ref, t=0.0):
    """Plays the first half out (no goals); returns the time and every event up to PLAYING of half 2."""
    events = []
    while not (ref.half == 2 and ref.phase == GamePhase.PLAYING):
        events += ref.update(t, (0, 0, R), robots(), []).events
        t += 0.01
    return t, events


def test_teams_change_ends_at_half_time():
    ref = Referee(("home", "away"), HALVES)
    assert ref.attacking_sign("home") == 1 and ref.attacking_sign("away") == -1
    _, events = to_second_half(ref)
    assert ref.attacking_sign("home") == -1 and ref.attacking_sign("away") == 1
    changed = [e for e in events if isinstance(e, EndsChanged)]
    assert len(changed) == 1 and changed[0].half == 2 and changed[0].plus_x_team == "away"


def test_half_time_break_comes_before_ready_and_lasts_its_seconds():
    ref = Referee(("home", "away"), HALVES)
    _, events = to_second_half(ref)
    phases = [(e.phase, e.half, e.t) for e in events if isinstance(e, PhaseChange)]
    k = next(i for i, p in enumerate(phases) if p[0] == GamePhase.HALF_TIME)
    assert phases[k - 1][0] == GamePhase.PLAYING and phases[k + 1][:2] == (GamePhase.READY, 2)
    assert phases[k + 1][2] - phases[k][2] == pytest.approx(2.0, abs=0.02)


def test_second_half_kick_off_goes_to_the_team_that_did_not_kick_off_the_first():
    ref = Referee(("home", "away"), HALVES)
    assert ref.kicking_team == "home"
    t, _ = to_second_half(ref)
    assert ref.view(t).kicking_team == "away" and ref.view(t).half == 2


def test_a_goal_over_the_plus_x_line_in_the_second_half_counts_for_the_team_now_attacking_it():
    ref = Referee(("home", "away"), HALVES)
    t, _ = to_second_half(ref)
    ref.update(t, (-1.0, 0, R), robots(), ["away_1"])
    ref.update(t + 0.01, (2.0, 0, R), robots(), ["home_1"])  # a home touch last: an own goal
    out = ref.update(t + 0.02, (4.5 + R + 0.05, 0.3, R), robots(), [])
    goals = [e for e in out.events if isinstance(e, Goal)]
    assert len(goals) == 1 and goals[0].team == "away" and goals[0].half == 2
    assert ref.score == {"home": 0, "away": 1} and ref.kicking_team == "home"


def test_second_half_goal_kick_and_penalty_re_entry_follow_the_new_ends():
    ref = Referee(
        ("home", "away"), RefereeConfig(half_seconds=40, halves=2, ready_seconds=1, set_seconds=1, half_time_seconds=1)
    )
    t, _ = to_second_half(ref)
    out = ref.update(t, (4.5 + R + 0.05, 1.5, R), robots(), ["away_1"])  # away shoots wide of +x
    restart = next(e for e in out.events if isinstance(e, Restart))
    assert restart.kind == SetPlay.GOAL_KICK and restart.team == "home" and restart.x == pytest.approx(3.5)
    placements = []
    for i in range(3100):  # home_1 down 20 s, removed 10 s, back
        placements += ref.update(t + 0.01 + i * 0.01, (0, 0, R), robots(fallen=("home_1",)), []).placements
    back = [p for p in placements if isinstance(p, PlaceRobot) and not p.penalized]
    assert back and back[0].x == pytest.approx(3.0)  # level with its own penalty mark, now at +x


ENTRY = RefereeConfig(
    half_seconds=60, ready_seconds=2, set_seconds=1, entry_ready_seconds=45, entry_ready_still_seconds=2
)


def _ready_ends(ref, positions):
    """Runs READY with the robots at positions(t); the time SET began (None: not in 60 s)."""
    t = 0.0
    while t < 60.0:
        ref.update(t, (0, 0, R), [RobotTruth(n, n[:4], x, y, False) for n, (x, y) in positions(t).items()], [])
        if ref.phase == GamePhase.SET:
            return t
        t += 0.01
    return None


def test_entry_ready_ends_once_every_robot_stands_still_on_the_field():
    def walking_in(t):  # 3 m in from the touch line at 0.2 m/s, then standing
        y = -3.0 + min(3.0, 0.2 * t)
        return {"home_1": (-1.0, y), "away_1": (1.0, -y)}

    ended = _ready_ends(Referee(("home", "away"), ENTRY), walking_in)
    assert ended == pytest.approx(15.0 + 2.0, abs=0.05)  # in at 15 s, still for 2 s


def test_entry_ready_waits_for_a_robot_still_on_the_touch_line_and_ends_at_its_limit():
    def one_stays_out(t):
        return {"home_1": (-1.0, -3.0), "away_1": (1.0, 0.5)}

    assert _ready_ends(Referee(("home", "away"), ENTRY), one_stays_out) == pytest.approx(45.0, abs=0.02)


def test_entry_ready_is_each_halfs_first_not_the_ready_after_a_goal():
    ref = Referee(("home", "away"), ENTRY)
    ref.update(0.0, (0, 0, R), robots(), [])
    assert ref.phase == GamePhase.READY
    assert ref.view(0.0).secondary_seconds_remaining == pytest.approx(ENTRY.entry_ready_seconds)
    t = to_playing(ref, 0.01)
    ref.update(t, (1.0, 0, R), robots(), ["home_1"])
    ref.update(t + 0.01, (2.0, 0, R), robots(), ["away_1"])
    ref.update(t + 0.02, (4.5 + R + 0.05, 0.3, R), robots(), [])
    assert ref.phase == GamePhase.READY and ref.score["home"] == 1
    assert ref.view(t + 0.02).secondary_seconds_remaining == pytest.approx(ENTRY.ready_seconds)


def test_penalty_re_entry_spots_are_the_rules():
    from robot_models.pitch import FieldSpec

    spots = FieldSpec().penalty_reentry_spots()
    assert sorted((x, y) for x, y, _ in spots) == [(-3.0, -3.0), (-3.0, 3.0)]
    assert all(math.copysign(1, yaw) == -math.copysign(1, y) for _, y, yaw in spots)  # facing in


def test_bad_config_is_refused():
    with pytest.raises(ValueError, match="halves"):
        RefereeConfig(halves=3)
    with pytest.raises(ValueError, match="ready_seconds"):
        RefereeConfig(ready_seconds=-1)
    with pytest.raises(ValueError, match="two differently named teams"):
        Referee(("home", "home"))


def test_the_referee_imports_no_simulator():
    import subprocess
    import sys

    code = "import sys, matches.referee; assert 'mujoco' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)
