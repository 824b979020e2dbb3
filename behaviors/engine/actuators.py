"""Virtual actuators (VAs) and the per-robot set of them.

A VA is a named command channel (gait vector, kick type, head target, ...) with its own fusion
mechanism.  The set is configured per robot, not per behavior: the same hierarchy can run on robot X
fusing the gait by superposition and on robot Y by priority (the paper's Fig. 4).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any
from collections.abc import Iterable, Iterator, Mapping

from .errors import HierarchyError
from .fusion import make_fusion


@dataclass(frozen=True)
class VirtualActuator:
    """A command channel: ``fusion`` (mechanism, name or config mapping) and the ``default`` command
    used when nobody requests it this tick."""

    name: str
    fusion: Any
    default: Any = None
    doc: str = ""

    def __post_init__(self) -> None:
        if not self.name or not isinstance(self.name, str):
            raise HierarchyError(f"a virtual actuator needs a non-empty name, got {self.name!r}")
        fusion = make_fusion(self.fusion, self.name)
        fusion.check_default(self.name, self.default)
        object.__setattr__(self, "fusion", fusion)


class ActuatorSet(Mapping[str, VirtualActuator]):
    """The robot's VAs by name, in declaration order (immutable)."""

    __slots__ = ("_vas",)

    def __init__(self, actuators: Iterable[VirtualActuator]) -> None:
        vas = {}
        for va in actuators:
            if not isinstance(va, VirtualActuator):
                raise HierarchyError(f"ActuatorSet takes VirtualActuator objects, got {va!r}")
            if va.name in vas:
                raise HierarchyError(f"virtual actuator {va.name!r} is declared twice")
            vas[va.name] = va
        self._vas = vas

    @classmethod
    def from_config(cls, config: Mapping[str, Mapping[str, Any]]) -> ActuatorSet:
        """From plain data, e.g. a robot file::

        {"gait": {"fusion": {"type": "superposition", "max_norm": 0.3}, "default": (0, 0, 0)},
         "kick": {"fusion": {"type": "voting", "options": ["left", "right"]}}}
        """
        vas = []
        for name, spec in config.items():
            spec = dict(spec)
            if "fusion" not in spec:
                raise HierarchyError(f"virtual actuator {name!r}: config needs a 'fusion' entry")
            unknown = set(spec) - {"fusion", "default", "doc"}
            if unknown:
                raise HierarchyError(f"virtual actuator {name!r}: unknown config keys {sorted(unknown)}")
            vas.append(VirtualActuator(name, **spec))
        return cls(vas)

    def replace(self, name: str, **changes: Any) -> ActuatorSet:
        """A copy with one VA changed, e.g. ``replace("gait", fusion=Priority())``."""
        if name not in self._vas:
            raise HierarchyError(f"no virtual actuator {name!r}; have {list(self._vas)}")
        return ActuatorSet(dataclasses.replace(va, **changes) if n == name else va for n, va in self._vas.items())

    def __getitem__(self, name: str) -> VirtualActuator:
        return self._vas[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._vas)

    def __len__(self) -> int:
        return len(self._vas)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self._vas)

    def __repr__(self) -> str:
        return "ActuatorSet(" + ", ".join(f"{n}:{va.fusion.kind}" for n, va in self._vas.items()) + ")"
