"""Hysteresis latches: noise-robust boolean conditions.

The paper's "uncertainty handling": the requirement to go from A to B differs from the one to go
back, so a noisy signal near one threshold cannot make a state flip-flop.  A ``Hysteresis`` is a
boolean latch that switches on when ``enter`` holds and off when ``leave`` holds, and then stays put
for at least ``min_dwell`` seconds.  ``Threshold`` is the common case of one scalar signal with two
thresholds.

A latch object is only a *spec* (no state): the engine keeps one cell per behavior instance, updates
it once per tick while the behavior is active (before its transitions are evaluated) and resets it
when the behavior restarts.  Use the latch directly as a transition condition (``ball_close``,
``~ball_close``) or read it in a policy with ``ctx.latch("ball_close")``.
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import TYPE_CHECKING, Any
from collections.abc import Callable

from .conditions import Condition, Predicate
from .errors import HierarchyError

if TYPE_CHECKING:  # pragma: no cover
    from .context import BehaviorContext


class Hysteresis(Condition):
    """Boolean latch: off -> on when ``enter`` holds, on -> off when ``leave`` holds.

    ``min_dwell``: after a switch the latch keeps its value at least this long (seconds of the
    caller's clock).  ``initial``: the value on (re)activation; the first switch is never delayed.
    """

    __slots__ = ("enter", "leave", "min_dwell", "initial")

    def __init__(
        self, name: str, enter: Predicate, leave: Predicate, *, min_dwell: float = 0.0, initial: bool = False
    ) -> None:
        if not (callable(enter) and callable(leave)):
            raise HierarchyError(f"hysteresis {name!r}: enter and leave must be callables")
        if not (min_dwell >= 0.0 and math.isfinite(min_dwell)):
            raise HierarchyError(f"hysteresis {name!r}: min_dwell must be finite and >= 0, got {min_dwell!r}")
        super().__init__(name, self._read)
        self.latches = (self,)
        self.enter = enter
        self.leave = leave
        self.min_dwell = float(min_dwell)
        self.initial = bool(initial)

    def _read(self, sensors: Any, ctx: BehaviorContext) -> bool:
        return ctx.latch(self.name)

    def new_cell(self) -> list[Any]:
        """Fresh per-instance state: [value, time of last switch]."""
        return [self.initial, -math.inf]

    def step(self, cell: list[Any], sensors: Any, ctx: BehaviorContext, now: float) -> None:
        """Advance the latch one tick (called by the engine, once per active tick)."""
        if now - cell[1] < self.min_dwell:
            return
        if cell[0]:
            if self.leave(sensors, ctx):
                cell[0] = False
                cell[1] = now
        elif self.enter(sensors, ctx):
            cell[0] = True
            cell[1] = now

    def step_plain(self, cell: list[Any], sensors: Any, ctx: BehaviorContext, now: float) -> None:
        """The latch without hysteresis (``HSM(hysteresis=False)``): on exactly while ``enter``
        holds, no dwell.  (The engine cannot split two opaque predicates; ``Threshold`` uses the
        midpoint of its pair instead.)"""
        value = bool(self.enter(sensors, ctx))
        if value != cell[0]:
            cell[0] = value
            cell[1] = now

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, min_dwell={self.min_dwell:g})"


class Threshold(Hysteresis):
    """Hysteresis on one scalar signal ``signal(sensors, ctx) -> float | None``.

    Either ``enter_above``/``leave_below`` (on when high) or ``enter_below``/``leave_above`` (on
    when low, e.g. "ball close").  The thresholds must leave a gap in the right direction.  A
    signal of ``None`` (e.g. ball not seen) leaves the latch unchanged.
    """

    __slots__ = ("signal", "thresholds", "_mid", "_high")

    def __init__(
        self,
        name: str,
        signal: Callable[[Any, BehaviorContext], float | None],
        *,
        enter_above: float | None = None,
        leave_below: float | None = None,
        enter_below: float | None = None,
        leave_above: float | None = None,
        min_dwell: float = 0.0,
        initial: bool = False,
    ) -> None:
        if not callable(signal):
            raise HierarchyError(f"threshold {name!r}: signal must be callable")
        high = enter_above is not None and leave_below is not None
        low = enter_below is not None and leave_above is not None
        extra = (enter_below, leave_above) if high else (enter_above, leave_below)
        if high == low or any(x is not None for x in extra):
            raise HierarchyError(
                f"threshold {name!r}: give exactly one pair, enter_above+leave_below or enter_below+leave_above"
            )
        if high:
            assert enter_above is not None and leave_below is not None  # high says so
            on, off = float(enter_above), float(leave_below)
            if off > on:
                raise HierarchyError(f"threshold {name!r}: leave_below ({off:g}) must be <= enter_above ({on:g})")
            enter = lambda s, c: _gt(signal(s, c), on)  # noqa: E731
            leave = lambda s, c: _lt(signal(s, c), off)  # noqa: E731
        else:
            assert enter_below is not None and leave_above is not None  # low (high == low raised above)
            on, off = float(enter_below), float(leave_above)
            if off < on:
                raise HierarchyError(f"threshold {name!r}: leave_above ({off:g}) must be >= enter_below ({on:g})")
            enter = lambda s, c: _lt(signal(s, c), on)  # noqa: E731
            leave = lambda s, c: _gt(signal(s, c), off)  # noqa: E731
        super().__init__(name, enter, leave, min_dwell=min_dwell, initial=initial)
        self.signal = signal
        self._mid, self._high = 0.5 * (on + off), high
        self.thresholds = MappingProxyType(
            {
                k: v
                for k, v in (
                    ("enter_above", enter_above),
                    ("leave_below", leave_below),
                    ("enter_below", enter_below),
                    ("leave_above", leave_above),
                )
                if v is not None
            }
        )

    def step_plain(self, cell: list[Any], sensors: Any, ctx: BehaviorContext, now: float) -> None:
        """Without hysteresis: one threshold at the midpoint of the pair, no dwell; ``None`` keeps it."""
        x = self.signal(sensors, ctx)
        if x is None:
            return
        value = x > self._mid if self._high else x < self._mid
        if value != cell[0]:
            cell[0] = value
            cell[1] = now


def _gt(x: float | None, t: float) -> bool:
    return x is not None and x > t


def _lt(x: float | None, t: float) -> bool:
    return x is not None and x < t
