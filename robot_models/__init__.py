"""Robot descriptions as data, the MJCF they produce, and the pitch they play on.

The bottom layer: gait/, perception/ and matches/ build on it; it imports none of them. Names are
loaded on first use, so the pure-data modules (the pitch, the description) do not pull MuJoCo
in: the referee and the behaviours' field run without it.
"""

from __future__ import annotations

import importlib

#: Each public name and the module that defines it.
_WHERE = {
    **dict.fromkeys(
        ("DARWIN_OP", "ActuatorSpec", "CameraSpec", "LinkMass", "RobotDescription", "joint_names"), "description"
    ),
    **dict.fromkeys(
        (
            "HEAD_CAMERA",
            "IMU_SITE",
            "REQUIRED_FRAMES",
            "RobotLook",
            "add_robot",
            "configure_options",
            "robot_spec",
            "standing_qpos",
            "write_robot_files",
        ),
        "mjcf",
    ),
    **dict.fromkeys(("SHELL_INERTIA_RATIO", "BallSpec", "FieldSpec"), "pitch"),
    **dict.fromkeys(("JOINTS", "Proprioception", "SensorReader", "imu_yaw"), "proprioception"),
    **dict.fromkeys(("FallConfig", "FallDetector", "FallStatus"), "fall"),
}

__all__ = list(_WHERE)


def __getattr__(name: str):
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'robot_models' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
