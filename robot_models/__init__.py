"""Robot descriptions as data, and the MJCF they produce.

The bottom layer: gait/, perception/ and matches/ build on it; it imports none of them.
"""

from .description import DARWIN_OP, ActuatorSpec, CameraSpec, LinkMass, RobotDescription, joint_names
from .mjcf import (
    HEAD_CAMERA,
    IMU_SITE,
    REQUIRED_FRAMES,
    RobotLook,
    add_robot,
    configure_options,
    robot_spec,
    standing_qpos,
    write_robot_files,
)
from .proprioception import JOINTS, Proprioception, SensorReader

__all__ = [
    "DARWIN_OP", "ActuatorSpec", "CameraSpec", "LinkMass", "RobotDescription", "joint_names",
    "HEAD_CAMERA", "IMU_SITE", "REQUIRED_FRAMES", "RobotLook", "add_robot", "configure_options",
    "robot_spec", "standing_qpos", "write_robot_files", "JOINTS", "Proprioception", "SensorReader",
]
