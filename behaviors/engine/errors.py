"""Exceptions of the behavior engine.

Build-time problems (a wrong hierarchy) are ``HierarchyError`` so they surface when a robot's
behavior engine is constructed, not minutes into a match.  Failures inside user code at tick time
are wrapped in ``BehaviorError`` naming the behavior, state and the condition/policy that raised,
so the match runner can isolate and report the robot.
"""

from __future__ import annotations


class HierarchyError(ValueError):
    """The static hierarchy or its configuration is invalid (raised at build time)."""


class BehaviorError(RuntimeError):
    """A condition, policy or latch raised (or misbehaved) while ticking.

    ``behavior``, ``state`` and ``where`` say exactly which piece of user code failed; the
    original exception is chained as ``__cause__``.
    """

    def __init__(self, behavior: str, state: str, where: str, message: str) -> None:
        super().__init__(f"behavior {behavior!r}, state {state!r}, {where}: {message}")
        self.behavior = behavior
        self.state = state
        self.where = where


class FusionError(ValueError):
    """Requests for one virtual actuator cannot be fused (wrong shape, unknown option, ...)."""
