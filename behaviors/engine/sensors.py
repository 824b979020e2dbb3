"""Virtual sensors: the read-only snapshot behaviors decide from.

The engine is generic: the caller builds one immutable snapshot per tick (world model, game state,
team messages, motion state, ...) and passes it to ``HSM.tick``.  Behaviors only read it.  We accept
frozen dataclasses (subclass ``VirtualSensors``), NamedTuples/tuples and Mappings (wrapped in a
read-only proxy, O(1)); anything else is refused, so no behavior can change what its siblings see.
Keep nested fields immutable too (tuples, frozen dataclasses): the engine does not deep-copy.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

_READ_ONLY_TYPES: set[type] = {type(None), MappingProxyType}


@dataclass(frozen=True)
class VirtualSensors:
    """Base for typed sensor snapshots: subclass with ``@dataclass(frozen=True)``.

    Python refuses a non-frozen dataclass that inherits from a frozen one, so subclasses are
    read-only by construction.
    """


def read_only(sensors: Any) -> Any:
    """Return ``sensors`` as a read-only view, or raise TypeError if it cannot be made one."""
    t = type(sensors)
    if t in _READ_ONLY_TYPES:
        return sensors
    if isinstance(sensors, Mapping):
        return MappingProxyType(sensors)
    params = getattr(t, "__dataclass_params__", None)
    if (params is not None and params.frozen) or isinstance(sensors, tuple):
        _READ_ONLY_TYPES.add(t)
        return sensors
    kind = "a non-frozen dataclass" if dataclasses.is_dataclass(sensors) else t.__name__
    raise TypeError(f"virtual sensors must be read-only (a frozen dataclass, a NamedTuple or a Mapping); got {kind}")
