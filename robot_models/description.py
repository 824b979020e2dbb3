"""A parametric description of a DARwIn-OP-like kid-size humanoid.

The robot is *data*: every number that shapes the MJCF (and therefore what placo and MuJoCo see)
lives in these dataclasses. Change a field, regenerate, and both engines read the same new robot.

Conventions (placo's): x forward, y left, z up. Pitch joints turn about +y, roll about +x, yaw about
+z. A positive hip/ankle pitch swings the foot backward, a positive knee bends the knee, a positive
head pitch looks down. Left-side limits are the right-side ones mirrored through the sagittal plane
(roll and yaw change sign, pitch does not).

Sources for the default numbers: ROBOTIS/UPenn DARwIn-OP kinematics (link lengths), the DARwIn-OP
joint limits, the MX-28 datasheet (2.5 N*m stall, 55 rpm no-load at 12 V). See shared FACTS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

SIDES = ("left", "right")
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "elbow")
HEAD_JOINTS = ("head_yaw", "head_pitch")

#: Axis of each joint kind in its parent link frame.
JOINT_AXES: dict[str, tuple[float, float, float]] = {
    "hip_yaw": (0.0, 0.0, 1.0),
    "hip_roll": (1.0, 0.0, 0.0),
    "hip_pitch": (0.0, 1.0, 0.0),
    "knee": (0.0, 1.0, 0.0),
    "ankle_pitch": (0.0, 1.0, 0.0),
    "ankle_roll": (1.0, 0.0, 0.0),
    "shoulder_pitch": (0.0, 1.0, 0.0),
    "shoulder_roll": (1.0, 0.0, 0.0),
    "elbow": (0.0, 1.0, 0.0),
    "head_yaw": (0.0, 0.0, 1.0),
    "head_pitch": (0.0, 1.0, 0.0),
}

#: Right-side joint limits in degrees (DARwIn-OP); the left side is mirrored.
DARWIN_RIGHT_LIMITS_DEG: dict[str, tuple[float, float]] = {
    "hip_yaw": (-123.0, 53.0),
    "hip_roll": (-45.0, 59.0),
    "hip_pitch": (-100.0, 29.0),
    "knee": (-6.0, 130.0),
    "ankle_pitch": (-72.0, 80.0),
    "ankle_roll": (-44.0, 63.0),
    "shoulder_pitch": (-180.0, 180.0),
    "shoulder_roll": (-75.0, 135.0),
    "elbow": (-95.0, 70.0),
}
DARWIN_HEAD_LIMITS_DEG: dict[str, tuple[float, float]] = {
    "head_yaw": (-90.0, 90.0),
    "head_pitch": (-25.0, 55.0),
}


def joint_names() -> list[str]:
    """The 20 actuated joints in a fixed order: legs, arms, head."""
    names = [f"{side}_{j}" for side in SIDES for j in LEG_JOINTS]
    names += [f"{side}_{j}" for side in SIDES for j in ARM_JOINTS]
    names += list(HEAD_JOINTS)
    return names


def joint_kind(name: str) -> str:
    """'left_hip_roll' -> 'hip_roll'; head joints are their own kind."""
    for side in SIDES:
        if name.startswith(side + "_"):
            return name[len(side) + 1 :]
    return name


@dataclass(frozen=True)
class LinkMass:
    """Mass of one link, modelled as a solid box for its inertia.

    `com` is the centre of mass in the link frame, `box` the full extents of the box whose
    inertia stands in for the link's (a coarse but honest approximation for a servo-built robot).
    """

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    box: tuple[float, float, float] = (0.04, 0.04, 0.04)

    def diag_inertia(self) -> tuple[float, float, float]:
        x, y, z = self.box
        k = self.mass / 12.0
        return (k * (y * y + z * z), k * (x * x + z * z), k * (x * x + y * y))


def _default_masses() -> dict[str, LinkMass]:
    # Totals about 2.9 kg, the usual DARwIn-OP figure. Keys are link names without side prefix;
    # arm and leg links exist once per side.
    return {
        "trunk": LinkMass(0.975, (-0.01, 0.0, -0.03), (0.10, 0.12, 0.13)),
        "neck": LinkMass(0.025, (0.0, 0.0, 0.01), (0.03, 0.03, 0.03)),
        "head": LinkMass(0.16, (0.01, 0.0, 0.04), (0.08, 0.09, 0.08)),
        "shoulder": LinkMass(0.01, (0.0, 0.0, 0.0), (0.02, 0.02, 0.02)),
        "upper_arm": LinkMass(0.17, (0.0, 0.0, -0.03), (0.035, 0.04, 0.06)),
        "lower_arm": LinkMass(0.06, (0.0, 0.0, -0.06), (0.03, 0.03, 0.12)),
        "hip_yaw_link": LinkMass(0.03, (0.0, 0.0, 0.0), (0.03, 0.03, 0.02)),
        "hip_roll_link": LinkMass(0.17, (0.0, 0.0, 0.0), (0.04, 0.035, 0.05)),
        "thigh": LinkMass(0.12, (0.0, 0.0, -0.046), (0.035, 0.035, 0.093)),
        "shin": LinkMass(0.07, (0.0, 0.0, -0.046), (0.035, 0.035, 0.093)),
        "ankle_link": LinkMass(0.17, (0.0, 0.0, 0.0), (0.04, 0.035, 0.05)),
        "foot_link": LinkMass(0.08, (0.0, 0.0, -0.027), (0.104, 0.066, 0.013)),
    }


@dataclass(frozen=True)
class ActuatorSpec:
    """A position servo with an MX-28-like torque-speed line.

    MuJoCo gets a position actuator clipped at `torque_limit` plus joint damping of
    `torque_limit / no_load_speed` (the motor's back-EMF line): at full drive the net torque is
    `torque_limit - damping * speed`, which falls to zero at `no_load_speed`. So joint speeds stay
    near the servo's 5-6 rad/s with no controller in Python.
    """

    kp: float = 40.0
    torque_limit: float = 2.5
    no_load_speed: float = 5.76
    armature: float = 0.01
    frictionloss: float = 0.03

    @property
    def damping(self) -> float:
        return self.torque_limit / self.no_load_speed


@dataclass(frozen=True)
class CameraSpec:
    """The head camera: a pinhole with DARwIn-like field of view, mounted in the head."""

    horizontal_fov_deg: float = 58.0
    aspect: float = 4.0 / 3.0
    pos: tuple[float, float, float] = (0.033, 0.0, 0.034)  # in the head_pitch link frame
    pitch_deg: float = 0.0  # extra downward tilt of the lens relative to the head

    @property
    def vertical_fov_deg(self) -> float:
        half = math.radians(self.horizontal_fov_deg) / 2.0
        return math.degrees(2.0 * math.atan(math.tan(half) / self.aspect))

    def intrinsics(self, width: int, height: int) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) in pixels for an image of the given size (square pixels)."""
        fy = (height / 2.0) / math.tan(math.radians(self.vertical_fov_deg) / 2.0)
        return fy, fy, width / 2.0, height / 2.0


@dataclass(frozen=True)
class RobotDescription:
    """Everything that defines the robot's geometry, dynamics and sensors.

    Lengths in metres, masses in kilograms, angles in degrees where the name says so.
    """

    thigh_length: float = 0.093
    calf_length: float = 0.093
    ankle_height: float = 0.0335  # ankle roll axis to sole
    hip_offset_y: float = 0.037
    hip_offset_z: float = 0.096  # below the trunk origin
    shoulder_offset_y: float = 0.082
    shoulder_offset_z: float = 0.026  # above the trunk origin
    upper_arm_length: float = 0.060
    lower_arm_length: float = 0.129
    neck_offset_z: float = 0.051
    head_size: tuple[float, float, float] = (0.08, 0.09, 0.08)
    trunk_size: tuple[float, float, float] = (0.10, 0.11, 0.13)
    trunk_centre_drop: float = 0.035  # trunk box centre below the trunk origin
    foot_length: float = 0.104
    foot_width: float = 0.066
    sole_thickness: float = 0.012
    limb_radius: float = 0.016
    masses: dict[str, LinkMass] = field(default_factory=_default_masses)
    right_limits_deg: dict[str, tuple[float, float]] = field(default_factory=lambda: dict(DARWIN_RIGHT_LIMITS_DEG))
    head_limits_deg: dict[str, tuple[float, float]] = field(default_factory=lambda: dict(DARWIN_HEAD_LIMITS_DEG))
    actuator: ActuatorSpec = field(default_factory=ActuatorSpec)
    camera: CameraSpec = field(default_factory=CameraSpec)
    sole_friction: float = 1.0
    # The standing pose: knees bent (placo's solver sticks at the knee limit from straight legs),
    # feet a little wider than the hips so the walk's footprints do not overlap.
    stand_knee_bend_deg: float = 50.0
    stand_feet_spacing: float = 0.10

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                if not math.isfinite(value):
                    raise ValueError(f"RobotDescription.{f.name} must be finite, got {value!r}")
                if value < 0:
                    raise ValueError(
                        f"RobotDescription.{f.name} must not be negative, got {value!r}: "
                        "lengths, masses and angles in the description are magnitudes"
                    )
            elif isinstance(value, tuple) and all(isinstance(v, (int, float)) for v in value):
                if any(v <= 0 for v in value):
                    raise ValueError(f"RobotDescription.{f.name} must have positive extents, got {value!r}")
        for name, link in self.masses.items():
            if link.mass <= 0 or any(b <= 0 for b in link.box):
                raise ValueError(f"RobotDescription.masses[{name!r}] needs a positive mass and box, got {link!r}")
        for name, (lo, hi) in {**self.right_limits_deg, **self.head_limits_deg}.items():
            if lo >= hi:
                raise ValueError(f"joint limit for {name!r} is empty: {lo} >= {hi} degrees")
        for name in ("thigh_length", "calf_length", "ankle_height", "foot_length", "foot_width"):
            if getattr(self, name) == 0:
                raise ValueError(f"RobotDescription.{name} must be positive, got 0")
        if self.stand_feet_spacing < 2 * self.hip_offset_y - 1e-9:
            raise ValueError(
                "RobotDescription.stand_feet_spacing must be at least the hip width "
                f"({2 * self.hip_offset_y:.3f} m), got {self.stand_feet_spacing}"
            )

    def with_changes(self, **changes: Any) -> RobotDescription:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)

    # ---- derived data -------------------------------------------------------------------------

    def joint_limits(self) -> dict[str, tuple[float, float]]:
        """Limits in radians for every actuated joint, left side mirrored from the right."""
        out: dict[str, tuple[float, float]] = {}
        for name in joint_names():
            kind = joint_kind(name)
            if kind in self.head_limits_deg:
                lo, hi = self.head_limits_deg[kind]
            else:
                lo, hi = self.right_limits_deg[kind]
                if name.startswith("left_") and JOINT_AXES[kind][1] == 0.0:
                    lo, hi = -hi, -lo  # roll and yaw mirror; pitch does not
            out[name] = (math.radians(lo), math.radians(hi))
        return out

    def leg_length(self) -> float:
        return self.thigh_length + self.calf_length + self.ankle_height

    def standing_pose(self) -> dict[str, float]:
        """Joint angles (rad) of the default standing pose: trunk upright, soles flat."""
        half_bend = math.radians(self.stand_knee_bend_deg) / 2.0
        lateral = (self.stand_feet_spacing / 2.0) - self.hip_offset_y
        hip_to_ankle = (self.thigh_length + self.calf_length) * math.cos(half_bend)
        roll = math.asin(lateral / hip_to_ankle)
        pose = {name: 0.0 for name in joint_names()}
        for side, sign in (("left", 1.0), ("right", -1.0)):
            pose[f"{side}_hip_pitch"] = -half_bend
            pose[f"{side}_knee"] = 2.0 * half_bend
            pose[f"{side}_ankle_pitch"] = -half_bend
            pose[f"{side}_hip_roll"] = sign * roll
            pose[f"{side}_ankle_roll"] = -sign * roll
            pose[f"{side}_shoulder_roll"] = sign * math.radians(8.0)
            pose[f"{side}_elbow"] = -math.radians(30.0)
        pose["head_pitch"] = math.radians(20.0)
        return pose

    def standing_sole_height(self) -> float:
        """Height of the trunk origin above the soles in the standing pose."""
        half_bend = math.radians(self.stand_knee_bend_deg) / 2.0
        pose = self.standing_pose()
        roll = pose["left_hip_roll"]
        hip_to_ankle = (self.thigh_length + self.calf_length) * math.cos(half_bend)
        return self.hip_offset_z + hip_to_ankle * math.cos(roll) + self.ankle_height

    # ---- what every robot model answers (robot_models/robot_model.py) -------------------------

    def model_key(self) -> str:
        import hashlib

        return hashlib.sha1(repr(self).encode()).hexdigest()[:16]

    def placo_xml(self) -> str:
        from .mjcf import robot_spec

        return robot_spec(self, for_placo=True).to_xml()

    def add_to(self, spec, *, prefix, look, pos, yaw) -> None:
        from .mjcf import add_robot

        add_robot(spec, self, prefix=prefix, look=look, pos=pos, yaw=yaw)


DARWIN_OP = RobotDescription()
