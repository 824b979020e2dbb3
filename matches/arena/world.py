"""Composes the field, the ball and the robots of each team into one MuJoCo world.

Every robot's names carry a prefix ``<team>_<number>/`` (``home_1/trunk``, ``away_3/left_knee``), so
one adapter per robot can find its joints, actuators, sensors and camera by prefix. The home team
defends the goal at -x and attacks +x; the away team the reverse (in the first half: with two
halves the teams change ends, matches/referee/referee.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field as dc_field

import mujoco
import numpy as np

from robot_models import DARWIN_OP, RobotLook, standing_qpos
from robot_models.robot_model import RobotModel
from robot_models.pitch import BallSpec, FieldSpec, mirror_pose
from robot_models.pitch_mjcf import pitch_spec


MAX_ROBOTS_PER_TEAM = 4
#: Robots closer than this (trunk centres, metres) would start interpenetrating.
MIN_ROBOT_SEPARATION = 0.25
#: A robot's footprint radius: its centre must be this far inside the carpet's edge.
ROBOT_FOOTPRINT_RADIUS = 0.12

TEAM_COLORS = {"home": (0.10, 0.30, 0.95), "away": (0.80, 0.10, 0.75)}


@dataclass(frozen=True)
class RobotPlacement:
    """Where one robot starts: field frame, metres and radians."""

    number: int
    x: float
    y: float
    yaw: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "yaw"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"robot {self.number}: {name} must be finite, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class TeamSetup:
    name: str
    robots: tuple[RobotPlacement, ...]
    color: tuple[float, float, float] | None = None
    description: RobotModel = DARWIN_OP

    def __post_init__(self) -> None:
        if not self.name.isidentifier():
            raise ValueError(f"team name {self.name!r} must be a plain identifier such as 'home'")
        n = len(self.robots)
        if not 1 <= n <= MAX_ROBOTS_PER_TEAM:
            raise ValueError(f"team {self.name!r} has {n} robots; the KidSize rules allow 1 to {MAX_ROBOTS_PER_TEAM}")
        numbers = [r.number for r in self.robots]
        if len(set(numbers)) != len(numbers):
            raise ValueError(f"team {self.name!r} uses a player number twice: {sorted(numbers)}")

    def rgb(self) -> tuple[float, float, float]:
        return self.color or TEAM_COLORS.get(self.name, (0.5, 0.5, 0.5))


@dataclass(frozen=True)
class WorldConfig:
    teams: tuple[TeamSetup, ...]
    field: FieldSpec = dc_field(default_factory=FieldSpec)
    ball: BallSpec = dc_field(default_factory=BallSpec)
    ball_xy: tuple[float, float] = (0.0, 0.0)
    timestep: float = 0.002

    def __post_init__(self) -> None:
        names = [t.name for t in self.teams]
        if len(set(names)) != len(names):
            raise ValueError(f"two teams share a name: {names}")
        if not 0 < self.timestep <= 0.01:
            raise ValueError(f"timestep must be in (0, 0.01] s, got {self.timestep}")
        fx = self.field.half_length + self.field.border - ROBOT_FOOTPRINT_RADIUS
        fy = self.field.half_width + self.field.border - ROBOT_FOOTPRINT_RADIUS
        placed: list[tuple[str, float, float]] = []
        for team in self.teams:
            for r in team.robots:
                label = f"{team.name}_{r.number}"
                if abs(r.x) > fx or abs(r.y) > fy:
                    raise ValueError(
                        f"robot {label} at ({r.x:.2f}, {r.y:.2f}) is off the field: positions must lie "
                        f"within |x| <= {fx:.2f} m and |y| <= {fy:.2f} m (field plus border)"
                    )
                for other, ox, oy in placed:
                    if math.hypot(r.x - ox, r.y - oy) < MIN_ROBOT_SEPARATION:
                        raise ValueError(
                            f"robots {other} and {label} overlap: their centres are "
                            f"{math.hypot(r.x - ox, r.y - oy):.2f} m apart, at least "
                            f"{MIN_ROBOT_SEPARATION} m is needed"
                        )
                placed.append((label, r.x, r.y))
        bx, by = self.ball_xy
        if abs(bx) > self.field.half_length + self.field.border or abs(by) > self.field.half_width + self.field.border:
            raise ValueError(f"ball position {self.ball_xy} is off the carpet")

    def robot_prefixes(self) -> list[str]:
        return [robot_prefix(t.name, r.number) for t in self.teams for r in t.robots]


def robot_prefix(team: str, number: int) -> str:
    return f"{team}_{number}/"


def kickoff_formation(team: str, count: int = 3) -> tuple[RobotPlacement, ...]:
    """A default formation in a team's own half: goalie, attacker near the circle, defenders.

    Slots are written for the home team (own goal at -x); the away team's are turned by 180 deg.
    """
    if not 1 <= count <= MAX_ROBOTS_PER_TEAM:
        raise ValueError(f"a team has 1 to {MAX_ROBOTS_PER_TEAM} robots, got {count}")
    mirror = 1.0 if team == "home" else -1.0
    yaw = 0.0 if team == "home" else math.pi
    slots = [(-4.0, 0.0), (-1.0, 0.0), (-2.5, 1.2), (-2.5, -1.2)]
    return tuple(
        RobotPlacement(number=i + 1, x=mirror * x, y=mirror * y, yaw=yaw) for i, (x, y) in enumerate(slots[:count])
    )


#: x (team frame, own goal at -x) where robot n enters from its touch line at READY: the goalie
#: near its goal, the others in lanes level with their formation slots, so no two cross.
TOUCHLINE_ENTRY_X = (-4.0, -1.0, -2.5, -3.25)


def touchline_entry(team: str, count: int = 3, field: FieldSpec = FieldSpec()) -> tuple[RobotPlacement, ...]:
    """Where a team's robots stand before the match (KidSize): on the touch line of their own half
    (home on -y, away on +y), facing into the field, to walk to their kick-off positions at READY."""
    if not 1 <= count <= MAX_ROBOTS_PER_TEAM:
        raise ValueError(f"a team has 1 to {MAX_ROBOTS_PER_TEAM} robots, got {count}")
    sign = 1.0 if team == "home" else -1.0
    spots = [mirror_pose((x, -field.half_width, math.pi / 2), sign) for x in TOUCHLINE_ENTRY_X[:count]]
    return tuple(RobotPlacement(number=i + 1, x=x, y=y, yaw=yaw) for i, (x, y, yaw) in enumerate(spots))


def default_3v3(**kwargs) -> WorldConfig:
    return WorldConfig(
        teams=(TeamSetup("home", kickoff_formation("home")), TeamSetup("away", kickoff_formation("away"))),
        **kwargs,
    )


@dataclass
class World:
    """A compiled world: the model, the spec it came from and the config."""

    config: WorldConfig
    spec: mujoco.MjSpec
    model: mujoco.MjModel

    def initial_qpos(self) -> np.ndarray:
        """qpos0 with every robot in its standing pose."""
        qpos = self.model.qpos0.copy()
        for team in self.config.teams:
            for r in team.robots:
                prefix = robot_prefix(team.name, r.number)
                robot_q = standing_qpos(self.model, team.description, prefix)
                mask = _robot_joint_mask(self.model, prefix)
                qpos[mask] = robot_q[mask]
        return qpos

    def make_data(self) -> mujoco.MjData:
        data = mujoco.MjData(self.model)
        data.qpos[:] = self.initial_qpos()
        for team in self.config.teams:
            for r in team.robots:
                prefix = robot_prefix(team.name, r.number)
                for name, angle in team.description.standing_pose().items():
                    data.ctrl[self.model.actuator(prefix + name).id] = angle
        mujoco.mj_forward(self.model, data)
        return data

    def to_xml(self) -> str:
        return self.spec.to_xml()


def _robot_joint_mask(model: mujoco.MjModel, prefix: str) -> np.ndarray:
    mask = np.zeros(model.nq, dtype=bool)
    for j in range(model.njnt):
        if model.joint(j).name.startswith(prefix) and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            mask[model.jnt_qposadr[j]] = True
    return mask


def build_world(config: WorldConfig) -> World:
    """Builds and compiles the world described by `config`."""
    spec = pitch_spec(
        config.field,
        config.ball,
        config.ball_xy,
        config.timestep,
        name="kidsize_" + "_v_".join(f"{t.name}{len(t.robots)}" for t in config.teams),
    )
    for team in config.teams:
        for r in team.robots:
            desc = team.description
            desc.add_to(
                spec,
                prefix=robot_prefix(team.name, r.number),
                look=RobotLook(team_color=team.rgb(), number=r.number),
                pos=(r.x, r.y, desc.standing_sole_height()),
                yaw=r.yaw,
            )
    return World(config=config, spec=spec, model=spec.compile())
