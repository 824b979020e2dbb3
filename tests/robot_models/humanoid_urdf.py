"""A kid-size humanoid written as a ROS-style package (urdf/robot.urdf, meshes/*.stl), for the
tests that load a robot from a file rather than from RobotDescription.

`write_humanoid` lays out a trunk, two six-joint legs, a two-joint head with a camera link and
(optionally) three-joint arms, named as placo's humanoid expects; the feet are STL meshes
referenced by ``package://`` URIs, as real URDFs write them. `leg_scale` lengthens the legs,
`mass_scale` makes every link heavier, `foot_scale` the feet larger, `forearm` (m) the lower arms
longer. `second_humanoid` is the robot issue 16 asks to differ from the built-in one.
"""

from __future__ import annotations

import os
import struct

import numpy as np

LEG = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
AXES = {"hip_yaw": "0 0 1", "hip_roll": "1 0 0", "hip_pitch": "0 1 0", "knee": "0 1 0", "ankle_pitch": "0 1 0",
        "ankle_roll": "1 0 0", "shoulder_pitch": "0 1 0", "shoulder_roll": "1 0 0", "elbow": "0 1 0"}  # fmt: skip


def write_stl_box(path: str, size: tuple[float, float, float]) -> None:
    """A binary STL of a box centred on its origin."""
    sx, sy, sz = (s / 2 for s in size)
    v = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)], dtype=np.float32)
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]  # fmt: skip
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(faces)))
        for face in faces:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0) + b"".join(struct.pack("<3f", *v[i]) for i in face) + b"\0\0")


#: kg per link (one side's), laid out as a servo-built robot's: the servos' weight sits at the hip
#: roll, ankle pitch and shoulder links (the built-in robot's figures, robot_models/description.py).
LINK_MASS = {
    "trunk": 0.975, "neck": 0.025, "head": 0.16,
    "hip_yaw": 0.03, "hip_roll": 0.17, "hip_pitch": 0.12, "knee": 0.07, "ankle_pitch": 0.17, "ankle_roll": 0.01,
    "foot": 0.08, "shoulder_pitch": 0.01, "shoulder_roll": 0.17, "elbow": 0.06,
}  # fmt: skip


def _link(
    name: str,
    mass: float = 0.0,
    box: tuple[float, float, float] | None = None,
    mesh: str | None = None,
    down: float = 0.0,
) -> str:
    """A link; its collision shape (a box or a mesh), `down` metres below the link's origin.

    Its mass is spread as a solid box's would be (centred on the shape; a link without a box
    counts as a 4 cm cube), so that the robot moves like a robot, not like point masses."""
    sx, sy, sz = box or (0.04, 0.04, 0.04)
    ixx, iyy, izz = (mass * (a * a + b * b) / 12 for a, b in ((sy, sz), (sx, sz), (sx, sy)))
    inertia = f'<inertia ixx="{ixx:.3e}" iyy="{iyy:.3e}" izz="{izz:.3e}" ixy="0" ixz="0" iyz="0"/>'
    centre = f'<origin xyz="0 0 {-down}"/>' if down else ""
    inertial = f'<inertial>{centre}<mass value="{mass}"/>{inertia}</inertial>' if mass > 0 else ""
    geometry = f'<box size="{box[0]} {box[1]} {box[2]}"/>' if box else f'<mesh filename="{mesh}"/>' if mesh else ""
    origin = f'<origin xyz="0 0 {-down}"/>' if down else ""
    shape = f"<collision>{origin}<geometry>{geometry}</geometry></collision>" if geometry else ""
    return f'<link name="{name}">{inertial}{shape}</link>'


def _joint(name: str, parent: str, child: str, xyz: str, kind: str = "revolute") -> str:
    axis = f'<axis xyz="{AXES.get(name.split("_", 1)[1], "0 1 0")}"/>' if kind == "revolute" else ""
    # Shoulders turn all the way round (as the DARwIn-OP's); every other joint +-2.5 rad.
    reach = 3.14 if name.endswith("shoulder_pitch") else 2.5
    limit = f'<limit lower="{-reach}" upper="{reach}" effort="2.5" velocity="5.6"/>' if kind == "revolute" else ""
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}"/>{axis}{limit}</joint>'
    )


def write_humanoid(
    folder: str,
    *,
    package: str = "kid_description",
    leg_scale: float = 1.0,
    mass_scale: float = 1.0,
    foot_scale: float = 1.0,
    forearm: float = 0.05,
    arms: bool = True,
    left_foot_frame: bool = True,
) -> str:
    """Writes the package under `folder`; returns the URDF's path."""
    root = os.path.join(folder, package)
    os.makedirs(os.path.join(root, "urdf"), exist_ok=True)
    os.makedirs(os.path.join(root, "meshes"), exist_ok=True)
    write_stl_box(os.path.join(root, "meshes", "foot.stl"), (0.104 * foot_scale, 0.066 * foot_scale, 0.02))
    thigh, calf, ankle = 0.093 * leg_scale, 0.093 * leg_scale, 0.033
    m = mass_scale
    mass = {name: m * kg for name, kg in LINK_MASS.items()}
    parts = [_link("trunk", mass["trunk"], box=(0.1, 0.12, 0.12))]
    for side, y in (("left", 0.037), ("right", -0.037)):
        parent = "trunk"
        offsets = {"hip_yaw": f"0 {y} -0.06", "knee": f"0 0 {-thigh}", "ankle_pitch": f"0 0 {-calf}"}
        for joint in LEG:
            child = f"{side}_{joint}_link"
            # Thigh and shin boxes hang between their joints, shorter than the bone: no part
            # touches another it is not jointed to.
            bone = {"hip_pitch": thigh, "knee": calf}.get(joint)
            kg = mass[joint]
            link = _link(child, kg, box=(0.04, 0.04, 0.8 * bone), down=bone / 2) if bone else _link(child, kg)
            parts += [link, _joint(f"{side}_{joint}", parent, child, offsets.get(joint, "0 0 0"))]
            parent = child
        foot = f"{side}_foot_link"
        parts += [_link(foot, mass["foot"], mesh=f"package://{package}/meshes/foot.stl")]
        parts += [_joint(f"{side}_foot_fixed", parent, foot, f"0.01 0 {-ankle + 0.01}", kind="fixed")]
        if side == "right" or left_foot_frame:
            parts += [_link(f"{side}_foot"), _joint(f"{side}_sole", foot, f"{side}_foot", "0 0 -0.01", kind="fixed")]
        if arms:
            parent = "trunk"
            for joint, xyz in (
                ("shoulder_pitch", f"0 {2.2 * y} 0.05"),
                ("shoulder_roll", "0 0 0"),
                ("elbow", "0 0 -0.06"),
            ):
                child = f"{side}_{joint}_link"
                link = (
                    _link(child, mass[joint], box=(0.03, 0.03, forearm), down=0.005 + forearm / 2)
                    if joint == "elbow"
                    else _link(child, mass[joint])
                )
                parts += [link, _joint(f"{side}_{joint}", parent, child, xyz)]
                parent = child
    parts += [_link("neck", mass["neck"]), _joint("head_yaw", "trunk", "neck", "0 0 0.08")]
    parts += [_link("head", mass["head"], box=(0.08, 0.08, 0.08)), _joint("head_pitch", "neck", "head", "0 0 0.03")]
    parts += [_link("camera"), _joint("camera_fixed", "head", "camera", "0.03 0 0.03", kind="fixed")]
    path = os.path.join(root, "urdf", "robot.urdf")
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<robot name="kid">\n' + "\n".join(parts) + "\n</robot>\n")
    return path


def second_humanoid(folder: str) -> str:
    """The robot that differs from the built-in one: legs 1.3 times as long, every link a quarter
    heavier, feet 15 % larger, longer forearms (its servos differ too: SECOND_TEAM_ROBOT)."""
    return write_humanoid(folder, leg_scale=1.3, mass_scale=1.25, foot_scale=1.15, forearm=0.11)


#: The second humanoid's `[robot]` table: its servos (3.1 N*m, 6.2 rad/s against the MX-28's 2.5
#: and 5.76) and the kick and get-up tunings `hsm-soccer tune-kick` / `tune-getup` found for it
#: (docs/robot.md).
SECOND_TEAM_ROBOT = {
    "model": "kid_description/urdf/robot.urdf",
    "servo": {"stall_torque": 3.1, "no_load_speed": 6.2},
    "kick": {
        "time_scale": 1.1193,
        "lean_x": 0.012,
        "ball_x": 0.006,
        "kicks": ["forward_left", "forward_right", "forward_inner_left", "forward_inner_right"],
    },
    # `hsm-soccer tune-getup` (seed 0, 8 rounds): 6 of 6 stood up from each side.
    "getup_front": {
        "time_scale": 0.7842,
        "rise_scale": 0.7650,
        "fold_hip_pitch": 0.0352,
        "fold_knee": 0.2027,
        "fold_ankle_pitch": -0.2836,
        "fold_shoulder_pitch": 0.1669,
        "fold_hip_roll": 0.0842,
        "throw_shoulder_pitch": 0.0436,
        "throw_hip_pitch": -0.0005,
    },
    "getup_back": {
        "time_scale": 0.7290,
        "rise_scale": 0.8032,
        "fold_hip_pitch": 0.0725,
        "fold_knee": 0.1646,
        "fold_ankle_pitch": -0.1078,
        "fold_shoulder_pitch": -0.1602,
        "fold_hip_roll": 0.0349,
        "throw_shoulder_pitch": -0.2916,
        "throw_hip_pitch": 0.0801,
    },
}
#: It falls walking at 0.20 m/s (10 of 10 30-s walks) and walks 0.18 m/s: its team walks 0.16.
SECOND_TEAM_GAIT = {"max_forward": 0.16}


def _toml_value(v) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return f'"{v}"' if isinstance(v, str) else repr(v)


def write_second_team(folder: str) -> str:
    """The second humanoid's package and a team file that fields it (`second.toml`), in `folder`."""
    second_humanoid(folder)
    lines = ["[robot]"]
    tables = {k: v for k, v in SECOND_TEAM_ROBOT.items() if isinstance(v, dict)}
    lines += [f"{k} = {_toml_value(v)}" for k, v in SECOND_TEAM_ROBOT.items() if k not in tables]
    for name, table in tables.items():
        lines += ["", f"[robot.{name}]", *(f"{k} = {_toml_value(v)}" for k, v in table.items())]
    lines += ["", "[gait]", *(f"{k} = {_toml_value(v)}" for k, v in SECOND_TEAM_GAIT.items())]
    path = os.path.join(folder, "second.toml")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


if __name__ == "__main__":  # python tests/robot_models/humanoid_urdf.py FOLDER
    import sys

    print(write_second_team(sys.argv[1]))
