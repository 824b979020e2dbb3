"""The match timeline: sampling rate, run-length codes and ball possession."""

import pytest

from matches.play.timeline import MatchTimeline, RobotSample, possession


def _robot(team, xy, role="Attacker", state="Attacker.ApproachBall", status="playing", distance=0.0):
    return RobotSample(team, role, state, status, xy, distance)


def test_possession_goes_to_the_team_of_the_nearest_robot_on_the_field_within_the_radius():
    robots = {"home_1": _robot("home", (0.4, 0.0)), "away_1": _robot("away", (-0.2, 0.0))}
    assert possession((0.0, 0.0), robots) == "away"
    assert possession((3.0, 0.0), robots) == "none"  # nobody within 0.5 m
    fallen = {**robots, "away_1": _robot("away", (-0.2, 0.0), status="fallen")}
    assert possession((0.0, 0.0), fallen) == "home"  # a fallen robot does not control the ball


def test_samples_at_the_timeline_rate_and_stores_only_changes():
    tl = MatchTimeline(hz=5.0, distance_every_s=1.0)
    taken = 0
    for k in range(300):  # 3 s of 100 Hz control ticks
        t = k * 0.01
        if tl.due(t):
            taken += 1
            role = "Defender" if t < 1.5 else "Attacker"
            tl.sample(t, "PLAYING", (0.5 * t, 0.0), {"home_1": _robot("home", (1.0, -t), role=role, distance=t)})
    assert taken == 15
    out = tl.as_dict()
    track = out["robots"]["home_1"]
    assert track["role"] == [[0.0, "Defender"], [1.6, "Attacker"]]
    assert track["status"] == [[0.0, "playing"]]
    assert track["distance_m"] == pytest.approx([0.0, 1.0, 2.0])
    # where the robot and the ball were, once a second (field frame, cm)
    assert track["xy"] == [[1.0, 0.0], [1.0, -1.0], [1.0, -2.0]]
    assert out["ball_xy"] == [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]]
    assert out["game"] == [[0.0, "PLAYING"]] and out["t_end"] == pytest.approx(2.8)


def test_rates_must_be_positive():
    with pytest.raises(ValueError, match="positive"):
        MatchTimeline(hz=0.0)
