"""A team TOML's ``[policies]``: put a policy (``PolicyBehavior``) where a named sub-behavior was.

```toml
[policies]
# behavior . state . sub-behavior it activates there  =  "module:callable" or "file.py:callable"
"Attacker.ApproachBall.WalkToBall" = "matches.learn.policies:walk_to_ball"
```

Only that state of that behavior changes: WalkToBall stays wherever else it runs (the Goalie's
ClearBall).  The replacement is named ``<sub-behavior>Policy`` (``WalkToBallPolicy``), so the
activation path and the video labels show where a policy acts.  The form of each entry is
checked when the file is read; the names and the import when the team's robots are built.
"""

from __future__ import annotations

import dataclasses
from typing import Any
from collections.abc import Mapping

from behaviors.engine.behavior import Behavior

from .edit import activations
from .policy import PolicyBehavior, load_callable

_FORM = (
    "[policies] keys are 'Behavior.State.SubBehavior' (quoted, or as nested tables) and values "
    "'module:callable' or 'file.py:callable'"
)


def _flatten(values: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in values.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            out.update(_flatten(value, path))
        else:
            out[path] = value
    return out


def check_policies(values: Any, source: str) -> dict[str, str]:
    """The ``[policies]`` table as {"Behavior.State.Sub": "module:callable"}; a bad form is a ValueError."""
    if not isinstance(values, Mapping):
        raise ValueError(f"{source}: [policies] must be a table; {_FORM}")
    out = {}
    for path, ref in _flatten(values).items():
        parts = path.split(".")
        if len(parts) != 3 or not all(parts):
            raise ValueError(f"{source}: [policies] key {path!r} is not 'Behavior.State.SubBehavior'; {_FORM}")
        if not isinstance(ref, str) or ":" not in ref:
            raise ValueError(f"{source}: [policies] {path!r} = {ref!r} is not 'module:callable'; {_FORM}")
        out[path] = ref
    return out


def _definitions(roots: Mapping[str, Behavior]) -> dict[str, Behavior]:
    found: dict[str, Behavior] = {}
    stack = list(roots.values())
    while stack:
        b = stack.pop()
        if b.name not in found:
            found[b.name] = b
            stack.extend(sub for st in b.states for sub in st.inline)
    return found


def _substitute(root: Behavior, new: Behavior, memo: dict[int, Behavior]) -> Behavior:
    """``root`` with every behavior named ``new.name`` below it (and itself) replaced by ``new``."""
    if root.name == new.name:
        return new
    done = memo.get(id(root))
    if done is not None:
        return done
    states, changed = [], False
    for st in root.states:
        subs = [_substitute(b, new, memo) if isinstance(b, Behavior) else b for b in activations(st)]
        if any(a is not b for a, b in zip(subs, activations(st))):
            st, changed = st.with_activates(subs), True
        states.append(st)
    memo[id(root)] = out = dataclasses.replace(root, states=tuple(states)) if changed else root
    return out


def with_policy(roles: Mapping[str, Behavior], path: str, policy: Any) -> dict[str, Behavior]:
    """``roles`` with the sub-behavior at ``path`` ("Behavior.State.Sub") replaced by ``PolicyBehavior(policy)``."""
    owner_name, state_name, sub = path.split(".")
    defs = _definitions(roles)
    owner = defs.get(owner_name)
    if owner is None:
        raise ValueError(
            f"[policies] {path!r}: no behavior {owner_name!r} in the team's roles (`hsm-soccer hsm-graph` lists them)"
        )
    try:
        state = owner.state(state_name)
    except KeyError:
        raise ValueError(
            f"[policies] {path!r}: {owner_name} has no state {state_name!r}; its states: "
            f"{', '.join(st.name for st in owner.states)}"
        ) from None
    if sub not in state.activates:
        raise ValueError(
            f"[policies] {path!r}: {owner_name}.{state_name} does not activate {sub!r}; it "
            f"activates {', '.join(state.activates) or 'nothing'}"
        )
    replacement = PolicyBehavior(policy, name=f"{sub}Policy", doc=f"A policy in place of {sub}")
    subs = [replacement if (b.name if isinstance(b, Behavior) else b) == sub else b for b in activations(state)]
    edited = dataclasses.replace(
        owner, states=tuple(st.with_activates(subs) if st.name == state_name else st for st in owner.states)
    )
    memo: dict[int, Behavior] = {}
    return {role: _substitute(b, edited, memo) for role, b in roles.items()}


def apply_policies(
    roles: Mapping[str, Behavior], policies: Mapping[str, str], base_dir: str = "."
) -> dict[str, Behavior]:
    """Every ``[policies]`` entry applied in turn (each callable loaded by ``load_callable``)."""
    out = dict(roles)
    for path, ref in policies.items():
        out = with_policy(out, path, load_callable(ref, base_dir))
    return out
