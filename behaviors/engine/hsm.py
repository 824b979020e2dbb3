"""The behavioral HSM: build-time validation, the tick (arbitration, flattening, fusion).

Tick semantics (see docs/behaviors.md):

1. Arbitration, top-down from the root in depth-first pre-order.  Each behavior reached for the
   first time this tick: (re)activate it if it was not active last tick (restart from its initial
   state, or resume with ``keep_state``); step its hysteresis latches; evaluate the transitions of
   its current state in declaration order and fire at most one; then descend into the
   sub-behaviors of the (possibly new) state.  A behavior reached again via another parent is not
   run again.  Behaviors active last tick and not reached now are deactivated.
2. Flattening: the active behaviors, in that order, each run the control policies of their
   current state and produce requests; a policy of an ancestor is a default that is dropped when
   any behavior in its active subtree requests the same VA (unless ``overridable=False``).
3. Fusion: each VA's mechanism combines its requests into one command plus a trace.

The caller owns the clock: ``tick(sensors, now)`` with simulated seconds, never decreasing.  No wall
clock, no randomness: the same inputs give the same outputs.

Two ablation switches (docs/ablation.md) take the paper's design apart:

* ``hierarchy="flat"``: no arbitration.  Every behavior reachable from the root is active and
  ticked every tick, in a fixed pre-order: its latches step and its own FSA takes its transitions
  (so its state is defined), but no parent selects children.  A behavior idling in a final state
  restarts on its next tick (no parent is left to restart it).  Flattening keeps every request:
  there are no subtrees, so no parent default is overridden.  All requests go to fusion.
* ``hysteresis=False``: every latch collapses to one threshold and no dwell (see
  ``Hysteresis.step_plain``).  Transition ``hold``/``min_dwell`` stay: the engine cannot tell a
  debounce from a timer.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any
from collections.abc import Callable, Iterable, Mapping, Sequence

from .actuators import ActuatorSet, VirtualActuator
from .behavior import Behavior, Command, ControlState, definitions, preorder
from .conditions import Condition
from .context import BehaviorContext
from .errors import BehaviorError, FusionError, HierarchyError
from .fusion import OVERRIDDEN, Contribution, Request
from .introspection import ActivationRecord, TickResult, TransitionRecord
from .sensors import read_only

_new = tuple.__new__  # builds a NamedTuple record without its Python-level __new__ (hot path)

#: ``HSM(hierarchy=...)``: "hsm" arbitrates top-down (the paper); "flat" runs every behavior.
HIERARCHY_MODES = ("hsm", "flat")


class _CTransition:
    __slots__ = ("target", "fn", "name", "min_dwell", "hold", "index")

    def __init__(
        self, target: _CState, fn: Callable[..., Any], name: str, min_dwell: float, hold: float, index: int
    ) -> None:
        self.target, self.fn, self.name = target, fn, name
        self.min_dwell, self.hold, self.index = min_dwell, hold, index


class _CState:
    """A control state compiled for the tick loop (names resolved to objects)."""

    __slots__ = (
        "name",
        "final",
        "children",
        "children_rev",
        "child_names",
        "transitions",
        "has_hold",
        "policies",
        "joint",
    )

    def __init__(self, st: ControlState) -> None:
        self.name = st.name
        self.final = st.final
        self.child_names = tuple(st.activates)
        self.children: tuple[BehaviorContext, ...] = ()
        self.children_rev: tuple[BehaviorContext, ...] = ()  # pushed on the DFS stack
        self.transitions: tuple[_CTransition, ...] = ()
        self.has_hold = any(t.hold > 0 for t in st.transitions)
        # (va, fn, is_constant, weight, priority, overridable)
        self.policies = tuple(
            (va, p.fn, not callable(p.fn), float(p.weight), float(p.priority), p.overridable)
            for va, p in st.policies.items()
        )
        self.joint = st.joint_policy


def _raw(cond: Callable[..., Any]) -> Callable[..., Any]:
    """Skip the wrapper of a plain Condition in the tick loop (truthiness is all we need)."""
    return cond.fn if type(cond) is Condition else cond


def _check_cycles(defs: Mapping[str, Behavior], root: str) -> None:
    """Raise on a cycle, naming it as behavior[state] hops (searched from the root first)."""
    grey, black = 1, 2
    color: dict[str, int] = {}
    path: list[tuple[str, str]] = []

    def visit(name: str) -> None:
        color[name] = grey
        for st in defs[name].states:
            for sub in st.activates:
                path.append((name, st.name))
                if color.get(sub) == grey:
                    start = next(i for i, (b, _) in enumerate(path) if b == sub)
                    hops = " -> ".join(f"{b}[{s}]" for b, s in path[start:])
                    raise HierarchyError(f"cycle in the behavior hierarchy: {hops} -> {sub}")
                if sub not in color:
                    visit(sub)
                path.pop()
        color[name] = black

    for name in [root, *defs]:
        if name not in color:
            visit(name)


@dataclass
class _Walk:
    """What one tick's arbitration did: the behaviors it visited (with depth and parent), those
    it activated, the transitions that fired, and the parents of behaviors reached twice."""

    visits: list[tuple[BehaviorContext, int, str | None]] = field(default_factory=list)
    activated: list[str] = field(default_factory=list)
    fired: list[TransitionRecord] = field(default_factory=list)
    extra: dict[str, list[str]] = field(default_factory=dict)


class HSM:
    """One robot's behavior engine: a validated hierarchy plus its runtime state.

    ``root``: the top behavior (object or name).  ``actuators``: the robot's VAs (an ActuatorSet,
    VirtualActuators, or an ``ActuatorSet.from_config`` mapping).  ``behaviors``: definitions
    referenced by name (those passed inline in ``activates`` are found automatically).
    Definitions are shared data: build one HSM per robot from the same definitions.
    """

    def __init__(
        self,
        root: str | Behavior,
        actuators: Any,
        behaviors: Iterable[Behavior] = (),
        *,
        log_size: int = 1024,
        hierarchy: str = "hsm",
        hysteresis: bool = True,
    ) -> None:
        if hierarchy not in HIERARCHY_MODES:
            raise HierarchyError(f"hierarchy must be one of {', '.join(map(repr, HIERARCHY_MODES))}, got {hierarchy!r}")
        self.hierarchy = hierarchy
        self.hysteresis = bool(hysteresis)
        if isinstance(actuators, ActuatorSet):
            self.actuators = actuators
        elif isinstance(actuators, Mapping):
            self.actuators = ActuatorSet.from_config(actuators)
        else:
            self.actuators = ActuatorSet(actuators)
        defs = definitions([*behaviors, root] if isinstance(root, Behavior) else behaviors)
        self.root: str = root.name if isinstance(root, Behavior) else root
        if self.root not in defs:
            raise HierarchyError(f"root behavior {self.root!r} is not defined; have {sorted(defs)}")
        for b in defs.values():
            for st in b.states:
                for sub in st.activates:
                    if sub not in defs:
                        raise HierarchyError(
                            f"behavior {b.name!r}, state {st.name!r} activates unknown behavior {sub!r}"
                        )
            for va in b.writes:
                if va not in self.actuators:
                    raise HierarchyError(
                        f"behavior {b.name!r} writes unknown virtual actuator {va!r}; "
                        f"this robot has {list(self.actuators)}"
                    )
        _check_cycles(defs, self.root)
        self.behaviors: Mapping[str, Behavior] = MappingProxyType(defs)
        self._compile(defs)
        self._vas: tuple[VirtualActuator, ...] = tuple(self.actuators.values())
        self._log: deque[TransitionRecord] = deque(maxlen=log_size)
        self.observers: list[Callable[[TickResult], None]] = []
        self.reset()

    def _compile(self, defs: Mapping[str, Behavior]) -> None:
        nodes: dict[str, BehaviorContext] = {}
        compiled: dict[str, dict[str, _CState]] = {
            n: {st.name: _CState(st) for st in b.states} for n, b in defs.items()
        }
        for name, b in defs.items():
            nodes[name] = BehaviorContext(b, compiled[name], nodes)
        for name, b in defs.items():
            for st in b.states:
                cs = compiled[name][st.name]
                cs.children = tuple(nodes[c] for c in st.activates)
                cs.children_rev = cs.children[::-1]
                cs.transitions = tuple(
                    _CTransition(compiled[name][t.target], _raw(t.condition), t.label, t.min_dwell, t.hold, i)
                    for i, t in enumerate(st.transitions)
                )
        self._nodes = nodes
        self._writes = {n: frozenset(b.writes) for n, b in defs.items()}
        self._flat_order = tuple(nodes[v.behavior] for v in preorder(defs, self.root) if v.first)

    @property
    def total_behaviors(self) -> int:
        """Behaviors in the hierarchy (reachable from the root): what ``hierarchy="flat"`` runs."""
        return len(self._flat_order)

    # --- state --------------------------------------------------------------------------------
    def reset(self) -> None:
        """Forget all runtime state: every behavior inactive, clock unset, log cleared."""
        for node in self._nodes.values():
            node.active = False
            node.stamp = 0
            node.restart(-math.inf)
        self._tick = 0
        self._now = -math.inf
        self._order: list[BehaviorContext] = []
        self._log.clear()

    @property
    def transition_log(self) -> tuple[TransitionRecord, ...]:
        """The most recent transitions (up to ``log_size``), oldest first."""
        return tuple(self._log)

    @property
    def active(self) -> tuple[str, ...]:
        return tuple(n.behavior for n in self._order)

    def context(self, behavior: str) -> BehaviorContext:
        """The runtime context of ``behavior`` (for tests and debugging)."""
        return self._nodes[behavior]

    def state_of(self, behavior: str) -> str | None:
        """Current state of ``behavior`` if active, else None."""
        node = self._nodes[behavior]
        return node.cstate.name if node.active else None

    # --- the tick -----------------------------------------------------------------------------
    def tick(self, sensors: Any, now: float) -> TickResult:
        """Advance one tick at simulated time ``now`` (seconds) with a read-only sensor snapshot:
        arbitration picks the active behaviors, flattening collects their requests, and each
        virtual actuator fuses its own (paper section 3)."""
        now = float(now)
        if not math.isfinite(now) or now < self._now:
            raise ValueError(f"tick time must be finite and non-decreasing: got {now} after {self._now}")
        sensors = read_only(sensors)
        self._tick += 1
        stamp = self._tick
        self._now = now
        walk = _Walk()
        arbitrate = self._arbitrate_flat if self.hierarchy == "flat" else self._arbitrate_hierarchy
        try:
            arbitrate(sensors, now, stamp, walk)
        except BaseException:
            # keep the runtime consistent for the next tick: whatever got activated is tracked
            self._order = list(dict.fromkeys(self._order + [v[0] for v in walk.visits]))
            self._log.extend(walk.fired)
            raise
        deactivated = []
        for node in self._order:
            if node.stamp != stamp:
                node.active = False
                deactivated.append(node.behavior)
        self._order = order = [v[0] for v in walk.visits]
        reqs, overridden = self._flatten(order, sensors)
        commands, results = self._fuse_all(reqs, overridden)
        path = tuple(
            [
                _new(
                    ActivationRecord,
                    (
                        n.behavior,
                        n.cstate.name,
                        d,
                        p,
                        now - n.entered_at,
                        now - n.activated_at,
                        n.params,
                        n.cstate.child_names,
                        tuple(walk.extra[n.behavior]) if n.behavior in walk.extra else (),
                    ),
                )
                for n, d, p in walk.visits
            ]
        )
        self._log.extend(walk.fired)
        result = TickResult(
            stamp,
            now,
            MappingProxyType(commands),
            MappingProxyType(results),
            path,
            tuple(walk.fired),
            tuple(walk.activated),
            tuple(deactivated),
        )
        for obs in self.observers:
            obs(result)
        return result

    # 1. arbitration -------------------------------------------------------------------------------
    def _arbitrate_hierarchy(self, sensors: Any, now: float, stamp: int, walk: _Walk) -> None:
        """Top-down, depth-first pre-order from the root, one transition per behavior at most: a
        behavior runs only while its parent's state activates it."""
        stack: list[tuple[BehaviorContext, int, str | None]] = [(self._nodes[self.root], 0, None)]
        while stack:
            node, depth, parent = stack.pop()
            if node.stamp == stamp:  # reused behavior, already ran this tick
                walk.extra.setdefault(node.behavior, []).append(parent)  # type: ignore[arg-type]
                continue
            node.stamp = stamp
            node.now = now
            if not node.active:
                node.active = True
                walk.activated.append(node.behavior)
                if node.definition.keep_state and node.activated_at > -math.inf:
                    node.resume(now)
                else:
                    node.restart(now)
            walk.visits.append((node, depth, parent))
            if node.latch_steps or node.cstate.transitions:
                self._step(node, sensors, now, walk.fired)
            if node.cstate.children:
                d1, me = depth + 1, node.behavior
                stack.extend([(child, d1, me) for child in node.cstate.children_rev])

    def _arbitrate_flat(self, sensors: Any, now: float, stamp: int, walk: _Walk) -> None:
        """``hierarchy="flat"`` (the ablation): every behavior runs its own FSA; none selects another."""
        for node in self._flat_order:
            node.stamp = stamp
            node.now = now
            if not node.active:
                node.active = True
                walk.activated.append(node.behavior)
                node.restart(now)
            elif node.cstate.final:  # done with its task and nobody to restart it: again
                node.restart(now)
            walk.visits.append((node, 0, None))
            if node.latch_steps or node.cstate.transitions:
                self._step(node, sensors, now, walk.fired)

    def _step(self, node: BehaviorContext, sensors: Any, now: float, fired: list[TransitionRecord]) -> None:
        """Step the latches, then fire the first enabled transition of the current state."""
        plain = not self.hysteresis
        for latch, cell in node.latch_steps:
            try:
                if plain:
                    latch.step_plain(cell, sensors, node, now)
                else:
                    latch.step(cell, sensors, node, now)
            except Exception as exc:
                raise self._error(node, f"latch {latch.name!r}", exc) from exc
        cs = node.cstate
        for tr in cs.transitions:
            if tr.min_dwell and now - node.entered_at < tr.min_dwell:
                continue
            try:
                ok = tr.fn(sensors, node)
            except Exception as exc:
                raise self._error(node, f"condition {tr.name!r}", exc) from exc
            if tr.hold:
                hold = node.hold_since
                if not ok:
                    hold[tr.index] = None  # type: ignore[index]
                    continue
                since = hold[tr.index]  # type: ignore[index]
                if since is None:
                    hold[tr.index] = since = now  # type: ignore[index]
                if now - since < tr.hold:
                    continue
            elif not ok:
                continue
            fired.append(_new(TransitionRecord, (now, self._tick, node.behavior, cs.name, tr.target.name, tr.name)))
            node.enter(tr.target, now)
            return

    # 2. flattening ----------------------------------------------------------------------------------
    def _flatten(
        self, order: Sequence[BehaviorContext], sensors: Any
    ) -> tuple[dict[str, list[Request]], dict[str, list[Contribution]]]:
        """Every policy on the activation path writes its request; an ancestor's overridable
        default is dropped where its active subtree asks for the same VA (not in the flat mode,
        where nothing is anyone's subtree)."""
        flat = self.hierarchy == "flat"
        reqs: dict[str, list[Request]] = {va.name: [] for va in self._vas}
        defaults: list[tuple[BehaviorContext, Request]] = []
        for node in order:
            cs = node.cstate
            for va, fn, const, weight, prio, overridable in cs.policies:
                try:
                    value = fn if const else fn(sensors, node)
                except Exception as exc:
                    raise self._error(node, f"policy for virtual actuator {va!r}", exc) from exc
                if value.__class__ is Command:
                    req = self._request(node, va, value, weight, prio)
                else:
                    req = _new(Request, (node.behavior, cs.name, va, value, weight, prio))
                reqs[va].append(req)
                if overridable and cs.children and req.value is not None and not flat:
                    defaults.append((node, req))
            if cs.joint is not None:
                self._run_joint(node, sensors, reqs)
        overridden = self._apply_defaults(defaults, reqs) if defaults else {}
        return reqs, overridden

    # 3. fusion ------------------------------------------------------------------------------------
    def _fuse_all(
        self, reqs: Mapping[str, list[Request]], overridden: Mapping[str, list[Contribution]]
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """One mechanism per VA: each fuses its own requests."""
        commands: dict[str, Any] = {}
        results = {}
        for va in self._vas:
            res = self._fuse(va, reqs[va.name])
            if va.name in overridden:
                # built directly: dataclasses.replace introspects the fields on every call
                res = res.__class__(res.va, res.command, res.trace + tuple(overridden[va.name]), res.detail)
            results[va.name] = res
            commands[va.name] = res.command
        return commands, results

    @staticmethod
    def _request(node: BehaviorContext, va: str, value: Any, weight: float, prio: float) -> Request:
        if value.__class__ is Command:
            return Request(
                node.behavior,
                node.cstate.name,
                va,
                value.value,
                weight if value.weight is None else float(value.weight),
                prio if value.priority is None else float(value.priority),
            )
        return Request(node.behavior, node.cstate.name, va, value, weight, prio)

    def _run_joint(self, node: BehaviorContext, sensors: Any, reqs: dict[str, list[Request]]) -> None:
        try:
            out = node.cstate.joint(sensors, node)
        except Exception as exc:
            raise self._error(node, "joint policy", exc) from exc
        if out is None:
            return
        writes = self._writes[node.behavior]
        for va, value in out.items():
            if va not in writes:
                raise BehaviorError(
                    node.behavior,
                    node.cstate.name,
                    "joint policy",
                    f"writes virtual actuator {va!r} that it does not declare (writes={sorted(writes)})",
                )
            reqs[va].append(self._request(node, va, value, 1.0, 0.0))

    @staticmethod
    def _apply_defaults(
        defaults: list[tuple[BehaviorContext, Request]], reqs: dict[str, list[Request]]
    ) -> dict[str, list[Contribution]]:
        """Drop an ancestor's default request when its active subtree requests the same VA."""
        own: dict[str, set] = {}
        for va, lst in reqs.items():
            for r in lst:
                if r.value is not None:
                    own.setdefault(r.behavior, set()).add(va)
        memo: dict[str, frozenset] = {}

        def below(node: BehaviorContext) -> frozenset:
            got = memo.get(node.behavior)
            if got is None:
                acc: set = set()
                for child in node.cstate.children:
                    acc |= own.get(child.behavior, set())
                    acc |= below(child)
                memo[node.behavior] = got = frozenset(acc)
            return got

        overridden: dict[str, list[Contribution]] = {}
        for node, req in defaults:
            if req.va in below(node):
                reqs[req.va] = [r for r in reqs[req.va] if r is not req]
                overridden.setdefault(req.va, []).append(
                    Contribution(req.behavior, req.state, req.value, req.weight, req.priority, 0.0, OVERRIDDEN)
                )
        return overridden

    @staticmethod
    def _fuse(va: VirtualActuator, requests: Sequence[Request]) -> Any:
        try:
            return va.fusion.fuse(va.name, requests, va.default)
        except FusionError:
            raise
        except Exception as exc:
            who = sorted({r.behavior for r in requests})
            raise FusionError(
                f"virtual actuator {va.name!r}: {va.fusion.kind} fusion failed on requests "
                f"from {who}: {type(exc).__name__}: {exc}"
            ) from exc

    @staticmethod
    def _error(node: BehaviorContext, where: str, exc: Exception) -> BehaviorError:
        return BehaviorError(node.behavior, node.cstate.name, where, f"{type(exc).__name__}: {exc}")
