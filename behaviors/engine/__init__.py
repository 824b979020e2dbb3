"""The generic behavior engine (no soccer knowledge): see behaviors/__init__.py for the API."""

from .actuators import ActuatorSet, VirtualActuator
from .behavior import Behavior, Command, ControlState, Policy, Transition
from .conditions import Condition, after, child_finished, condition
from .context import BehaviorContext
from .errors import BehaviorError, FusionError, HierarchyError
from .fusion import (
    ABSTAINED,
    FUSION_MECHANISMS,
    LOST,
    OVERRIDDEN,
    USED,
    Contribution,
    FusionMechanism,
    FusionResult,
    Priority,
    Request,
    Superposition,
    Voting,
    WinnerTakeAll,
    make_fusion,
    register_fusion,
)
from .hsm import HSM
from .hysteresis import Hysteresis, Threshold
from .introspection import ActivationRecord, TickResult, TransitionRecord, export_dot, export_mermaid, render_text
from .sensors import VirtualSensors, read_only

__all__ = [
    "ABSTAINED",
    "FUSION_MECHANISMS",
    "LOST",
    "OVERRIDDEN",
    "USED",
    "ActivationRecord",
    "ActuatorSet",
    "Behavior",
    "BehaviorContext",
    "BehaviorError",
    "Command",
    "Condition",
    "Contribution",
    "ControlState",
    "FusionError",
    "FusionMechanism",
    "FusionResult",
    "HSM",
    "HierarchyError",
    "Hysteresis",
    "Policy",
    "Priority",
    "Request",
    "Superposition",
    "Threshold",
    "TickResult",
    "Transition",
    "TransitionRecord",
    "VirtualActuator",
    "VirtualSensors",
    "Voting",
    "WinnerTakeAll",
    "after",
    "child_finished",
    "condition",
    "export_dot",
    "export_mermaid",
    "make_fusion",
    "read_only",
    "register_fusion",
    "render_text",
]
