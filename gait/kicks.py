"""Kicks (stub, replaced below)."""
from __future__ import annotations
from dataclasses import dataclass
from .motion import Motion

@dataclass(frozen=True)
class KickType:
    name: str

KICK_TYPES: dict[str, KickType] = {}

class KickSolver:
    def __init__(self, desc, walk_config, dt=0.01):
        pass

class KickMotion(Motion):
    def __init__(self, kind, solver):
        super().__init__()
