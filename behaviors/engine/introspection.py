"""Introspection as data: per-tick records, a text view of the active tree, static-graph exports.

Every tick yields a ``TickResult``: the activation path (behavior, state, depth, parent, timers,
parameters), the transitions that fired (with the condition's name) and each VA's fusion trace.
Loggers, recorders and video labels read these records; nothing re-derives them.  Renderers here
are plain functions over the records (visitor style), so the engine core stays small.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple
from collections.abc import Mapping

from .behavior import preorder
from .fusion import FusionResult

if TYPE_CHECKING:  # pragma: no cover
    from .hsm import HSM


class ActivationRecord(NamedTuple):
    """One active behavior this tick (after its transition, if any)."""

    behavior: str
    state: str
    depth: int
    parent: str | None  # the parent that reached it first (None for the root)
    time_in_state: float
    time_since_activation: float
    params: Mapping[str, Any]
    children: tuple[str, ...]  # sub-behaviors its state activates
    also_under: tuple[str, ...] = ()  # other parents that activated it this tick (it ran once)


class TransitionRecord(NamedTuple):
    """A transition that fired: at ``time``, ``behavior`` went ``source`` -> ``target`` on ``condition``."""

    time: float
    tick: int
    behavior: str
    source: str
    target: str
    condition: str


@dataclass(frozen=True)
class TickResult:
    """Everything one tick decided.  ``commands[va]`` is what goes to the motion layer."""

    tick: int
    now: float
    commands: Mapping[str, Any]
    fusion: Mapping[str, FusionResult]
    path: tuple[ActivationRecord, ...]
    transitions: tuple[TransitionRecord, ...]
    activated: tuple[str, ...]
    deactivated: tuple[str, ...]

    @property
    def active(self) -> tuple[str, ...]:
        """Active behaviors in traversal (pre-)order."""
        return tuple(r.behavior for r in self.path)

    def record(self, behavior: str) -> ActivationRecord:
        for r in self.path:
            if r.behavior == behavior:
                return r
        raise KeyError(f"behavior {behavior!r} is not active at tick {self.tick}")

    def state_of(self, behavior: str) -> str | None:
        """The behavior's state this tick, or None if it is not active."""
        for r in self.path:
            if r.behavior == behavior:
                return r.state
        return None

    def requests_of(self, behavior: str) -> dict[str, Any]:
        """``{va: (value, outcome)}`` for every request ``behavior`` made this tick."""
        return {va: (c.value, c.outcome) for va, fr in self.fusion.items() for c in fr.trace if c.behavior == behavior}


def render_text(result: TickResult, show_requests: bool = True) -> str:
    """The active tree as indented text, e.g.::

    Attacker: ApproachBall (1.20s)
      WalkToBall: Walk (1.20s)  gait=(0.3, 0.0, 0.0) used
      TrackBall: Track (1.20s)  head=... used
    """
    by_name = {r.behavior: r for r in result.path}
    reqs: dict[str, list[str]] = {}
    if show_requests:
        for va, fr in result.fusion.items():
            for c in fr.trace:
                reqs.setdefault(c.behavior, []).append(f"{va}={_short(c.value)} {c.outcome}")
    lines = [f"tick {result.tick} t={result.now:.3f}s"]
    seen = set()

    def visit(name: str, indent: int) -> None:
        r = by_name[name]
        pad = "  " * indent
        if name in seen:
            lines.append(f"{pad}{name} (shared, ran once above)")
            return
        seen.add(name)
        params = ", ".join(f"{k}={_short(v)}" for k, v in r.params.items())
        head = f"{pad}{name}{'(' + params + ')' if params else ''}: {r.state} ({r.time_in_state:.2f}s)"
        if reqs.get(name):
            head += "  " + "; ".join(reqs[name])
        lines.append(head)
        for child in r.children:
            visit(child, indent + 1)

    roots = [r.behavior for r in result.path if r.parent is None]
    for root in roots:
        visit(root, 0)
    return "\n".join(lines)


def _short(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, tuple):
        return "(" + ", ".join(_short(x) for x in v) + ")"
    return repr(v) if isinstance(v, str) else str(v)


def _ordered(hsm: HSM) -> list[str]:
    """Behaviors reachable from the root in the hierarchy's pre-order, then any others."""
    out = [v.behavior for v in preorder(hsm.behaviors, hsm.root) if v.first]
    return out + [n for n in hsm.behaviors if n not in out]


def _dq(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def export_dot(hsm: HSM) -> str:
    """The static hierarchy as Graphviz DOT: one cluster per behavior with its states and
    transitions (labelled with the condition names); dashed edges from a state to the initial state
    of each sub-behavior it activates.  Double circles mark initial states, grey boxes final ones."""
    lines = ["digraph HSM {", "  compound=true;", "  rankdir=TB;", "  node [shape=ellipse, fontsize=10];"]
    edges: list[str] = []
    for name in _ordered(hsm):
        b = hsm.behaviors[name]
        lines.append(f"  subgraph {_dq('cluster_' + name)} {{")
        extra = ", keep_state" if b.keep_state else ""
        lines.append(f"    label={_dq(name + extra)};")
        for st in b.states:
            attrs = [f"label={_dq(st.name + (' [' + ', '.join(st.policies) + ']' if st.policies else ''))}"]
            if st.name == b.initial:
                attrs.append("peripheries=2")
            if st.final:
                attrs.append("shape=box, style=filled, fillcolor=lightgrey")
            lines.append(f"    {_dq(name + '.' + st.name)} [{', '.join(attrs)}];")
            for tr in st.transitions:
                lines.append(
                    f"    {_dq(name + '.' + st.name)} -> {_dq(name + '.' + tr.target)} [label={_dq(tr.label)}];"
                )
            for sub in st.activates:
                tgt = sub + "." + hsm.behaviors[sub].initial
                edges.append(
                    f"  {_dq(name + '.' + st.name)} -> {_dq(tgt)} "
                    f"[style=dashed, arrowhead=empty, lhead={_dq('cluster_' + sub)}];"
                )
        lines.append("  }")
    return "\n".join(lines + edges + ["}"]) + "\n"


def _mid(s: str) -> str:
    return re.sub(r"\W", "_", s)


def _mq(s: str) -> str:
    return '"' + s.replace('"', "#quot;") + '"'


def export_mermaid(hsm: HSM) -> str:
    """The static hierarchy as a Mermaid flowchart: a subgraph per behavior, solid labelled edges
    for transitions, dotted edges from a state to each sub-behavior it activates."""
    lines = ["flowchart TD"]
    edges: list[str] = []
    for name in _ordered(hsm):
        b = hsm.behaviors[name]
        bid = "B_" + _mid(name)
        lines.append(f"  subgraph {bid}[{_mq(name)}]")
        lines.append(f"    {bid}__start(( )) --> {bid}__{_mid(b.initial)}")
        for st in b.states:
            sid = f"{bid}__{_mid(st.name)}"
            label = st.name + (" [" + ", ".join(st.policies) + "]" if st.policies else "")
            lines.append(f"    {sid}[[{_mq(label)}]]" if st.final else f"    {sid}({_mq(label)})")
            for tr in st.transitions:
                lines.append(f"    {sid} -->|{_mq(tr.label)}| {bid}__{_mid(tr.target)}")
            for sub in st.activates:
                edges.append(f"  {sid} -.-> B_{_mid(sub)}")
        lines.append("  end")
    return "\n".join(lines + edges) + "\n"
