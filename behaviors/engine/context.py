"""The per-behavior runtime context: what conditions and policies see as ``ctx``.

One ``BehaviorContext`` exists per behavior per engine (robot).  It is the behavior instance: its
current control state, its timers, its hysteresis latches and its scratch ``memory``.  The engine
mutates it; user code should only read it (``memory`` excepted).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any
from collections.abc import Mapping

if TYPE_CHECKING:  # pragma: no cover
    from .behavior import Behavior
    from .hysteresis import Hysteresis


class BehaviorContext:
    """Timers and state of one behavior instance, handed to its conditions and policies.

    ``time_in_state``: seconds since the current state was entered (or the behavior (re)activated).
    ``time_since_activation``: seconds since the behavior was last activated.
    ``params``: the behavior's static parameters.  ``memory``: a dict for the behavior's own use,
    cleared when it restarts.  ``latch(name)``: the value of one of its hysteresis latches.
    ``finished(name)``: whether behavior ``name`` is active and idling in a final state.
    """

    __slots__ = (
        "behavior",
        "definition",
        "params",
        "memory",
        "now",
        "entered_at",
        "activated_at",
        "cstate",
        "active",
        "stamp",
        "_nodes",
        "_latches",
        "latch_steps",
        "hold_since",
        "_compiled",
    )

    def __init__(self, definition: Behavior, compiled: Mapping[str, Any], nodes: Mapping[str, BehaviorContext]) -> None:
        self.behavior: str = definition.name
        self.definition = definition
        self.params = definition.params
        self._compiled = compiled  # state name -> compiled state
        self._nodes = nodes  # every context of the engine, by behavior name
        self.active = False
        self.stamp = 0  # tick number of the last tick that ran this behavior
        self.now = -math.inf
        self.memory: dict[str, Any] = {}
        self._latches: dict[str, list[Any]] = {}
        self.latch_steps: tuple[tuple[Hysteresis, list[Any]], ...] = ()
        self.hold_since: list[float | None] | None = None
        self.restart(-math.inf)

    # --- read by user code -------------------------------------------------------------------
    @property
    def state(self) -> str:
        return self.cstate.name

    @property
    def time_in_state(self) -> float:
        return self.now - self.entered_at

    @property
    def time_since_activation(self) -> float:
        return self.now - self.activated_at

    def latch(self, name: str) -> bool:
        try:
            return self._latches[name][0]
        except KeyError:
            raise KeyError(f"behavior {self.behavior!r} declares no latch {name!r}") from None

    def finished(self, behavior: str) -> bool:
        node = self._nodes.get(behavior)
        if node is None:
            raise KeyError(f"finished({behavior!r}): no such behavior")
        return node.active and node.cstate.final

    # --- driven by the engine ----------------------------------------------------------------
    def restart(self, now: float) -> None:
        """Back to the initial state with fresh timers, latches, hold timers and memory."""
        self.memory.clear()
        self._latches = {lt.name: lt.new_cell() for lt in self.definition.latches}
        self.latch_steps = tuple((lt, self._latches[lt.name]) for lt in self.definition.latches)
        self.activated_at = now
        self.enter(self._compiled[self.definition.initial], now)

    def resume(self, now: float) -> None:
        """Re-activation with ``keep_state``: same state, latches and memory; timers restart."""
        self.activated_at = now
        self.entered_at = now
        if self.hold_since is not None:
            self.hold_since = [None] * len(self.hold_since)

    def enter(self, cstate: Any, now: float) -> None:
        self.cstate = cstate
        self.entered_at = now
        self.hold_since = [None] * len(cstate.transitions) if cstate.has_hold else None

    def __repr__(self) -> str:
        return f"<BehaviorContext {self.behavior}:{self.cstate.name} active={self.active}>"
