"""The ball's rest, as a robot estimates it from its own ball belief."""

from perception.ball_rest import BallRest


def test_a_ball_at_one_spot_rests_and_one_that_rolls_or_vanishes_starts_again():
    rest = BallRest(radius=0.15)
    assert rest.update((1.0, 0.0), 0.0) == 0.0
    assert rest.update((1.05, 0.04), 5.0) == 5.0  # estimate jitter: still at rest
    assert rest.update((1.3, 0.0), 6.0, velocity=(1.0, 0.0)) == 0.0  # rolled away: a new spot
    assert rest.update((1.32, 0.02), 9.0) == 3.0
    assert rest.update(None, 10.0) == 0.0  # unknown ball: no rest
    assert rest.update((1.32, 0.02), 11.0) == 0.0
    rest.reset()
    assert rest.update((1.32, 0.02), 12.0) == 0.0


def test_a_slow_drift_of_the_estimate_moves_the_spot_but_keeps_the_rest():
    """The robot's pose estimate drifts (0.3 m in 20 s beside a goalie) and carries the ball's
    field estimate with it; the ball has not moved, so the rest goes on."""
    rest = BallRest(radius=0.15)
    for k in range(21):
        still = rest.update((4.0, 0.1 + 0.015 * k), float(k), velocity=(0.0, 0.015))
    assert still == 20.0
    assert rest.update((4.5, 0.4), 21.0, velocity=(0.8, 0.2)) == 0.0  # kicked
