"""What the gait, perception and the world ask of a robot, whoever wrote its model.

Two kinds of robot answer it: the built-in parametric one (`RobotDescription`, robot_models/
description.py) and one loaded from a URDF or MJCF file (`FileRobot`, robot_models/file_robot.py).
The layers above take a `RobotModel` and never ask which it is: the paper's point is that
behaviours written against virtual sensors and actuators move to another robot unchanged.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import mujoco

    from .description import ActuatorSpec, CameraSpec
    from .mjcf import RobotLook


class RobotModel(Protocol):
    """A humanoid with placo's joint and frame names (robot_models/description.py)."""

    @property
    def actuator(self) -> ActuatorSpec:
        """The servo on every joint (its torque-speed line)."""
        ...

    @property
    def camera(self) -> CameraSpec:
        """The head camera's optics."""
        ...

    @property
    def foot_length(self) -> float: ...

    @property
    def foot_width(self) -> float: ...

    @property
    def stand_feet_spacing(self) -> float:
        """m between the soles' centres in the standing pose (the walk's feet spacing)."""
        ...

    def joint_limits(self) -> dict[str, tuple[float, float]]:
        """rad, for every actuated joint."""
        ...

    def standing_pose(self) -> dict[str, float]:
        """Joint angles (rad) of the standing pose: trunk upright, soles flat, knees bent."""
        ...

    def standing_sole_height(self) -> float:
        """m from the soles up to the trunk origin in the standing pose."""
        ...

    def leg_length(self) -> float:
        """m from the hip pitch axis to the sole, leg straight."""
        ...

    def model_key(self) -> str:
        """A short digest that changes whenever the kinematics or the servo do (cache key)."""
        ...

    def placo_xml(self) -> str:
        """The robot alone as MJCF (no floor, no free joint): what placo and pinocchio load, from
        the same compiler that builds the simulated robot."""
        ...

    def add_to(
        self,
        spec: mujoco.MjSpec,
        *,
        prefix: str,
        look: RobotLook,
        pos: tuple[float, float, float],
        yaw: float,
    ) -> None:
        """Adds the robot with its servos, sensors and head camera to a world, under `prefix`."""
        ...
