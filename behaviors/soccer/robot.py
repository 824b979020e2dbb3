"""One soccer robot's behavior stack: ``build_soccer_robot(config)`` is the match runner's entry.

The runner calls it once per robot, then each control tick::

    robot = build_soccer_robot(TeamConfig.load("docs/examples/long_shot.toml"))
    cmd = robot.tick(sensors, now)        # SoccerSensors -> SoccerCommands
    cmd.gait, cmd.head, cmd.kick, cmd.message, cmd.role, cmd.result (TickResult)

The fused commands are sanitised for the motion layer here (gait and head clipped to the limits,
a kick name not in ``sensors.kicks`` dropped), whatever fusion a team configured.
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.util
import os
from dataclasses import dataclass
from typing import Any
from collections.abc import Mapping

from behaviors.engine.behavior import Behavior, definitions
from behaviors.engine.hsm import HSM

from .actuators import actuator_set
from .commands import HeadTarget, SoccerCommands
from .game import make_game
from .geometry import clamp
from .roles import make_roles
from .sensors import SoccerSensors
from .team import make_team
from .team_policies import apply_policies
from .team_config import TeamConfig


def flat_params(config: TeamConfig) -> dict[str, Any]:
    """All behavior parameters in one flat dict (section keys are unique across sections)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if not dataclasses.is_dataclass(value) or isinstance(value, type) or f.name in ("team", "engine"):
            continue
        for k, v in dataclasses.asdict(value).items():
            if k in out:
                raise ValueError(f"parameter {k!r} appears in two config sections")
            out[k] = v
    return out


def load_plugin(config: TeamConfig) -> Any:
    """The team's plugin module (``[team] plugin``: a .py path relative to the TOML, or a module)."""
    ref = config.team.plugin
    if not ref:
        return None
    if ref.endswith(".py"):
        path = ref if os.path.isabs(ref) else os.path.join(config.base_dir, ref)
        if not os.path.exists(path):
            raise ValueError(f"[team] plugin {ref!r}: no such file {path}")
        spec = importlib.util.spec_from_file_location(f"hsm_team_plugin_{abs(hash(path))}", path)
        assert spec is not None and spec.loader is not None  # a .py file always gets the source loader
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    return importlib.import_module(ref)


def build_hierarchy(config: TeamConfig = TeamConfig()) -> Behavior:
    """The root behavior (Game) of one team's hierarchy, plugin customisations applied.

    ``[engine] hysteresis = "off"`` builds it from ``config.without_hysteresis()`` and without the
    Team's role-change hold (the engine then collapses every latch too).
    """
    plain = config.engine.hysteresis == "off"
    if plain:
        config = config.without_hysteresis()
    p = flat_params(config)
    roles = make_roles(p)
    plugin = load_plugin(config)
    if plugin is not None:
        customize = getattr(plugin, "customize", None)
        if customize is None:
            raise ValueError(f"[team] plugin {config.team.plugin!r} defines no customize(roles, params, config)")
        changed = customize(dict(roles), p, config)
        roles = dict(changed) if changed is not None else roles
    if config.policies:  # [policies]: PolicyBehaviors in place of named sub-behaviors
        roles = apply_policies(roles, config.policies, config.base_dir)
    team = make_team(p, roles, hold=0.0) if plain else make_team(p, roles)
    track = definitions([roles["Attacker"]])["TrackBall"]  # SET reuses the Attacker's TrackBall
    return make_game(p, team, track)


@dataclass
class SoccerRobot:
    """An HSM plus the config it was built from; ``tick`` maps sensors to sanitised commands."""

    hsm: HSM
    config: TeamConfig

    def tick(self, sensors: SoccerSensors, now: float | None = None) -> SoccerCommands:
        t = sensors.now if now is None else now
        result = self.hsm.tick(sensors, t)
        c = result.commands
        # The gait VA's fusion keeps the vector within the team's speeds ([gait]); the motion
        # layer clips it once more, to what the robot can walk.
        vx, vy, wz = (tuple(float(x) for x in c["gait"]) + (0.0, 0.0, 0.0))[:3]
        gait = (vx, vy, wz)
        h = self.config.head
        yaw, pitch = c["head"] if c["head"] is not None else (0.0, 0.3)
        head = HeadTarget(clamp(float(yaw), -h.max_yaw, h.max_yaw), clamp(float(pitch), h.min_pitch, h.max_pitch))
        if isinstance(c["kick"], Mapping):
            raise ValueError(
                "the kick VA's fusion returned a ballot (a {kick: score} vote), not a kick: "
                'use fusion = {type = "voting"} or {type = "priority", ballots = true}'
            )
        kick = c["kick"] if c["kick"] in {k.name for k in sensors.kicks} else None
        return SoccerCommands(gait=gait, head=head, kick=kick, message=c["message"], role=c["role"], result=result)

    @property
    def total_behaviors(self) -> int:
        """Behaviors in this robot's hierarchy (result.json reports it per team)."""
        return self.hsm.total_behaviors

    def reset(self) -> None:
        self.hsm.reset()


def build_soccer_robot(
    config: TeamConfig | str | None = None,
    *,
    role: str | None = None,
    actuators: Mapping[str, Mapping[str, Any]] | None = None,
) -> SoccerRobot:
    """One robot's behavior stack from a TeamConfig or a team TOML path (None: the default team).

    ``role`` fixes the role (drills: ``role="Attacker"`` for ``drill score`` / ``drill avoid``);
    ``actuators`` overrides VA configs like the TOML's ``[actuators]``.
    """
    if config is None:
        config = TeamConfig()
    elif isinstance(config, (str, os.PathLike)):
        config = TeamConfig.load(os.fspath(config))
    if role is not None:
        config = config.replace("roles", fixed_role=role)
    root = build_hierarchy(config)
    hsm = HSM(
        root,
        actuator_set(config, actuators),
        hierarchy=config.engine.hierarchy,
        hysteresis=config.engine.hysteresis == "on",
    )
    return SoccerRobot(hsm, config)
