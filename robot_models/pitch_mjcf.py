"""The KidSize pitch, goals and ball as MuJoCo model elements, built with mujoco.MjSpec from the
pitch's data (robot_models/pitch.py), as robot_models/mjcf.py builds a robot from its description.
The match arena (matches/arena) and the one-robot bench (robot_models/bench.py) start from
`pitch_spec`.

Dimensions follow the RoboCup Humanoid KidSize rules (2025): a 9 x 6 m field inside a 1 m border,
2.6 x 1.2 x 0.6 m goals with 10 cm white posts, and a FIFA size-1 ball. Lines are visual only; posts,
crossbar and net collide. The ball's rolling friction is chosen so a ball rolling at 2 m/s stops in
about 4 m on the turf (tests/matches/arena/test_field.py measures it; docs/world.md records the values).

Lights cast no shadows: with software rendering a shadow map costs ~25x a frame.
"""

from __future__ import annotations

import math

import mujoco

from .mjcf import configure_options
from .pitch import BallSpec, FieldSpec

WHITE = [0.95, 0.95, 0.95, 1.0]
TURF = [0.16, 0.50, 0.18, 1.0]
NET = [0.85, 0.85, 0.85, 0.35]
BALL_ORANGE = [1.0, 0.45, 0.0, 1.0]


def pitch_spec(
    field: FieldSpec = FieldSpec(),
    ball: BallSpec = BallSpec(),
    ball_xy: tuple[float, float] = (0.0, 0.0),
    timestep: float = 0.002,
    name: str = "kidsize",
) -> mujoco.MjSpec:
    """A model spec with the physics options, the pitch and the ball; robots are added to it."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    configure_options(spec, timestep=timestep)
    add_field(spec, field)
    add_ball(spec, ball, ball_xy)
    return spec


def _line(body, name: str, x0: float, y0: float, x1: float, y1: float, width: float) -> None:
    """A white strip from (x0, y0) to (x1, y1), lying on the turf, visual only."""
    length = math.hypot(x1 - x0, y1 - y0)
    yaw = math.atan2(y1 - y0, x1 - x0)
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[length / 2 + width / 2, width / 2, 0.0005],
        pos=[(x0 + x1) / 2, (y0 + y1) / 2, 0.001],
        quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
        rgba=WHITE,
        contype=0,
        conaffinity=0,
        group=1,
    )


def add_field(spec: mujoco.MjSpec, field: FieldSpec = FieldSpec()) -> None:
    """Adds turf, lines, goals, lights and the broadcast cameras to `spec`'s world."""
    world = spec.worldbody
    hl, hw, w = field.half_length, field.half_width, field.line_width
    world.add_geom(
        name="turf",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[hl + field.border, hw + field.border, 0.1],
        rgba=TURF,
        friction=[1.0, 0.005, 0.0001],
    )
    c = w / 2  # line centres sit half a width inside the outer edge
    _line(world, "line_touch_left", -hl + c, hw - c, hl - c, hw - c, w)
    _line(world, "line_touch_right", -hl + c, -hw + c, hl - c, -hw + c, w)
    for side, tag in ((1.0, "away"), (-1.0, "home")):
        x = side * (hl - c)
        _line(world, f"line_goal_{tag}", x, -hw + c, x, hw - c, w)
        for prefix, depth, width in (
            ("goal_area", field.goal_area_depth, field.goal_area_width),
            ("penalty_area", field.penalty_area_depth, field.penalty_area_width),
        ):
            xi = side * (hl - depth + c)
            _line(world, f"line_{prefix}_{tag}_front", xi, -width / 2 + c, xi, width / 2 - c, w)
            for s, label in ((1.0, "l"), (-1.0, "r")):
                _line(world, f"line_{prefix}_{tag}_{label}", x, s * (width / 2 - c), xi, s * (width / 2 - c), w)
        mark = side * (hl - field.penalty_mark_distance)
        _line(world, f"mark_penalty_{tag}", mark - 0.05, 0, mark + 0.05, 0, w)
        _add_goal(spec, field, side, tag)
    _line(world, "line_halfway", 0, -hw + c, 0, hw - c, w)
    _line(world, "mark_centre", -0.05, 0, 0.05, 0, w)
    radius = field.centre_circle_diameter / 2 - c
    segments = 32
    for i in range(segments):
        a0, a1 = 2 * math.pi * i / segments, 2 * math.pi * (i + 1) / segments
        _line(
            world,
            f"line_centre_circle_{i}",
            radius * math.cos(a0),
            radius * math.sin(a0),
            radius * math.cos(a1),
            radius * math.sin(a1),
            w,
        )
    _add_lights_and_cameras(spec, field)


def _add_goal(spec: mujoco.MjSpec, field: FieldSpec, side: float, tag: str) -> None:
    world = spec.worldbody
    r = field.post_diameter / 2
    (xp, yl), (_, yr) = field.goal_post_centres(side)
    top = field.goal_height + r
    for y, label in ((yl, "left"), (yr, "right")):
        world.add_geom(
            name=f"goal_{tag}_post_{label}",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[r, top / 2, 0],
            pos=[xp, y, top / 2],
            rgba=WHITE,
        )
    world.add_geom(
        name=f"goal_{tag}_crossbar",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[r, yl, 0],
        pos=[xp, 0, top],
        quat=[math.sqrt(0.5), math.sqrt(0.5), 0, 0],
        rgba=WHITE,
    )
    back = side * (field.half_length + field.goal_depth)
    t = 0.01
    mid = (xp + back) / 2
    half_depth = abs(back - xp) / 2
    panels = {
        "back": ([t, yl, field.goal_height / 2], [back + side * t, 0, field.goal_height / 2]),
        "top": ([half_depth, yl, t], [mid, 0, field.goal_height + t]),
        "left": ([half_depth, t, field.goal_height / 2], [mid, yl, field.goal_height / 2]),
        "right": ([half_depth, t, field.goal_height / 2], [mid, yr, field.goal_height / 2]),
    }
    for label, (size, pos) in panels.items():
        world.add_geom(name=f"goal_{tag}_net_{label}", type=mujoco.mjtGeom.mjGEOM_BOX, size=size, pos=pos, rgba=NET)


def _add_lights_and_cameras(spec: mujoco.MjSpec, field: FieldSpec) -> None:
    world = spec.worldbody
    world.add_light(
        name="sun",
        pos=[0, 0, 8],
        dir=[0.2, 0.1, -1],
        castshadow=0,
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.7, 0.7, 0.7],
    )
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.3, 0.3, 0.3]
    spec.visual.quality.shadowsize = 0
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 720
    # A broadcast view from the side of the field, and one from above.
    # Looks at the centre spot from 8 m behind the touch line, 4.2 m up (27.7 deg down).
    world.add_camera(
        name="broadcast", pos=[0, -(field.half_width + 5.0), 4.2], xyaxes=[1, 0, 0, 0, 0.465, 0.885], fovy=42
    )
    world.add_camera(name="top", pos=[0, 0, 10.5], xyaxes=[1, 0, 0, 0, 1, 0], fovy=50)


def add_ball(spec: mujoco.MjSpec, ball: BallSpec = BallSpec(), pos=(0.0, 0.0)) -> None:
    """A free ball named ``ball`` (body, joint ``ball_root`` and geom), resting on the turf."""
    body = spec.worldbody.add_body(name="ball", pos=[pos[0], pos[1], ball.radius])
    body.add_freejoint(name="ball_root")
    body.explicitinertial = True
    body.mass = ball.mass
    body.ipos = [0.0, 0.0, 0.0]  # must be set: unset, MjSpec leaves the centre of mass off the ball
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    i = ball.shell_inertia()
    body.inertia = [i, i, i]
    body.add_geom(
        name="ball",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[ball.radius, 0, 0],
        rgba=BALL_ORANGE,
        friction=[ball.sliding_friction, ball.torsional_friction, ball.rolling_friction],
        condim=6,
        priority=1,
    )
