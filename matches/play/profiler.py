"""Where a match's wall time goes: light-weight stage timers for the runner and the agents.

    timer = StageTimer()
    with timer.stage("physics"):
        mujoco.mj_step(model, data)
    timer.report()   # {"physics": {"seconds": ..., "calls": ...}, ...}

Stages nest; each stage is charged only its *own* time (its children's time is subtracted), so
the stages of a report add up to the instrumented part of the wall time. The stages a match
reports are listed in STAGES. `NO_TIMER` is what everything uses when nobody asked: its `stage`
returns one shared no-op context manager, so a match that is not profiled pays a few hundred
nanoseconds per stage boundary and nothing else.
"""

from __future__ import annotations

import contextlib
import time
from typing import Any

#: The stages a match is cut into (matches/play/runner.py, matches/robot/agent.py, matches/robot/perceiver.py,
#: perception/robot_perception.py), in report order.
STAGES = (
    "physics",  # mj_step
    "gait",  # motion manager tick, odometry, joint I/O
    "perception.render",  # head-camera rendering (llvmpipe) and read-back
    "perception.detect",  # frame pipeline: ball, goal posts, lines, obstacles
    "perception.world_model",  # predict, correct, snapshot, teammate ball, obstacle memory
    "behaviors",  # virtual sensors + the HSM tick and fusion
    "referee/stats",  # ground truth, referee, statistics, messages
    "logging",  # rerun recording
    "match log",  # match.mlog: qpos and overlay text at 25 Hz (matches/recording/match_log.py)
    "results",  # result.json checkpoints
)

_NULL = contextlib.nullcontext()


class _Stage:
    __slots__ = ("timer", "name", "t0", "child")

    def __init__(self, timer: StageTimer, name: str):
        self.timer, self.name = timer, name

    def __enter__(self) -> _Stage:
        self.child = 0.0
        self.timer._stack.append(self)
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc: Any) -> None:
        elapsed = time.perf_counter() - self.t0
        timer = self.timer
        timer._stack.pop()
        timer.seconds[self.name] = timer.seconds.get(self.name, 0.0) + elapsed - self.child
        timer.calls[self.name] = timer.calls.get(self.name, 0) + 1
        if timer._stack:
            timer._stack[-1].child += elapsed


class StageTimer:
    """Accumulates exclusive wall time (time.perf_counter) and call counts per stage."""

    enabled = True

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}
        self.calls: dict[str, int] = {}
        self._stack: list[_Stage] = []

    def stage(self, name: str) -> _Stage:
        return _Stage(self, name)

    def total(self) -> float:
        return sum(self.seconds.values())

    def report(self) -> dict[str, dict[str, float]]:
        """Stage -> {seconds, calls}, known stages first in STAGES order, then any others."""
        names = [s for s in STAGES if s in self.seconds] + sorted(set(self.seconds) - set(STAGES))
        return {n: {"seconds": round(self.seconds[n], 4), "calls": self.calls[n]} for n in names}


class _NoTimer:
    """The disabled timer: every stage is the same no-op context manager."""

    enabled = False
    seconds: dict[str, float] = {}
    calls: dict[str, int] = {}

    def stage(self, name: str) -> contextlib.nullcontext:
        return _NULL

    def total(self) -> float:
        return 0.0

    def report(self) -> dict:
        return {}


NO_TIMER = _NoTimer()
