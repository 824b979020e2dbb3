"""The walk's hidden random state: placo draws from the C library's rand().

MuJoCo and numpy are seeded by the match, but rand() runs on from wherever the process left it,
so a second match (or drill, or learning episode) in one process would see other numbers in the
walk's IK than the same seed played in a fresh process. `reset_placo_random` puts rand() back to
the state a fresh process starts in (glibc: as if srand(1)), so every run is the fresh-process run.
"""

from __future__ import annotations

import ctypes

#: rand()'s state at process start (the C standard: "as if srand(1) had been called").
_FRESH_PROCESS_SEED = 1


def reset_placo_random() -> None:
    """Before a run: rand() as in a fresh process. Where there is no C rand() to seed, nothing."""
    try:
        ctypes.CDLL(None).srand(ctypes.c_uint(_FRESH_PROCESS_SEED))
    except (OSError, AttributeError, TypeError):
        pass
