"""The soccer robot's virtual actuators and their default fusion (paper §3.3).

=========  =====================================  ==============  ==========================
VA         command                                fusion          why
=========  =====================================  ==============  ==========================
gait       (vx, vy, wz) robot frame, m/s, rad/s   superposition   walk-to-ball + avoid = detour
head       HeadTarget(yaw, pitch) rad             priority        tracking beats the sweep
kick       kick name (from sensors.kicks) / None  voting          discrete kick types
message    TeamMessageOut                         priority        one payload per tick
role       role name / None                       priority        the team layer decides
=========  =====================================  ==============  ==========================

Kick names are data from the motion layer, so the kick vote declares no fixed options.  A team
TOML can replace any VA's fusion (``[actuators.gait] fusion = {type = "priority"}``);
``actuator_set(config)`` merges such overrides over the defaults.
"""

from __future__ import annotations

from typing import Any
from collections.abc import Mapping

from behaviors.engine.actuators import ActuatorSet, VirtualActuator
from behaviors.engine.errors import HierarchyError
from behaviors.engine.fusion import make_fusion

from .commands import HeadTarget
from .team_config import GaitSection, TeamConfig

VA_NAMES = ("gait", "head", "kick", "message", "role")


def default_spec(gait: GaitSection = GaitSection()) -> dict[str, dict[str, Any]]:
    """The default VA configuration as plain data (what a TOML override is merged into)."""
    return {
        "gait": {
            "fusion": {
                "type": "superposition",
                "dims": 3,
                "limits": [
                    (-gait.max_backward, gait.max_forward),
                    (-gait.max_side, gait.max_side),
                    (-gait.max_turn, gait.max_turn),
                ],
            },
            "default": (0.0, 0.0, 0.0),
        },
        "head": {"fusion": {"type": "priority"}, "default": HeadTarget(0.0, 0.3)},
        "kick": {"fusion": {"type": "voting"}, "default": None},
        "message": {"fusion": {"type": "priority"}, "default": None},
        "role": {"fusion": {"type": "priority"}, "default": None},
    }


def actuator_set(
    config: TeamConfig = TeamConfig(), overrides: Mapping[str, Mapping[str, Any]] | None = None
) -> ActuatorSet:
    """The robot's ActuatorSet: defaults, then ``config.actuators``, then ``overrides``."""
    spec = default_spec(config.gait)
    for source in (config.actuators, overrides or {}):
        for va, change in source.items():
            if va not in spec:
                raise HierarchyError(f"no virtual actuator {va!r} to configure; soccer VAs: {', '.join(VA_NAMES)}")
            merged = dict(spec[va])
            merged.update(change)
            if isinstance(merged.get("default"), list):
                merged["default"] = tuple(merged["default"])
            spec[va] = merged
    vas = []
    for name, s in spec.items():
        vas.append(VirtualActuator(name, make_fusion(s["fusion"], name), default=s.get("default")))
    return ActuatorSet(vas)
