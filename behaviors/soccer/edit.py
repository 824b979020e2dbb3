"""Editing behavior definitions without touching their source: add a sub-behavior to a state,
add a transition or a state.  Definitions are immutable, so each helper returns a new Behavior
(the researcher's way to extend a role from a team plugin; see docs/researcher-guide.md).
"""

from __future__ import annotations

import dataclasses
from typing import Any
from collections.abc import Mapping, Sequence

from behaviors.engine.behavior import Behavior, ControlState, Transition


def activations(st: ControlState) -> list[str | Behavior]:
    """A state's sub-behaviors as objects where it was given objects (names otherwise).

    ``ControlState`` stores names plus the inline objects; rebuilding a state from the names alone
    would lose the objects, so every edit passes them back.
    """
    objs = {b.name: b for b in st.inline}
    return [objs.get(n, n) for n in st.activates]


def _replace_state(behavior: Behavior, state: str, **changes: Any) -> Behavior:
    behavior.state(state)  # KeyError naming the behavior if the state does not exist
    changes.setdefault("activates", None)
    states: list[ControlState] = []
    for st in behavior.states:
        if st.name == state:
            ch = dict(changes)
            if ch["activates"] is None:
                ch["activates"] = activations(st)
            st = dataclasses.replace(st, **ch)
        states.append(st)
    return dataclasses.replace(behavior, states=tuple(states))


def add_to_state(behavior: Behavior, state: str, *subs: Any, policies: Mapping[str, Any] | None = None) -> Behavior:
    """``behavior`` with ``subs`` also activated in ``state`` (and optional extra policies)."""
    st = behavior.state(state)
    changes: dict = {"activates": [*activations(st), *subs]}
    if policies:
        changes["policies"] = {**st.policies, **policies}
    return _replace_state(behavior, state, **changes)


def add_transition(behavior: Behavior, state: str, transition: Transition, *, first: bool = True) -> Behavior:
    """``behavior`` with one more transition out of ``state`` (checked first by default)."""
    st = behavior.state(state)
    ts: Sequence[Transition] = [transition, *st.transitions] if first else [*st.transitions, transition]
    return _replace_state(behavior, state, transitions=ts)


def add_state(behavior: Behavior, state: ControlState) -> Behavior:
    """``behavior`` with a new control state (reach it with ``add_transition``)."""
    return dataclasses.replace(behavior, states=(*behavior.states, state))
