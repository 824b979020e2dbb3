"""The gait vector and its documented limits.

A gait vector is (vx, vy, wz): forward and leftward speed (m/s) and turn rate (rad/s, CCW) in the
robot's own frame. Behaviors may ask for anything; the walk clips to these limits and *reports*
what it clipped (`Clip.clipped`, `Clip.requested`), never silently. A NaN or infinite component
is refused with `InvalidGaitVector` (a ValueError): a broken upstream estimate must not turn into
a step.

The limits are measured, not wished for (docs/gait.md): forward 0.20 m/s is the MX-28 joint-speed
ceiling for this robot, and combined commands are scaled so that the sum of the normalised
components stays <= 1 (a fast turn while running forward is what trips a kid-size robot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


class InvalidGaitVector(ValueError):
    """A gait vector with a NaN or infinite component."""


@dataclass(frozen=True)
class GaitLimits:
    max_vx_forward: float = 0.20  # m/s
    max_vx_backward: float = 0.10  # m/s
    max_vy: float = 0.10  # m/s, either side
    max_wz: float = 1.0  # rad/s, either way
    #: Norm of (vx/max_vx, vy/max_vy, wz/max_wz) allowed; > 1 lets combined commands add up.
    max_combined: float = 1.0
    #: Below these magnitudes the command is "zero": the robot stands still instead of stepping.
    deadband_v: float = 0.01  # m/s
    deadband_wz: float = 0.05  # rad/s

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"GaitLimits.{name} must be a positive number, got {value!r}")

    def as_dict(self) -> dict[str, float]:
        return dict(vars(self))


@dataclass(frozen=True)
class Clip:
    """The outcome of clipping a requested gait vector to the limits."""

    requested: tuple[float, float, float]
    command: tuple[float, float, float]

    @property
    def clipped(self) -> bool:
        return any(abs(a - b) > 1e-9 for a, b in zip(self.requested, self.command))

    @property
    def is_zero(self) -> bool:
        return self.command == (0.0, 0.0, 0.0)


def validate(vector) -> tuple[float, float, float]:
    """(vx, vy, wz) as floats; raises InvalidGaitVector for a wrong length or non-finite value."""
    try:
        vx, vy, wz = (float(v) for v in vector)
    except (TypeError, ValueError) as exc:
        raise InvalidGaitVector(f"a gait vector is three numbers (vx, vy, wz), got {vector!r}") from exc
    for name, v in (("vx", vx), ("vy", vy), ("wz", wz)):
        if not math.isfinite(v):
            raise InvalidGaitVector(f"gait vector {name} is {v!r}: NaN and infinite commands are refused")
    return vx, vy, wz


def clip(vector, limits: GaitLimits) -> Clip:
    """Validates and clips `vector` to `limits`; a near-zero vector becomes exactly zero."""
    vx, vy, wz = validate(vector)
    req = (vx, vy, wz)
    vx = min(max(vx, -limits.max_vx_backward), limits.max_vx_forward)
    vy = min(max(vy, -limits.max_vy), limits.max_vy)
    wz = min(max(wz, -limits.max_wz), limits.max_wz)
    nx = vx / (limits.max_vx_forward if vx >= 0 else limits.max_vx_backward)
    norm = math.sqrt(nx * nx + (vy / limits.max_vy) ** 2 + (wz / limits.max_wz) ** 2)
    if norm > limits.max_combined:
        k = limits.max_combined / norm
        vx, vy, wz = vx * k, vy * k, wz * k
    if math.hypot(vx, vy) < limits.deadband_v and abs(wz) < limits.deadband_wz:
        vx = vy = wz = 0.0
    return Clip(requested=req, command=(vx, vy, wz))
