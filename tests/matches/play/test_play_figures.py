"""Play figures (matches/play/play_figures.py): shots, idle ball, rates per 10 minutes of PLAYING, and
their tournament summary."""

import pytest

from robot_models.pitch import FieldSpec
from matches.play.play_figures import PlayTracker, path_reaches_goal, per_ten_minutes, play_figures
from matches.experiments.tournament import play_summary

SPEC = FieldSpec()
R = 0.0725
DT = 0.01


def test_a_ball_rolling_fast_enough_at_the_goal_mouth_is_on_a_shot_path():
    assert path_reaches_goal(3.0, 0.0, 2.0, 0.0, +1.0, SPEC, R)  # 1.5 m to go, rolls ~5 m
    assert not path_reaches_goal(3.0, 0.0, 0.5, 0.0, +1.0, SPEC, R)  # stops after ~0.3 m
    assert not path_reaches_goal(3.0, 0.0, 2.0, 2.0, +1.0, SPEC, R)  # crosses the line wide of the post
    assert not path_reaches_goal(3.0, 0.0, -2.0, 0.0, +1.0, SPEC, R)  # away from the goal it attacks
    assert path_reaches_goal(-3.0, 0.5, -2.0, 0.0, -1.0, SPEC, R)  # the away team attacks -x


def _roll(tracker: PlayTracker, t0: float, seconds: float, ball, vel, touching=(), kicks=(), restart_at=None):
    """Ticks the tracker with the ball moving at a constant velocity."""
    t, x, y = t0, ball[0], ball[1]
    kicks = list(kicks)
    while t < t0 + seconds - 1e-9:
        tracker.on_tick(
            t,
            DT,
            True,
            (x, y),
            vel,
            set(touching) if t == t0 else set(),
            kicks if t == t0 else [],
            restart_at is not None and abs(t - restart_at) < DT / 2,
        )
        x, y, t = x + vel[0] * DT, y + vel[1] * DT, round(t + DT, 6)
    return t


def test_a_kick_that_sends_the_ball_at_the_goal_counts_one_shot_for_the_kickers_team():
    tr = PlayTracker(SPEC, R)
    _roll(tr, 0.0, 2.0, (2.5, 0.2), (2.0, 0.0), touching={"home_2"}, kicks=[("home_2", "home", +1.0)])
    assert tr.shots == {"home": 1}
    assert [(e["team"], e["robot"]) for e in tr.shot_events] == [("home", "home_2")] and 0 <= tr.shot_events[0]["t"] < 2


def test_a_kick_sent_wide_or_a_ball_touched_by_another_robot_first_is_no_shot():
    wide = PlayTracker(SPEC, R)
    _roll(wide, 0.0, 2.0, (2.5, 0.0), (1.0, 1.5), touching={"home_2"}, kicks=[("home_2", "home", +1.0)])
    assert wide.shots == {"home": 0}
    deflected = PlayTracker(SPEC, R)
    deflected.on_tick(0.0, DT, True, (2.5, 0.0), (0.0, 0.0), {"home_2"}, [("home_2", "home", +1.0)], False)
    deflected.on_tick(0.01, DT, True, (2.5, 0.0), (0.0, 0.0), {"away_3"}, [], False)  # the opponent's touch
    _roll(deflected, 0.02, 2.0, (2.5, 0.0), (2.0, 0.0))
    assert deflected.shots == {"home": 0}


def test_idle_ball_counts_the_playing_time_after_30_s_without_a_touch():
    tr = PlayTracker(SPEC, R)
    tr.on_tick(0.0, DT, True, (0.0, 0.0), (0.0, 0.0), {"home_2"}, [], False)
    t = DT
    while t < 50.0:
        tr.on_tick(t, DT, True, (0.0, 0.0), (0.0, 0.0), set(), [], False)
        t = round(t + DT, 6)
    assert tr.playing_s == pytest.approx(50.0, abs=0.02)
    assert tr.idle_s == pytest.approx(20.0, abs=0.05)


def test_time_outside_playing_is_neither_played_nor_idle():
    tr = PlayTracker(SPEC, R)
    for k in range(1000):
        tr.on_tick(k * DT, DT, False, (0.0, 0.0), (0.0, 0.0), set(), [], False)
    assert tr.playing_s == 0.0 and tr.idle_s == 0.0


def test_play_figures_are_rates_per_ten_minutes_of_playing():
    tr = PlayTracker(SPEC, R)
    tr.playing_s = 300.0
    tr.shots = {"home": 3, "away": 1}
    robots = [
        {"team": "home", "falls": 2, "kicks": 10},
        {"team": "home", "falls": 0, "kicks": 4},
        {"team": "away", "falls": 1, "kicks": 6},
        {"team": "away", "falls": 1, "kicks": 0},
    ]
    teams = {
        "home": {"robot_contacts_teammates": 2, "robot_contacts_opponents": 6},
        "away": {"robot_contacts_teammates": 4, "robot_contacts_opponents": 6},
    }
    out = play_figures(tr, {"home": 2, "away": 1}, robots, teams, {"home": 1, "away": 0})
    assert out["goals_per_10min"] == 6.0  # 3 goals in 5 minutes
    assert out["shots_per_10min"] == 8.0
    assert out["kicks_per_robot_per_10min"] == 10.0  # 20 kicks / 4 robots / half the rate time
    assert out["falls_per_robot_per_10min"] == 2.0
    assert out["teammate_contacts_per_team_per_10min"] == 6.0
    assert out["opponent_contacts_per_10min"] == 12.0  # 6 pairs, counted once
    assert out["fallen_penalties"] == 1
    assert out["teams"]["home"]["goals_per_10min"] == 4.0
    assert per_ten_minutes(5, 0.0) is None


def test_the_tournament_summary_gives_each_play_figure_a_mean_and_interval():
    records = [
        {"home_goals": g, "away_goals": 0, "play": {"goals_per_10min": 2.0 * g, "idle_ball_share": 0.1}}
        for g in (0, 1, 2)
    ]
    summary = play_summary(records)
    assert summary["goals_per_10min"]["mean"] == 2.0 and summary["goals_per_10min"]["n"] == 3
    assert summary["goals_per_10min"]["ci95"][0] < 2.0 < summary["goals_per_10min"]["ci95"][1]
    assert summary["goalless_matches"] == {"count": 1, "of": 3}
    assert summary["shots_per_10min"]["n"] == 0  # a figure no match has: no mean


def test_a_ball_that_leaves_the_foot_sliding_is_judged_by_the_speed_it_will_roll_at():
    """Struck without spin, the shell ball keeps 60 % of its speed once it rolls: 2 m/s from 2 m
    out rolls about 1.4 m, short of the line; the same ball rolling already reaches it."""
    from matches.play.play_figures import rolling_velocity

    assert rolling_velocity((2.0, 0.0), (0.0, 0.0, 0.0), R) == pytest.approx((1.2, 0.0))
    rolling = (0.0, 2.0 / R, 0.0)  # topspin that matches the speed
    assert rolling_velocity((2.0, 0.0), rolling, R) == pytest.approx((2.0, 0.0))
    sliding, rolls = PlayTracker(SPEC, R), PlayTracker(SPEC, R)
    for tr, spin in ((sliding, (0.0, 0.0, 0.0)), (rolls, rolling)):
        tr.on_tick(0.0, DT, True, (2.5, 0.0), (2.0, 0.0), {"home_2"}, [("home_2", "home", +1.0)], False, spin)
    assert sliding.shots == {"home": 0} and rolls.shots == {"home": 1}


def _figures(tr: PlayTracker) -> dict:
    return play_figures(tr, {}, [], {}, {})


def test_a_kick_gains_how_far_it_moves_the_ball_toward_the_goal_its_team_attacks():
    home = PlayTracker(SPEC, R)  # home attacks +x: 0.25 m/s for the 4 s measured
    _roll(home, 0.0, 5.0, (0.0, 0.0), (0.25, 0.1), touching={"home_2"}, kicks=[("home_2", "home", +1.0)])
    away = PlayTracker(SPEC, R)  # away attacks -x: the same ball path is a loss for it
    _roll(away, 0.0, 5.0, (0.0, 0.0), (0.25, 0.1), touching={"away_2"}, kicks=[("away_2", "away", -1.0)])
    assert _figures(home)["ball_gain_per_kick_m"] == pytest.approx(1.0, abs=0.01)
    assert _figures(home)["kicks_back_share"] == 0.0
    assert _figures(away)["ball_gain_per_kick_m"] == pytest.approx(-1.0, abs=0.01)
    assert _figures(away)["kicks_back_share"] == 1.0


def test_a_kick_s_gain_ends_at_another_robot_s_touch_or_the_referee_s_placement():
    touched = PlayTracker(SPEC, R)
    _roll(touched, 0.0, 1.0, (0.0, 0.0), (0.5, 0.0), touching={"home_2"}, kicks=[("home_2", "home", +1.0)])
    _roll(touched, 1.0, 4.0, (0.5, 0.0), (-0.5, 0.0), touching={"away_3"})  # the opponent plays it back
    assert touched.kick_gains == [pytest.approx(0.5, abs=0.01)]
    placed = PlayTracker(SPEC, R)
    _roll(placed, 0.0, 1.0, (0.0, 2.5), (0.0, 0.5), touching={"home_2"}, kicks=[("home_2", "home", +1.0)])
    placed.on_tick(1.0, DT, True, (-1.0, 3.0), (0.0, 0.0), set(), [], True)  # out: a throw-in further back
    assert placed.kick_gains == [pytest.approx(0.0, abs=0.01)]
    assert _figures(PlayTracker(SPEC, R))["ball_gain_per_kick_m"] is None  # no kick: no figure
