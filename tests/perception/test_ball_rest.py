"""The ball's rest, as a robot estimates it from its own ball belief."""
from perception.ball_rest import BallRest


def test_a_ball_at_one_spot_rests_and_one_that_rolls_or_vanishes_starts_again():
    rest = BallRest(radius=0.15)
    assert rest.update((1.0, 0.0), 0.0) == 0.0
    assert rest.update((1.05, 0.04), 5.0) == 5.0        # estimate jitter: still at rest
    assert rest.update((1.3, 0.0), 6.0) == 0.0          # rolled away: a new spot
    assert rest.update((1.32, 0.02), 9.0) == 3.0
    assert rest.update(None, 10.0) == 0.0               # unknown ball: no rest
    assert rest.update((1.32, 0.02), 11.0) == 0.0
    rest.reset()
    assert rest.update((1.32, 0.02), 12.0) == 0.0
