"""Which match seed each episode plays: the reset's seed if given, else the next of a seeded stream."""

from __future__ import annotations

import numpy as np


class EpisodeSeeds:
    """reset(seed=s) plays seed s and restarts the stream from s; reset() plays the `first` seed
    the first time, then the stream's next draw, so a run of unseeded resets repeats too."""

    def __init__(self, first: int):
        self._first: int | None = first
        self._rng = np.random.default_rng(first)

    def next(self, seed: int | None) -> int:
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError(f"reset(seed=...) takes a non-negative integer, got {seed!r}")
            self._first = None
            self._rng = np.random.default_rng(int(seed))
            return int(seed)
        if self._first is not None:
            first, self._first = self._first, None
            return first
        return int(self._rng.integers(0, 2**31 - 1))
