"""hsm-soccer behaviors: a behavioral hierarchical state machine (Hurdus & Hong, 2009).

Pure Python (stdlib only).  ``behaviors.engine`` is the generic engine; the soccer hierarchy will
live beside it in ``behaviors.soccer``.  Quick tour::

    from behaviors import Behavior, ControlState, Transition, HSM, VirtualActuator, Superposition

    walk = Behavior.leaf("WalkToBall", {"gait": lambda s, ctx: (s.ball_x, s.ball_y, 0.0)})
    root = Behavior("Root", [ControlState("Go", activates=[walk])])
    hsm = HSM(root, [VirtualActuator("gait", Superposition(max_norm=0.3), default=(0.0, 0.0, 0.0))])
    result = hsm.tick(sensors, now=0.01)
    result.commands["gait"]

See docs/behaviors.md for the tick semantics.
"""

from .engine import *  # noqa: F401,F403
from .engine import __all__  # noqa: F401
