"""Team files for matches: a TOML file with the line-up and the team's behavior configuration.

```toml
[lineup]
robots = 3            # 1..4
brain = "soccer"      # "soccer": the behavior HSM; "stand": robots that stand still (a baseline)

[sensors]             # "on" (default): the robot's own noisy sensors (robot_models/sensor_models.py)
noise = "off"         # "off": the simulator's exact readings

[robot]               # the team's robot (matches/play/robot_section.py); left out: the built-in one
model = "kid_description/urdf/robot.urdf"

[attacker]            # every other section is behaviors.soccer.TeamConfig's
close_enter = 0.5
```

With no file, a team is the default soccer team with three built-in robots.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

from behaviors.soccer.team_config import GaitSection, TeamConfig
from gait import GaitLimits
from robot_models.sensor_models import SensorNoise

from .robot_section import RobotSection
from .toml_file import read_toml

BRAINS = ("soccer", "stand")


@dataclass(frozen=True)
class TeamFile:
    robots: int = 3
    brain: str = "soccer"
    behavior: TeamConfig = field(default_factory=TeamConfig)
    robot: RobotSection = field(default_factory=RobotSection)
    #: Off by default: with them on, default matches fell more (docs/matches.md, 5 seeds).
    sensors: SensorNoise = field(default_factory=SensorNoise)
    source: str = "default"
    raw: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.robots, int) or not 1 <= self.robots <= 4:
            raise ValueError(f"{self.source}: [lineup] robots must be 1 to 4, got {self.robots!r}")
        if self.brain not in BRAINS:
            raise ValueError(f"{self.source}: [lineup] brain must be one of {', '.join(BRAINS)}, got {self.brain!r}")
        _check_speeds_within_the_walk(self.behavior.gait, GaitLimits(), self.source)

    def describe(self) -> dict[str, Any]:
        """What result.json records as the config used."""
        return {
            "source": self.source,
            "robots": self.robots,
            "brain": self.brain,
            "robot_model": self.robot.label(),
            "sensors": "on" if self.sensors.enabled else "off",
            "toml": self.raw,
        }


def _check_speeds_within_the_walk(gait: GaitSection, walk: GaitLimits, source: str) -> None:
    """A team may walk slower than the robot can, never faster: the motion layer would clip
    the command, and the skills, planning with the faster speed, would misjudge their timing."""
    for key, asked, limit in (
        ("max_forward", gait.max_forward, walk.max_vx_forward),
        ("max_backward", gait.max_backward, walk.max_vx_backward),
        ("max_side", gait.max_side, walk.max_vy),
        ("max_turn", gait.max_turn, walk.max_wz),
    ):
        if asked > limit:
            raise ValueError(
                f"{source}: [gait] {key} = {asked} is beyond what the robot walks ({limit}, the motion "
                f"layer's limit in gait/limits.py); set it to {limit} or less"
            )


def _sensors(table: Any, path: str) -> SensorNoise:
    if not isinstance(table, dict) or set(table) - {"noise"}:
        raise ValueError(f'{path}: [sensors] takes one key, noise = "on" or "off"')
    noise = table.get("noise", "on")
    if noise not in ("on", "off"):
        raise ValueError(f'{path}: [sensors] noise must be "on" or "off", got {noise!r}')
    return SensorNoise(enabled=noise == "on")


def load_team_file(path: str | None) -> TeamFile:
    if path is None:
        return TeamFile()
    data = read_toml(path, "team file")
    raw = dict(data)
    stray = sorted(key for key in data if key in {"robots", "brain"})
    if stray:
        raise ValueError(f"{path}: {stray[0]!r} belongs in the [lineup] table; write [lineup] above it")
    lineup = dict(data.pop("lineup", {}))
    known = {"robots", "brain"}
    unknown = set(lineup) - known
    if unknown:
        raise ValueError(f"{path}: unknown key {sorted(unknown)[0]!r} in [lineup]; known keys: brain, robots")
    base_dir = os.path.dirname(os.path.abspath(path))
    sensors = _sensors(data.pop("sensors", {}), path)
    robot = RobotSection.from_dict(data.pop("robot"), base_dir=base_dir, source=path) if "robot" in data else None
    behavior = TeamConfig.from_dict(data, base_dir=base_dir, source=path)
    return TeamFile(
        robots=lineup.get("robots", 3),
        brain=lineup.get("brain", "soccer"),
        behavior=behavior,
        robot=robot or RobotSection(),
        sensors=sensors,
        source=path,
        raw=raw,
    )
