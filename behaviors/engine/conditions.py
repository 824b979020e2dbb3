"""Named predicates for transitions.

A transition fires on a *named* condition so the transition log can say why a state changed
("BallClose"), not just that it did.  Conditions are plain callables ``(sensors, ctx) -> bool``;
``Condition`` adds the name and ``&``, ``|``, ``~`` composition that keeps names readable.
Conditions hold no state: per-instance state (hysteresis latches, hold timers) lives in the engine's
runtime context, so one behavior definition can be shared by many robots.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any
from collections.abc import Callable

if TYPE_CHECKING:  # pragma: no cover
    from .context import BehaviorContext
    from .hysteresis import Hysteresis

Predicate = Callable[[Any, "BehaviorContext"], Any]


class Condition:
    """A predicate over ``(sensors, ctx)`` with a human-readable ``name``."""

    __slots__ = ("name", "fn", "latches")

    def __init__(self, name: str, fn: Predicate, latches: tuple[Hysteresis, ...] = ()) -> None:
        if not name or not isinstance(name, str):
            raise ValueError("a Condition needs a non-empty name")
        if not callable(fn):
            raise TypeError(f"condition {name!r}: fn must be callable, got {fn!r}")
        self.name = name
        self.fn = fn
        #: hysteresis latches this condition reads; the behavior declares them automatically
        self.latches = latches

    def __call__(self, sensors: Any, ctx: BehaviorContext) -> bool:
        return bool(self.fn(sensors, ctx))

    def __and__(self, other: Condition) -> Condition:
        a, b = self, as_condition(other)
        return Condition(f"({a.name} & {b.name})", lambda s, c: a(s, c) and b(s, c), a.latches + b.latches)

    def __or__(self, other: Condition) -> Condition:
        a, b = self, as_condition(other)
        return Condition(f"({a.name} | {b.name})", lambda s, c: a(s, c) or b(s, c), a.latches + b.latches)

    def __invert__(self) -> Condition:
        a = self
        return Condition(f"not {a.name}", lambda s, c: not a(s, c), a.latches)

    def __repr__(self) -> str:
        return f"Condition({self.name!r})"


def condition_name(fn: Any) -> str | None:
    """The name a transition log will show for ``fn``; None when it has no usable name."""
    if isinstance(fn, Condition):
        return fn.name
    name = getattr(fn, "__name__", None)
    if not name or name == "<lambda>":
        return None
    return name


def as_condition(fn: Any, name: str | None = None) -> Condition:
    """Wrap a callable as a Condition (keeping an existing Condition as is)."""
    if isinstance(fn, Condition) and name is None:
        return fn
    label = name or condition_name(fn)
    if label is None:
        raise ValueError(f"condition {fn!r} needs a name (lambdas have none)")
    return Condition(label, fn, getattr(fn, "latches", ()))


def condition(fn: Any = None, *, name: str | None = None) -> Any:
    """Decorator: ``@condition`` or ``@condition(name="Ball Found")`` turns a function into a Condition."""
    if fn is None:
        return lambda f: as_condition(f, name)
    if isinstance(fn, str):  # @condition("Ball Found")
        return lambda f: as_condition(f, fn)
    return as_condition(fn, name)


def after(seconds: float) -> Condition:
    """True once the behavior has been ``seconds`` in its current state (a state timer)."""
    return Condition(f"after {seconds:g}s", lambda s, c: c.time_in_state >= seconds)


def child_finished(behavior: str) -> Condition:
    """True when sub-behavior ``behavior`` is active and idles in a final state.

    The parent is ticked before its children, so this reads the child's state from the
    previous tick (one tick of latency, by design: top-down, one transition per tick).
    """
    return Condition(f"{behavior} finished", lambda s, c: c.finished(behavior))
