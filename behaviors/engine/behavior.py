"""Declarative behavior definitions: Behavior, ControlState, Transition, Policy, Command.

A behavior is a finite state automaton defined as *data*: each control state names the
sub-behaviors it activates and holds control policies for virtual actuators (VAs); transitions are
named conditions over virtual sensors and timers.  Definitions are immutable and hold no runtime
state, so one definition can appear under several parents and be run by many robots at once; the
engine (``HSM``) owns everything that changes while ticking.

Everything that can be checked without knowing the rest of the hierarchy is checked here, at
construction, and raises ``HierarchyError`` naming the behavior and state.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, NamedTuple
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence

from .conditions import condition_name
from .errors import HierarchyError
from .hysteresis import Hysteresis


class Command(NamedTuple):
    """What a policy may return to set its weight/priority for this tick only.

    ``None`` fields keep the static values of the ``Policy``.
    """

    value: Any
    weight: float | None = None
    priority: float | None = None


@dataclass(frozen=True)
class Policy:
    """A control policy for one VA: ``fn(sensors, ctx) -> value | Command | None``.

    ``fn`` may also be a constant (any non-callable), requested as is.  Returning ``None`` abstains
    (visible in the fusion trace, but contributes nothing).  ``weight`` and ``priority`` are what
    the VA's fusion uses.  ``overridable``: a policy of a behavior whose active subtree also requests
    the same VA is a *default* that the subtree overrides (commonality); ``False`` makes it always
    join fusion alongside its descendants.
    """

    fn: Any
    weight: float = 1.0
    priority: float = 0.0
    overridable: bool = True


@dataclass(frozen=True)
class Transition:
    """Go to state ``target`` when ``condition(sensors, ctx)`` is true.

    ``name`` (defaults to the condition's name) is what the transition log records.
    ``min_dwell``: the source state must have been active this long before the condition is even
    evaluated.  ``hold``: the condition must have been true continuously this long (debounce).
    """

    target: str
    condition: Callable[..., Any]
    name: str | None = None
    min_dwell: float = 0.0
    hold: float = 0.0

    def __post_init__(self) -> None:
        if self.name is None:
            object.__setattr__(self, "name", condition_name(self.condition))
        for attr in ("min_dwell", "hold"):
            if not getattr(self, attr) >= 0.0:
                raise HierarchyError(f"transition {self.name!r} -> {self.target!r}: {attr} must be >= 0")

    @property
    def label(self) -> str:
        """``name``, for a transition of a ``Behavior`` (which refuses a transition without one)."""
        assert self.name is not None, f"the transition to {self.target!r} has no name"
        return self.name


def _name_of(ref: str | Behavior) -> str:
    return ref.name if isinstance(ref, Behavior) else ref


#: the default of ``ControlState(policies=...)`` and ``Behavior(params=...)``: an empty mapping
_EMPTY: Mapping[str, Any] = MappingProxyType({})


@dataclass(frozen=True, init=False)
class ControlState:
    """One control state: which sub-behaviors run, which VAs it commands, where it can go.

    ``activates``: behavior names (or ``Behavior`` objects, collected by the engine) run in
    parallel while this state is active; the state keeps their names, and the objects in
    ``inline``.  ``policies``: ``{va_name: Policy | callable | constant}``, kept as ``Policy``.
    ``joint_policy``: optional ``fn(sensors, ctx) -> {va_name: value}`` for VAs that must be set in
    coordination (checked against the behavior's declared VAs at tick time).  ``final``: the state
    is where the behavior idles when done; it may not activate anything or request anything, and
    the parent can see it with ``ctx.finished(name)``.
    """

    name: str
    #: the names of the sub-behaviors it runs (given as names or ``Behavior`` objects)
    activates: tuple[str, ...]
    policies: Mapping[str, Policy]
    transitions: tuple[Transition, ...]
    joint_policy: Callable[..., Mapping[str, Any]] | None
    final: bool
    doc: str
    #: Behavior objects given inline in ``activates`` (so the engine can find their definitions)
    inline: tuple[Behavior, ...] = field(default=(), init=False, repr=False, compare=False)

    def __init__(
        self,
        name: str,
        activates: str | Behavior | Sequence[str | Behavior] = (),
        policies: Mapping[str, Any] = _EMPTY,
        transitions: Sequence[Transition] = (),
        joint_policy: Callable[..., Mapping[str, Any]] | None = None,
        final: bool = False,
        doc: str = "",
    ) -> None:
        refs = tuple(activates) if not isinstance(activates, (str, Behavior)) else (activates,)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "activates", tuple(_name_of(r) for r in refs))
        object.__setattr__(self, "inline", tuple(r for r in refs if isinstance(r, Behavior)))
        pol = {va: p if isinstance(p, Policy) else Policy(p) for va, p in dict(policies).items()}
        object.__setattr__(self, "policies", MappingProxyType(pol))
        object.__setattr__(self, "transitions", tuple(transitions))
        object.__setattr__(self, "joint_policy", joint_policy)
        object.__setattr__(self, "final", final)
        object.__setattr__(self, "doc", doc)

    def with_activates(self, activates: Sequence[str | Behavior]) -> ControlState:
        """This state running ``activates`` (names or ``Behavior`` objects) instead; the rest as is
        (what ``dataclasses.replace(state, activates=...)`` does)."""
        return type(self)(
            self.name, activates, self.policies, self.transitions, self.joint_policy, self.final, self.doc
        )


@dataclass(frozen=True, init=False)
class Behavior:
    """A behavior: an FSA of control states plus what it declares about itself.

    ``writes``: the VAs its policies may command (a policy for any other VA is an error).
    ``params``: static parameters, read as ``ctx.params`` and shown in the activation path; make
    variants with :meth:`variant`.  ``keep_state``: on re-activation resume the state it was in
    (and its latches and memory) instead of restarting from ``initial``.  ``latches``: hysteresis
    latches read by policies via ``ctx.latch``; those used in transitions are found automatically.
    ``states``, ``writes`` (one name or several) and ``latches`` are kept as tuples, ``initial``
    (default: the first state) as the state's name.
    """

    name: str
    states: tuple[ControlState, ...]
    initial: str
    writes: tuple[str, ...]
    params: Mapping[str, Any]
    keep_state: bool
    latches: tuple[Hysteresis, ...]
    doc: str

    def __init__(
        self,
        name: str,
        states: ControlState | Sequence[ControlState],
        initial: str | None = None,
        writes: str | Sequence[str] = (),
        params: Mapping[str, Any] = _EMPTY,
        keep_state: bool = False,
        latches: Sequence[Hysteresis] = (),
        doc: str = "",
    ) -> None:
        if not name or not isinstance(name, str):
            raise HierarchyError(f"a behavior needs a non-empty string name, got {name!r}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "keep_state", keep_state)
        object.__setattr__(self, "doc", doc)
        all_states = (states,) if isinstance(states, ControlState) else tuple(states)
        if not all_states:
            raise HierarchyError(f"behavior {name!r} has no control states")
        all_writes = (writes,) if isinstance(writes, str) else tuple(writes)
        object.__setattr__(self, "states", all_states)
        object.__setattr__(self, "writes", all_writes)
        object.__setattr__(self, "params", MappingProxyType(dict(params)))
        seen: set[str] = set()
        for st in all_states:
            if not isinstance(st, ControlState):
                raise HierarchyError(f"behavior {name!r}: states must be ControlState, got {st!r}")
            if st.name in seen:
                raise HierarchyError(f"behavior {name!r} has two states named {st.name!r}")
            seen.add(st.name)
        first = all_states[0].name if initial is None else initial
        if first not in seen:
            raise HierarchyError(f"behavior {name!r}: initial state {first!r} is not one of its states")
        object.__setattr__(self, "initial", first)
        found: dict[str, Hysteresis] = {}
        for lt in tuple(latches) + tuple(
            latch for st in all_states for t in st.transitions for latch in getattr(t.condition, "latches", ())
        ):
            if found.setdefault(lt.name, lt) is not lt:
                raise HierarchyError(f"behavior {name!r} uses two different latches named {lt.name!r}")
        object.__setattr__(self, "latches", tuple(found.values()))
        for st in all_states:
            self._check_state(st, seen, all_writes)

    def _check_state(self, st: ControlState, state_names: set[str], writes: tuple[str, ...]) -> None:
        where = f"behavior {self.name!r}, state {st.name!r}"
        if len(set(st.activates)) != len(st.activates):
            raise HierarchyError(f"{where} activates the same behavior twice: {list(st.activates)}")
        for va in st.policies:
            if va not in writes:
                raise HierarchyError(
                    f"{where} has a policy for virtual actuator {va!r} that behavior "
                    f"{self.name!r} does not declare (writes={list(writes)})"
                )
        if st.final and (st.activates or st.policies or st.joint_policy):
            raise HierarchyError(
                f"{where} is final: a finished behavior idles, so it may not activate sub-behaviors or hold policies"
            )
        for tr in st.transitions:
            if not isinstance(tr, Transition):
                raise HierarchyError(f"{where}: transitions must be Transition, got {tr!r}")
            if tr.target not in state_names:
                raise HierarchyError(f"{where}: transition {tr.name!r} targets unknown state {tr.target!r}")
            if tr.name is None:
                raise HierarchyError(
                    f"{where}: the transition to {tr.target!r} needs a name (pass name=... or use a named Condition)"
                )

    def state(self, name: str) -> ControlState:
        """The control state called ``name``."""
        for st in self.states:
            if st.name == name:
                return st
        raise KeyError(f"behavior {self.name!r} has no state {name!r}")

    def variant(self, name: str, **params: Any) -> Behavior:
        """A copy under another name with some parameters changed (reuse with other settings)."""
        return dataclasses.replace(self, name=name, params={**self.params, **params})

    @classmethod
    def leaf(cls, name: str, policies: Mapping[str, Any], *, state: str = "Active", **kwargs: Any) -> Behavior:
        """A one-state command behavior; the VAs it writes are its policies' keys."""
        return cls(name, [ControlState(state, policies=policies)], writes=tuple(policies), **kwargs)


# --- the one traversal of the static hierarchy ----------------------------------------------------
def definitions(behaviors: Iterable[Behavior]) -> dict[str, Behavior]:
    """All definitions by name: those given and every one given inline in ``activates`` below
    them. Two different behaviors may not share a name."""
    defs: dict[str, Behavior] = {}
    todo: list[Behavior] = list(behaviors)
    while todo:
        b = todo.pop(0)
        if not isinstance(b, Behavior):
            raise HierarchyError(f"expected a Behavior, got {b!r}")
        have = defs.setdefault(b.name, b)
        if have is not b and have != b:
            raise HierarchyError(f"two different behaviors are named {b.name!r}")
        if have is b:
            todo.extend(sub for st in b.states for sub in st.inline if sub.name not in defs)
    return defs


class Visit(NamedTuple):
    """One step of `preorder`: `behavior`, reached from `parent`'s state `state` at `depth`;
    `first` is False where a reused behavior is reached again (it is not expanded twice)."""

    behavior: str
    depth: int
    parent: str | None
    state: str | None
    first: bool


def preorder(behaviors: Mapping[str, Behavior], root: str) -> Iterator[Visit]:
    """The static hierarchy from `root`, depth first: a behavior, then the sub-behaviors its
    states activate, state by state in declaration order. What the HSM's flat mode runs, and
    the order the exporters draw."""
    seen: set[str] = set()
    stack = [Visit(root, 0, None, None, True)]
    while stack:
        visit = stack.pop()
        if visit.behavior in seen:
            yield visit._replace(first=False)
            continue
        seen.add(visit.behavior)
        yield visit
        below = [
            Visit(sub, visit.depth + 1, visit.behavior, st.name, True)
            for st in behaviors[visit.behavior].states
            for sub in st.activates
        ]
        stack.extend(reversed(below))
