"""The match arena: the KidSize pitch, goals, ball (robot_models/pitch_mjcf.py) and the teams'
robots composed into one MuJoCo world."""

from robot_models.pitch import BallSpec, FieldSpec
from robot_models.pitch_mjcf import add_ball, add_field
from .world import (
    MAX_ROBOTS_PER_TEAM,
    RobotPlacement,
    TeamSetup,
    World,
    WorldConfig,
    build_world,
    default_3v3,
    kickoff_formation,
    touchline_entry,
    robot_prefix,
)

__all__ = [
    "BallSpec",
    "FieldSpec",
    "add_ball",
    "add_field",
    "MAX_ROBOTS_PER_TEAM",
    "RobotPlacement",
    "TeamSetup",
    "World",
    "WorldConfig",
    "build_world",
    "default_3v3",
    "kickoff_formation",
    "touchline_entry",
    "robot_prefix",
]
