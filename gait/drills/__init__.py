"""Drills: one robot (and a ball where needed) on the bench (robot_models/bench.py), one skill,
JSON metrics.

A drill is a function `fn(seed: int, params: dict) -> dict` registered under a name with its
default parameters. `hsm-soccer drill NAME --seed N [--param KEY=VALUE ...] [--json FILE]` runs
it. The motion drills live here (gait/drills/motion.py) so that the motion layer's tests run
them without the match layer; matches/drills adds the drills that play a short match. Adding a
drill: write a module that calls `register(...)` (or uses `@drill(...)`) and append the module to
DRILL_MODULES.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any
from collections.abc import Callable

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel
from robot_models.sensor_models import SensorNoise

from gait.determinism import reset_placo_random
from gait.manager import ManagerConfig

DrillFn = Callable[[int, dict[str, Any]], dict[str, Any]]

#: Modules whose import registers drills (matches/drills adds the match drills' module here).
DRILL_MODULES = ["gait.drills.motion"]


@dataclass(frozen=True)
class DrillSpec:
    name: str
    fn: DrillFn
    help: str = ""
    params: dict[str, Any] = field(default_factory=dict)


_REGISTRY: dict[str, DrillSpec] = {}


def register(name: str, fn: DrillFn, help: str = "", params: dict[str, Any] | None = None) -> None:
    if name in _REGISTRY and _REGISTRY[name].fn is not fn:
        raise ValueError(f"drill {name!r} is registered twice")
    _REGISTRY[name] = DrillSpec(name, fn, help, dict(params or {}))


def drill(name: str, help: str = "", **params: Any) -> Callable[[DrillFn], DrillFn]:
    """Decorator form of `register`; keyword arguments are the parameters' defaults."""

    def deco(fn: DrillFn) -> DrillFn:
        register(name, fn, help, params)
        return fn

    return deco


def registry() -> dict[str, DrillSpec]:
    for mod in DRILL_MODULES:
        importlib.import_module(mod)
    return dict(_REGISTRY)


def parse_params(spec: DrillSpec, pairs: list[str]) -> dict[str, Any]:
    """KEY=VALUE strings -> params, each coerced to its default's type; unknown keys refused."""
    params = dict(spec.params)
    for pair in pairs:
        if "=" not in pair:
            raise ValueError(f"--param wants KEY=VALUE, got {pair!r}")
        key, value = pair.split("=", 1)
        if key not in params:
            known = ", ".join(sorted(params)) or "none"
            raise ValueError(f"drill {spec.name!r} has no parameter {key!r} (known: {known})")
        default = params[key]
        try:
            if isinstance(default, bool):
                if value.lower() not in ("1", "0", "true", "false", "yes", "no"):
                    raise ValueError(value)
                params[key] = value.lower() in ("1", "true", "yes")
            elif isinstance(default, (int, float)):
                params[key] = type(default)(value)
            else:
                params[key] = value
        except ValueError:
            raise ValueError(f"parameter {key!r} must be a {type(default).__name__}, got {value!r}") from None
    return params


@dataclass(frozen=True)
class DrillRobot:
    """The robot a drill runs: its model, its motion configuration, and how the JSON names it."""

    model: RobotModel
    config: ManagerConfig
    label: str
    #: The robot's own noisy IMU and encoders by default, as in matches (robot_models/sensor_models.py,
    #: matches/play/team_file.py); `hsm-soccer drill --sensors off` gives the exact readings.
    sensors: SensorNoise = field(default_factory=SensorNoise)


def builtin_robot() -> DrillRobot:
    return DrillRobot(DARWIN_OP, ManagerConfig(), "built-in")


_robot: DrillRobot | None = None


def drill_robot() -> DrillRobot:
    """The robot of the drill now running (`run_drill`'s `robot`), the built-in one by default."""
    return _robot or builtin_robot()


def run_drill(
    name: str, seed: int, params: dict[str, Any] | None = None, robot: DrillRobot | None = None
) -> dict[str, Any]:
    global _robot
    specs = registry()
    if name not in specs:
        raise ValueError(f"unknown drill {name!r}; known: {', '.join(sorted(specs))}")
    spec = specs[name]
    full = dict(spec.params)
    full.update(params or {})
    reset_placo_random()  # the same seed gives the same drill whatever ran before in this process
    _robot = robot
    try:
        metrics = spec.fn(int(seed), full)
    finally:
        _robot = None
    used = robot or builtin_robot()
    sensors = "on" if used.sensors.enabled else "off"
    return {"drill": name, "seed": int(seed), "params": full, "robot": used.label, "sensors": sensors, **metrics}
