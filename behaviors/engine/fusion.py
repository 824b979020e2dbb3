"""Command fusion: one mechanism per virtual actuator combines the flat list of requests.

After arbitration the hierarchy is "thrown out": every request for a VA goes to that VA's fusion
mechanism, which returns the command and a trace saying who contributed what.  Three mechanisms
ship with the engine:

* ``Superposition`` - weighted vector sum with per-component gains and clipping (potential fields,
  motor schemas): gait vectors.
* ``Voting`` - weighted votes over discrete options, abstaining allowed, deterministic tie-break:
  kick types.
* ``Priority`` (alias ``WinnerTakeAll``) - the highest-priority request wins: head targets.

Adding another: subclass ``FusionMechanism`` (a frozen dataclass is the house style), implement
``fuse(va, requests, default) -> FusionResult`` and decorate it with ``@register_fusion("name")``
so per-robot configs can name it (``{"type": "name", ...}``).  ``fuse`` must be deterministic and
must report every request in the trace with an outcome.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping as _AbcMapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar, NamedTuple
from collections.abc import Callable, Mapping, Sequence

from .errors import FusionError, HierarchyError

# Outcomes of a request, as recorded in the trace.
USED = "used"  # contributed to the command
LOST = "lost"  # outvoted / lower priority
ABSTAINED = "abstained"  # the policy returned None
OVERRIDDEN = "overridden"  # an ancestor's default, replaced by a request from its active subtree


class Request(NamedTuple):
    """One behavior's request on one VA for one tick (what fusion consumes)."""

    behavior: str
    state: str
    va: str
    value: Any
    weight: float = 1.0
    priority: float = 0.0


class Contribution(NamedTuple):
    """Trace entry: what a request did to the command.

    ``share`` is the fraction of the command it accounts for (superposition: magnitude share of the
    weighted vector sum; voting: its share of the winner's votes; priority: 1 for the winner).
    """

    behavior: str
    state: str
    value: Any
    weight: float
    priority: float
    share: float
    outcome: str


@dataclass(frozen=True)
class FusionResult:
    """The fused command of one VA this tick, with the trace and mechanism-specific detail."""

    va: str
    command: Any
    trace: tuple[Contribution, ...] = ()
    detail: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))

    @property
    def contributors(self) -> tuple[str, ...]:
        """Behaviors whose request shaped the command."""
        return tuple(c.behavior for c in self.trace if c.outcome == USED)


_new = tuple.__new__  # builds a NamedTuple without its Python-level __new__ (hot path)


def _contrib(r: Request, share: float, outcome: str) -> Contribution:
    return _new(Contribution, (r.behavior, r.state, r.value, r.weight, r.priority, share, outcome))


def _abstentions(requests: Sequence[Request]) -> list[Contribution]:
    return [_contrib(r, 0.0, ABSTAINED) for r in requests if r.value is None]


class FusionMechanism(ABC):
    """Base class of fusion mechanisms (see the module doc for how to add one)."""

    kind: ClassVar[str] = ""

    @abstractmethod
    def fuse(self, va: str, requests: Sequence[Request], default: Any) -> FusionResult:
        """Combine ``requests`` (in activation order; ``value is None`` = abstain).

        With nothing to fuse, return ``default`` as the command.
        """

    def check_default(self, va: str, default: Any) -> None:  # noqa: B027 (a hook: most accept any default)
        """Build-time hook: raise HierarchyError if ``default`` cannot be a command of this VA."""


_REGISTRY: dict[str, type[FusionMechanism]] = {}
FUSION_MECHANISMS: Mapping[str, type[FusionMechanism]] = MappingProxyType(_REGISTRY)


def register_fusion(kind: str) -> Callable[[type[FusionMechanism]], type[FusionMechanism]]:
    """Class decorator: make a mechanism nameable in configs as ``kind``."""

    def deco(cls: type[FusionMechanism]) -> type[FusionMechanism]:
        if not (isinstance(cls, type) and issubclass(cls, FusionMechanism)):
            raise TypeError(f"{cls!r} is not a FusionMechanism subclass")
        if kind in _REGISTRY and _REGISTRY[kind] is not cls:
            raise ValueError(f"fusion kind {kind!r} is already registered to {_REGISTRY[kind].__name__}")
        _REGISTRY[kind] = cls
        if not cls.__dict__.get("kind"):
            cls.kind = kind
        return cls

    return deco


def make_fusion(spec: Any, va: str = "?") -> FusionMechanism:
    """A mechanism from an instance, a registered name, or ``{"type": name, **options}``."""
    if isinstance(spec, FusionMechanism):
        return spec
    if isinstance(spec, str):
        spec = {"type": spec}
    if not isinstance(spec, Mapping) or "type" not in spec:
        raise HierarchyError(
            f"virtual actuator {va!r}: fusion must be a FusionMechanism, a name or a mapping with 'type'; got {spec!r}"
        )
    options = dict(spec)
    kind = options.pop("type")
    cls = _REGISTRY.get(kind)
    if cls is None:
        raise HierarchyError(f"virtual actuator {va!r}: unknown fusion {kind!r}; known: {sorted(_REGISTRY)}")
    try:
        return cls(**options)
    except (TypeError, ValueError) as exc:
        raise HierarchyError(f"virtual actuator {va!r}: bad {kind!r} fusion options {options}: {exc}") from exc


def _opt_tuple(x: Sequence[Any] | None) -> tuple[Any, ...] | None:
    return None if x is None else tuple(x)


@register_fusion("superposition")
@dataclass(frozen=True)
class Superposition(FusionMechanism):
    """Weighted vector sum (potential-field style), then gains, then clipping.

    command = clip(gains * sum_i(w_i * v_i) [/ sum_i w_i if ``normalize``]).  Clipping: per-component
    ``limits`` ((lo, hi) per component), then ``max_norm`` on the components ``norm_axes`` (default
    all) scaling them together so the direction is kept.  Values: any sequence of numbers (tuples,
    numpy arrays); the command is a tuple of floats.  ``dims`` fixes the vector length.
    """

    gains: Sequence[float] | None = None
    limits: Sequence[tuple[float, float]] | None = None
    max_norm: float | None = None
    norm_axes: Sequence[int] | None = None
    normalize: bool = False
    dims: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "gains", _opt_tuple(self.gains))
        object.__setattr__(self, "limits", None if self.limits is None else tuple(tuple(pair) for pair in self.limits))
        object.__setattr__(self, "norm_axes", _opt_tuple(self.norm_axes))
        lens = {len(x) for x in (self.gains, self.limits) if x is not None}
        if self.dims is not None:
            lens.add(self.dims)
        if len(lens) > 1:
            raise ValueError(f"gains, limits and dims disagree on the vector length: {sorted(lens)}")
        if self.max_norm is not None and not self.max_norm >= 0:
            raise ValueError("max_norm must be >= 0")
        if self.limits is not None and any(lo > hi for lo, hi in self.limits):
            raise ValueError(f"limits must be (lo, hi) with lo <= hi: {self.limits}")

    def check_default(self, va: str, default: Any) -> None:
        n = self.dims or (len(self.gains) if self.gains else None)
        if default is not None and n is not None and len(default) != n:
            raise HierarchyError(f"virtual actuator {va!r}: default {default!r} is not a {n}-vector")

    def fuse(self, va: str, requests: Sequence[Request], default: Any) -> FusionResult:
        live = [r for r in requests if r.value is not None]
        trace = _abstentions(requests)
        if not live:
            return FusionResult(va, default, tuple(trace))
        n = self.dims or len(live[0].value)
        acc = [0.0] * n
        mags = []
        total_w = 0.0
        for r in live:
            v = r.value
            if len(v) != n:
                raise FusionError(
                    f"virtual actuator {va!r}: {r.behavior!r} requested a {len(v)}-vector, expected {n} ({v!r})"
                )
            w = r.weight
            total_w += w
            sq = 0.0
            for i in range(n):
                x = w * float(v[i])
                acc[i] += x
                sq += x * x
            mags.append(math.sqrt(sq))
        if self.normalize and total_w:
            acc = [x / total_w for x in acc]
        raw = tuple(acc)
        if self.gains is not None:
            acc = [x * g for x, g in zip(acc, self.gains)]
        if self.limits is not None:
            acc = [min(max(x, lo), hi) for x, (lo, hi) in zip(acc, self.limits)]
        scale = 1.0
        if self.max_norm is not None:
            axes = self.norm_axes if self.norm_axes is not None else range(n)
            norm = math.sqrt(sum(acc[i] * acc[i] for i in axes))
            if norm > self.max_norm:
                scale = self.max_norm / norm
                for i in axes:
                    acc[i] *= scale
        total_mag = sum(mags)
        for r, m in zip(live, mags):
            trace.append(_contrib(r, m / total_mag if total_mag else 1.0 / len(live), USED))
        return FusionResult(va, tuple(acc), tuple(trace), MappingProxyType({"raw_sum": raw, "norm_scale": scale}))


@register_fusion("voting")
@dataclass(frozen=True)
class Voting(FusionMechanism):
    """Weighted votes over discrete options; the option with the largest total wins.

    A request's value is an option (its weight is the vote) or a mapping ``{option: score}``
    spreading ``weight * score`` over several options (negative scores count against).  ``None``
    abstains.  Ties are broken by the declared ``options`` order (earlier wins), or, with no
    declared options, by ``str(option)`` order.  With ``options`` declared, a vote for anything else
    is an error.  If no option gets a positive total the command is the VA's default.
    """

    options: Sequence[Any] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "options", tuple(self.options))
        if len(set(self.options)) != len(self.options):
            raise ValueError(f"duplicate voting options: {self.options}")
        object.__setattr__(self, "_rank", {o: i for i, o in enumerate(self.options)})

    def check_default(self, va: str, default: Any) -> None:
        if self.options and default is not None and default not in self._rank:  # type: ignore[attr-defined]
            raise HierarchyError(f"virtual actuator {va!r}: default {default!r} is not one of {list(self.options)}")

    def fuse(self, va: str, requests: Sequence[Request], default: Any) -> FusionResult:
        rank: dict[Any, int] = self._rank  # type: ignore[attr-defined]
        tally: dict[Any, float] = {}
        ballots = []
        for r in requests:
            if r.value is None:
                continue
            votes = r.value.items() if isinstance(r.value, _AbcMapping) else ((r.value, 1.0),)
            ballot = {}
            for opt, score in votes:
                if rank and opt not in rank:
                    raise FusionError(
                        f"virtual actuator {va!r}: {r.behavior!r} voted for unknown option "
                        f"{opt!r}; options: {list(self.options)}"
                    )
                ballot[opt] = r.weight * score
                tally[opt] = tally.get(opt, 0.0) + r.weight * score
            ballots.append((r, ballot))
        trace = _abstentions(requests)
        if rank:
            order = sorted(tally, key=lambda o: (-tally[o], rank[o]))
        else:
            order = sorted(tally, key=lambda o: (-tally[o], str(o)))
        winner = order[0] if order and tally[order[0]] > 0 else None
        win_total = tally[winner] if winner is not None else 0.0
        tie = winner is not None and len(order) > 1 and tally[order[1]] == win_total
        for r, ballot in ballots:
            got = ballot.get(winner, 0.0) if winner is not None else 0.0
            trace.append(_contrib(r, got / win_total if got > 0 else 0.0, USED if got > 0 else LOST))
        command = default if winner is None else winner
        return FusionResult(
            va, command, tuple(trace), MappingProxyType({"tally": MappingProxyType(tally), "tie_broken": tie})
        )


@register_fusion("priority")
@dataclass(frozen=True)
class Priority(FusionMechanism):
    """Winner-take-all: the request with the highest priority wins outright.

    Ties: the higher weight, then the behavior name in alphabetical order (independent of the
    traversal order, so reordering ``activates`` never changes who wins).

    ``ballots=True`` lets it stand in for ``Voting`` on a discrete VA: a request may be a
    ``{option: score}`` ballot, and the command is the winner's best-scored option (ties: the
    first in ``str`` order), never the ballot itself.
    """

    ballots: bool = False

    def fuse(self, va: str, requests: Sequence[Request], default: Any) -> FusionResult:
        live = [r for r in requests if r.value is not None]
        trace = _abstentions(requests)
        if not live:
            return FusionResult(va, default, tuple(trace))
        best = live[0] if len(live) == 1 else min(live, key=lambda r: (-r.priority, -r.weight, r.behavior))
        trace.extend(_contrib(r, 1.0 if r is best else 0.0, USED if r is best else LOST) for r in live)
        command = best.value
        if self.ballots and isinstance(command, _AbcMapping):
            if not command:
                return FusionResult(va, default, tuple(trace))
            command = min(command, key=lambda o: (-command[o], str(o)))
        return FusionResult(va, command, tuple(trace))


WinnerTakeAll = Priority
register_fusion("winner_take_all")(Priority)
