"""One episode's match, run by the ordinary match loop and paused at every decision time.

`run_match` plays the match on a worker thread; its `stop_when` hook, called before every control
tick, hands control to the environment's thread at decision times and waits for it to come back,
so exactly one of the two threads runs at any moment (the match stays deterministic) and the
environment steps the very loop `hsm-soccer match` runs (referee, messages, faults, halves).

A decision at control tick k: the observation is the controlled robot's snapshot from tick k-1
(its latest), the action plays from tick k until the next decision.
"""

from __future__ import annotations

import queue
import threading
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable

from matches.robot.agent import RobotAgent
from matches.play.match import MatchSetup, run_match
from matches.play.runner import MatchRunner

from .controlled import ControlledBrain


@dataclass(frozen=True)
class Pause:
    """Why the match stopped for the environment: a decision is due, a goal, or the match ended."""

    kind: str  # "decision", "goal" or "over"
    result: dict | None = None  # the match's result when it is over


class MatchSession:
    """A match on a worker thread that waits for `resume()` at each decision of its controlled robots."""

    def __init__(
        self,
        setup: MatchSetup,
        controlled: tuple[str, ...],
        decision_hz: float,
        make_brain: Callable[[RobotAgent], ControlledBrain],
        pause_on_goal: bool = True,
    ):
        self.setup = setup
        self.controlled = controlled
        self.decision_hz = decision_hz
        self.pause_on_goal = pause_on_goal
        self._make_brain = make_brain
        self.runner: MatchRunner | None = None
        self.brains: dict[str, ControlledBrain] = {}
        self.ticks_per_decision = 1
        self.control_dt = 0.0
        self._tick = 0
        self._next_decision = 0
        self._goals_seen = 0
        self._to_match: queue.Queue[str] = queue.Queue()
        self._to_env: queue.Queue[tuple[str, Any]] = queue.Queue()
        self._thread: threading.Thread | None = None
        self.over = False
        self.result: dict | None = None

    # ---- the environment's side ---------------------------------------------------------------------

    def start(self) -> Pause:
        """Builds the match and plays it to the first decision."""
        self._thread = threading.Thread(target=self._play, daemon=True, name="learn-match")
        self._thread.start()
        return self._wait()

    def resume(self) -> Pause:
        """Plays on from a pause to the next one."""
        if self.over:
            raise RuntimeError("the match is over: reset the environment")
        self._to_match.put("go")
        return self._wait()

    def close(self) -> None:
        """Stops the match (its cleanup runs: renderers closed) and joins its thread."""
        if self._thread is None:
            return
        if not self.over:
            self._to_match.put("stop")
            self._wait()
        self._thread.join()
        self._thread = None

    def _wait(self) -> Pause:
        kind, value = self._to_env.get()
        if kind == "error":
            self.over = True
            raise RuntimeError("the match failed") from value
        if kind == "over":
            self.over = True
            self.result = value
            return Pause("over", value)
        return Pause(kind)

    # ---- the match's side (worker thread) -----------------------------------------------------------

    def _play(self) -> None:
        try:
            result = run_match(self.setup, on_runner=self._on_runner, stop_when=self._stop_when)
        except BaseException as exc:  # handed to the environment's thread
            self._to_env.put(("error", exc))
            return
        self._to_env.put(("over", result))

    def _on_runner(self, runner: MatchRunner) -> None:
        self.runner = runner
        dt = runner.model.opt.timestep
        self.control_dt = max(1, round(1.0 / (runner.config.control_hz * dt))) * dt
        self.ticks_per_decision = max(1, round(1.0 / (self.decision_hz * self.control_dt)))
        for name in self.controlled:
            agent = runner.slots[name].agent
            assert agent is not None  # run_match gives every robot of the world an agent
            brain = self._make_brain(agent)
            agent.brain = brain
            agent.behavior_period_s = 0.0  # a snapshot every control tick; the action holds between decisions
            self.brains[name] = brain

    def _stop_when(self, runner: MatchRunner) -> bool:
        tick = self._tick
        self._tick += 1
        goal = len(runner.goals) > self._goals_seen
        self._goals_seen = len(runner.goals)
        if goal and self.pause_on_goal:
            return self._pause("goal")
        brains = self.brains.values()
        if tick < self._next_decision or any(b.sensors is None for b in brains):
            return False
        if not any(b.in_control for b in brains):
            return False  # their HSMs play (READY, SET, penalties): no decision to make
        self._next_decision = tick + self.ticks_per_decision
        return self._pause("decision")

    def _pause(self, kind: str) -> bool:
        self._to_env.put((kind, None))
        command = self._to_match.get()
        return command == "stop"
