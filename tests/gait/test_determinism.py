"""placo's IK draws from C's rand(): a run must not depend on what ran before it in the process."""

import numpy as np

from gait import WalkEngine, reset_placo_random


def _walk_targets(ticks: int = 150) -> np.ndarray:
    engine = WalkEngine()
    return np.array([engine.step((0.15, 0.03, 0.4)) for _ in range(ticks)])


def test_reset_gives_the_fresh_process_numbers_whatever_ran_before():
    reset_placo_random()
    first = _walk_targets()
    _walk_targets()  # something else ran in between, drawing from rand()
    reset_placo_random()
    again = _walk_targets()
    assert np.array_equal(first, again)
