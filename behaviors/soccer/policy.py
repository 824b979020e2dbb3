"""A policy as a behavior: any callable ``observation -> action`` requests the robot's VAs.

``PolicyBehavior(policy)`` is a leaf behavior: each tick it builds the observation
(``observation.observe``, the same vector the learning environments give), calls the policy and
requests what the action says.  Placed in a state like any behavior, its gait request is
superposed with its siblings' (AvoidObstacle's detour still applies), its kick joins the vote and
its head target competes by priority (``head_priority``; TrackBall asks with 2).

An action is a mapping (what ``matches.learn``'s Dict action space samples)::

    {"gait": (vx, vy, wz),          # robot frame, m/s and rad/s; clipped by the gait VA
     "kick": 0 | 1..n | "name" | None,  # 0 or None: no kick; i: the i-th of sensors.kicks
     "head": (yaw, pitch) | None}   # rad; None: no head request

A missing key abstains for that VA.  ``load_callable("module:attr")`` finds a policy by name
(team TOMLs name policies this way: ``[policies]`` in ``team_config.py``).
"""

from __future__ import annotations

import importlib
import importlib.util
import math
import os
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable, Mapping, Sequence

from behaviors.engine.behavior import Behavior, Command, ControlState

from .commands import HeadTarget
from .observation import observe
from .sensors import KickRegion, SoccerSensors

#: The priority of a policy's head request: above TrackBall (2), so a policy that looks
#: somewhere gets to look there; a policy that leaves the head to TrackBall returns no "head".
POLICY_HEAD_PRIORITY = 3.0


@dataclass(frozen=True)
class PolicyAction:
    """A decoded action: what each VA is asked for (None: no request)."""

    gait: tuple[float, float, float] | None = None
    kick: str | None = None
    head: HeadTarget | None = None


def kick_name(kick: Any, kicks: Sequence[KickRegion]) -> str | None:
    """A kick choice as a kick name: 0 / None / "" is no kick, i >= 1 the i-th of ``kicks``."""
    if kick is None or kick == "":
        return None
    if isinstance(kick, str):
        if kick not in {k.name for k in kicks}:
            raise ValueError(f"unknown kick {kick!r}; this robot's kicks: {', '.join(k.name for k in kicks)}")
        return kick
    try:
        index = int(kick)
    except (TypeError, ValueError):
        raise ValueError(f"a kick choice is 0 (none), 1..{len(kicks)} or a kick name, got {kick!r}") from None
    if index != kick or not 0 <= index <= len(kicks):
        raise ValueError(f"a kick choice is 0 (none) or 1..{len(kicks)}, got {kick!r}")
    return kicks[index - 1].name if index else None


def _floats(value: Any, n: int, what: str) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} is {n} numbers, got {value!r}") from None
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise ValueError(f"{what} is {n} finite numbers, got {value!r}")
    return out


def decode_action(action: Mapping[str, Any], kicks: Sequence[KickRegion]) -> PolicyAction:
    """The VA requests of one action (see the module docstring); a malformed one is a ValueError."""
    if not isinstance(action, Mapping):
        raise ValueError(f"a policy returns a mapping with keys gait, kick, head; got {type(action).__name__}")
    unknown = sorted(set(action) - {"gait", "kick", "head"})
    if unknown:
        raise ValueError(f"unknown action key {unknown[0]!r}; an action has gait, kick and head")
    gait = action.get("gait")
    head = action.get("head")
    return PolicyAction(
        gait=_floats(gait, 3, "gait (vx, vy, wz)") if gait is not None else None,  # type: ignore[arg-type]
        kick=kick_name(action.get("kick"), kicks),
        head=HeadTarget(*_floats(head, 2, "head (yaw, pitch)")) if head is not None else None,
    )


def PolicyBehavior(
    policy: Callable[[Any], Mapping[str, Any]],
    name: str = "Policy",
    *,
    observation: Callable[[SoccerSensors], Any] = observe,
    head_priority: float = POLICY_HEAD_PRIORITY,
    doc: str = "",
) -> Behavior:
    """A leaf behavior that asks ``policy(observation(sensors))`` for its gait, kick and head.

    ``observation``: what the policy is given (default: the learning environments' vector, as a
    tuple of floats); pass ``lambda s: s`` to hand it the ``SoccerSensors`` snapshot itself.
    """
    if not callable(policy):
        raise TypeError(f"PolicyBehavior needs a callable observation -> action, got {policy!r}")

    def requests(s: SoccerSensors, ctx: Any) -> Mapping[str, Any]:
        act = decode_action(policy(observation(s)), s.kicks)
        head = Command(act.head, priority=head_priority) if act.head is not None else None
        return {"gait": act.gait, "kick": act.kick, "head": head}

    label = getattr(policy, "__qualname__", type(policy).__name__)
    return Behavior(
        name,
        [ControlState("Act", joint_policy=requests)],
        writes=("gait", "kick", "head"),
        params={"policy": label},
        doc=doc or f"VAs requested by the policy {label}",
    )


def load_callable(ref: str, base_dir: str = ".") -> Callable[..., Any]:
    """``"package.module:attr"`` or ``"file.py:attr"`` (relative to ``base_dir``) -> the callable."""
    module_ref, sep, attr = ref.rpartition(":")
    if not sep or not module_ref or not attr:
        raise ValueError(f"policy {ref!r} must be 'module:callable' or 'file.py:callable'")
    if module_ref.endswith(".py"):
        path = module_ref if os.path.isabs(module_ref) else os.path.join(base_dir, module_ref)
        if not os.path.exists(path):
            raise ValueError(f"policy {ref!r}: no such file {path}")
        spec = importlib.util.spec_from_file_location(f"hsm_policy_{abs(hash(path))}", path)
        module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
        spec.loader.exec_module(module)  # type: ignore[union-attr]
    else:
        try:
            module = importlib.import_module(module_ref)
        except ImportError as exc:
            raise ValueError(f"policy {ref!r}: cannot import {module_ref!r} ({exc})") from None
    target = getattr(module, attr, None)
    if not callable(target):
        raise ValueError(f"policy {ref!r}: {module_ref!r} has no callable {attr!r}")
    return target
