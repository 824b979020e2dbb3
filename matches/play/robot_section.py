"""A team's robot: the `[robot]` table of a team file (or of a robot config file given to
`hsm-soccer model` and `hsm-soccer drill` with `--robot-config`).

```toml
[robot]
model = "kid_description/urdf/robot.urdf"  # a URDF or MJCF file, relative to this TOML;
                                           # left out: the built-in DARwIn-like robot
stand_knee_bend_deg = 50                   # the standing pose (optional)
stand_feet_spacing = 0.10                  # m between the soles' centres (optional: derived)

[robot.servo]        # the torque-speed line on every joint (defaults: the MX-28's)
stall_torque = 2.5   # N*m
no_load_speed = 5.76 # rad/s (or damping = stall_torque / no_load_speed, N*m*s/rad)
kp = 40.0

[robot.camera]
horizontal_fov_deg = 58.0
width = 320          # pixels (the aspect follows: square pixels)
height = 240

[robot.walk]         # gait.walk.WalkConfig fields, over the ones derived from the robot
com_height = 0.25

[robot.kick]         # gait.kicks.KickTuning: what `hsm-soccer tune-kick` finds for the robot
time_scale = 1.118   # (derived: sqrt of the leg-length ratio)
lean_x = 0.013       # m
ball_x = 0.012       # m
kicks = ["forward_left", "forward_right", "forward_inner_left", "forward_inner_right"]

[robot.getup_front]  # gait.getup.GetupTuning: what `hsm-soccer tune-getup` finds for the robot
time_scale = 0.96    # (likewise [robot.getup_back])
fold_knee = 0.086
```
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, fields, replace
from typing import Any

from gait.derived import manager_config_for
from gait.getup import GetupTuning
from gait.kicks import KICK_TYPES
from gait.manager import ManagerConfig
from gait.walk import WalkConfig
from robot_models import DARWIN_OP, ActuatorSpec, CameraSpec
from robot_models.robot_model import RobotModel

from .toml_file import read_toml

KEYS = (
    "model",
    "stand_knee_bend_deg",
    "stand_feet_spacing",
    "servo",
    "camera",
    "walk",
    "kick",
    "getup_front",
    "getup_back",
)
GETUP_KEYS = tuple(f.name for f in fields(GetupTuning))
GETUP_SCALES = ("time_scale", "rise_scale")
SERVO_KEYS = {"stall_torque": "torque_limit", "no_load_speed": "no_load_speed", "kp": "kp"}
SERVO_EXTRA = ("damping", "armature", "frictionloss")
CAMERA_KEYS = ("horizontal_fov_deg", "aspect", "width", "height")
KICK_KEYS = ("time_scale", "lean_x", "ball_x", "shot_speed", "kicks")
#: The tuning's offsets may be zero or negative; the scales must be positive.
KICK_OFFSETS = ("lean_x", "ball_x")
#: WalkConfig fields a robot file may set: the numbers (not the limits or the arm pose).
WALK_KEYS = tuple(f.name for f in fields(WalkConfig) if f.type in ("float", "int"))


def _number(value: Any, where: str, unit: str | None = None) -> float:
    """A positive number; with `unit`, any finite one (an offset, in `unit`)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where} must be a {'number (' + unit + ')' if unit else 'positive number'}, got {value!r}")
    if unit is None and value <= 0:
        raise ValueError(f"{where} must be a positive number, got {value!r}")
    return float(value)


def _raw_table(data: dict, key: str, known: tuple[str, ...], where: str) -> dict:
    table = data.get(key, {})
    if not isinstance(table, dict):
        raise ValueError(f"{where}: [robot.{key}] must be a table")
    unknown = sorted(set(table) - set(known))
    if unknown:
        raise ValueError(f"{where}: unknown key {unknown[0]!r} in [robot.{key}]; known keys: {', '.join(known)}")
    return table


def _table(data: dict, key: str, known: tuple[str, ...], where: str) -> dict:
    return {k: _number(v, f"{where}: [robot.{key}] {k}") for k, v in _raw_table(data, key, known, where).items()}


def _getup_table(data: dict, key: str, where: str) -> dict:
    out: dict[str, float] = {}
    for k, v in _raw_table(data, key, GETUP_KEYS, where).items():
        name = f"{where}: [robot.{key}] {k}"
        out[k] = _number(v, name, None if k in GETUP_SCALES else "rad")
    return out


def _kick_table(data: dict, where: str) -> dict:
    out: dict[str, Any] = {}
    for k, v in _raw_table(data, "kick", KICK_KEYS, where).items():
        name = f"{where}: [robot.kick] {k}"
        if k == "kicks":
            if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
                raise ValueError(f'{name} must be a list of kick names, such as ["forward_left"]')
            out[k] = tuple(v)
        else:
            out[k] = _number(v, name, "m" if k in KICK_OFFSETS else None)
    return out


@dataclass(frozen=True)
class RobotSection:
    """What `[robot]` says; `robot()` loads the model, `manager_config()` its motion settings."""

    model: str | None = None  # absolute path; None: the built-in robot
    stand: dict[str, float] = field(default_factory=dict)
    servo: dict[str, float] = field(default_factory=dict)
    camera: dict[str, float] = field(default_factory=dict)
    walk: dict[str, float] = field(default_factory=dict)
    kick: dict[str, Any] = field(default_factory=dict)
    getup_front: dict[str, float] = field(default_factory=dict)
    getup_back: dict[str, float] = field(default_factory=dict)
    source: str = "default"

    @classmethod
    def from_dict(cls, data: dict, *, base_dir: str, source: str) -> RobotSection:
        if not isinstance(data, dict):
            raise ValueError(f"{source}: [robot] must be a table")
        unknown = sorted(set(data) - set(KEYS))
        if unknown:
            raise ValueError(f"{source}: unknown key {unknown[0]!r} in [robot]; known keys: {', '.join(KEYS)}")
        model = data.get("model")
        if model is not None:
            if not isinstance(model, str) or not model:
                raise ValueError(f"{source}: [robot] model must be a file name, got {model!r}")
            model = os.path.normpath(os.path.join(base_dir, os.path.expanduser(model)))
        stand = {k: _number(data[k], f"{source}: [robot] {k}") for k in KEYS[1:3] if k in data}
        servo = _table(data, "servo", (*SERVO_KEYS, *SERVO_EXTRA), source)
        if "damping" in servo and "no_load_speed" in servo:
            raise ValueError(
                f"{source}: [robot.servo] give no_load_speed or damping, not both: damping is stall_torque / "
                "no_load_speed (the servo's torque-speed line)"
            )
        return cls(
            model=model,
            stand=stand,
            servo=servo,
            camera=_table(data, "camera", CAMERA_KEYS, source),
            walk=_table(data, "walk", WALK_KEYS, source),
            kick=_kick_table(data, source),
            getup_front=_getup_table(data, "getup_front", source),
            getup_back=_getup_table(data, "getup_back", source),
            source=source,
        )

    def actuator(self) -> ActuatorSpec:
        base = DARWIN_OP.actuator
        changes = {SERVO_KEYS[k]: v for k, v in self.servo.items() if k in SERVO_KEYS}
        changes |= {k: v for k, v in self.servo.items() if k in ("armature", "frictionloss")}
        spec = replace(base, **changes)
        if "damping" in self.servo:
            spec = replace(spec, no_load_speed=spec.torque_limit / self.servo["damping"])
        return spec

    def camera_spec(self) -> CameraSpec:
        optics = {k: v for k, v in self.camera.items() if k in ("horizontal_fov_deg", "aspect")}
        if "width" in self.camera or "height" in self.camera:
            config = self.camera_config()
            aspect = config.width / config.height
            if "aspect" in optics and abs(optics["aspect"] - aspect) > 1e-3:
                raise ValueError(
                    f"{self.source}: [robot.camera] aspect {optics['aspect']:g} is not width / height "
                    f"({config.width} / {config.height}); pixels are square: leave aspect out"
                )
            optics["aspect"] = aspect
        return replace(DARWIN_OP.camera, **optics)

    def camera_config(self):
        """The head camera's resolution (perception.camera.CameraConfig)."""
        from perception.camera import CameraConfig

        size = {}
        for key in ("width", "height"):
            if key in self.camera:
                value = self.camera[key]
                if value != int(value):
                    raise ValueError(f"{self.source}: [robot.camera] {key} must be a whole number of pixels")
                size[key] = int(value)
        return CameraConfig(**size)

    def robot(self) -> RobotModel:
        """The robot model (loaded from its file once per section)."""
        cached = _LOADED.get(self)
        if cached is None:
            cached = self._load()
            _LOADED[self] = cached
        return cached

    def _load(self) -> RobotModel:
        if self.model is None:
            changes: dict[str, Any] = {"actuator": self.actuator(), "camera": self.camera_spec()}
            changes |= self.stand
            return (
                DARWIN_OP
                if changes == {"actuator": DARWIN_OP.actuator, "camera": DARWIN_OP.camera}
                else (DARWIN_OP.with_changes(**changes))
            )
        from robot_models.file_robot import load_file_robot
        from robot_models.model_file import RobotFileError

        try:
            return load_file_robot(
                self.model,
                servo=self.actuator(),
                camera=self.camera_spec(),
                stand_knee_bend_deg=self.stand.get("stand_knee_bend_deg", 50.0),
                stand_feet_spacing=self.stand.get("stand_feet_spacing"),
            )
        except RobotFileError as exc:
            raise ValueError(f"{self.source}: [robot] {exc}") from None

    def manager_config(self) -> ManagerConfig:
        """The motion manager's settings: derived from the robot's geometry, then `[robot.walk]`."""
        config = manager_config_for(self.robot())
        if self.walk:
            walk = replace(config.walk, **{k: type(getattr(config.walk, k))(v) for k, v in self.walk.items()})
            config = replace(config, walk=walk)
        if self.kick:
            config = replace(config, kick=replace(config.kick, **self.kick))
            try:
                config.kick.kick_set(KICK_TYPES)
            except ValueError as exc:
                raise ValueError(f"{self.source}: [robot.kick] kicks: {exc}") from None
        for side, table in (("front", self.getup_front), ("back", self.getup_back)):
            if table:
                config = config.with_getup(side, replace(config.getup(side), **table))
        return config

    def label(self) -> str:
        return self.model or "built-in"

    def __hash__(self) -> int:
        tables = (self.stand, self.servo, self.camera, self.walk, self.kick, self.getup_front, self.getup_back)
        return hash((self.model, *(tuple(sorted(t.items())) for t in tables)))


_LOADED: dict[RobotSection, RobotModel] = {}


def load_robot_config(path: str) -> RobotSection:
    """A robot config file: a TOML holding a `[robot]` table, as a team file's."""
    data = read_toml(path, "robot config")
    if "robot" not in data:
        raise ValueError(f"{path}: no [robot] table (see docs/robot.md)")
    return RobotSection.from_dict(data["robot"], base_dir=os.path.dirname(os.path.abspath(path)), source=path)
