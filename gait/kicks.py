"""Kicks on placo's KinematicsSolver: CubicSpline3D targets for the CoM, the trunk and the kicking foot.

placo's Python API has no kick, so each kick is a short script of spline keypoints solved by the
same whole-body IK the walk uses: shift the CoM over the support sole, lift, swing back, shoot,
swing back, put the foot down, recentre. Why this works with MX-28 servos: the shot spline runs
faster than the servos can follow, so the IK's targets lead and the servos run at their torque
and speed limits; foot speed is the limit on ball travel, so the shot also uses the body (the
trunk pitches into the shot and the arms counter-swing) to add to it.

Each KickType carries its kickable region: where the ball centre must be, in the robot frame
(origin between the feet on the ground, x forward, y left), for the kick to connect. Behaviors
line up until `region.contains(ball_x, ball_y)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import placo

from robot_models.robot_model import RobotModel

from .model import load_placo_robot, reset_placo_robot
from .motion import Motion
from .proprioception import JOINTS, Proprioception


@dataclass(frozen=True)
class KickRegion:
    """An axis-aligned box for the ball centre in the robot frame (m)."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max

    def centre(self) -> tuple[float, float]:
        return (self.x_min + self.x_max) / 2, (self.y_min + self.y_max) / 2

    def half_extents(self) -> tuple[float, float]:
        return (self.x_max - self.x_min) / 2, (self.y_max - self.y_min) / 2

    def as_dict(self) -> dict[str, float]:
        return dict(vars(self))


@dataclass(frozen=True)
class Key:
    """A spline keypoint at time t (s): position (m, robot frame) and velocity (m/s)."""

    t: float
    pos: tuple[float, float, float]
    vel: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class KickType:
    """One kick: which foot, which way the ball goes, where it must be, and its spline script.

    The script is written for a kick with the *left* foot; a right-foot kick mirrors y. Feet keys
    are offsets from each foot's rest position; CoM keys are (x, y) in the robot frame where y is
    measured in half feet-spacings (+1 = over the kicking foot, -1 = over the support foot).
    After the shot the kicking foot lands where its script ends (`advance`, forward) and the
    support foot steps up beside it: the landing catches the swing's momentum, which a kid-size
    robot on one 10 cm sole cannot absorb with its ankle alone.
    """

    name: str
    foot: str  # 'left' or 'right'
    direction: tuple[float, float]  # unit vector, robot frame
    region: KickRegion
    foot_keys: tuple[Key, ...]
    support_keys: tuple[Key, ...]
    com_keys: tuple[tuple[float, float, float], ...]  # (t, x, y in half-spacings)
    duration: float
    trunk_pitch: float = 0.0  # leaned into the shot (rad)
    arm_swing: float = 0.0  # shoulder pitch (rad) swung against the kicking leg during the shot
    #: Both arms swung back (rad) with the shot: their reaction pitches the trunk forward, against
    #: the reaction of the hip that swings the leg forward (which throws a light trunk back).
    arms_back: float = 0.0
    shot: tuple[float, float] = (1.1, 1.3)  # the shot window (s), for the lean and arm swing
    advance: tuple[float, float] = (0.0, 0.0)  # where the robot frame ends up (m), for odometry

    def mirrored(self, foot: str, name: str) -> KickType:
        """The same kick with the other foot (y flipped)."""

        def m(keys):
            return tuple(Key(k.t, (k.pos[0], -k.pos[1], k.pos[2]), (k.vel[0], -k.vel[1], k.vel[2])) for k in keys)

        r = self.region
        return replace(
            self,
            name=name,
            foot=foot,
            direction=(self.direction[0], -self.direction[1]),
            region=KickRegion(r.x_min, r.x_max, -r.y_max, -r.y_min),
            foot_keys=m(self.foot_keys),
            support_keys=m(self.support_keys),
            advance=(self.advance[0], -self.advance[1]),
        )


@dataclass(frozen=True)
class KickTuning:
    """How a robot's kicks differ from the scripts below, which were tuned on the built-in robot.

    A robot of another build needs them slower (`time_scale`: sqrt of the leg-length ratio, as a
    pendulum's period), with the CoM further forward over the support sole while on one foot
    (`lean_x`) and the ball further ahead (`ball_x`, the region moved forward: a longer foot's
    toe reaches further). `kicks` names the kick types the robot has (None: all); a kick that
    tips a robot over is better left out than chosen by the behaviours. Found for a robot by
    `hsm-soccer tune-kick` (gait/drills/kick_search.py), kept in its `[robot.kick]` table.
    """

    time_scale: float = 1.0
    lean_x: float = 0.0  # m
    ball_x: float = 0.0  # m
    shot_speed: float = 1.0  # scales the shot key's velocity
    kicks: tuple[str, ...] | None = None

    def is_identity(self) -> bool:
        return self == KickTuning()

    def apply(self, kind: KickType) -> KickType:
        """`kind` with this tuning: its script slowed by `time_scale` (speeds with it), the CoM
        leaning `lean_x` forward while off the middle, the region `ball_x` further ahead."""
        ts, shot_t = self.time_scale, kind.shot

        def stretch(keys: tuple[Key, ...], shot_speed: float = 1.0) -> tuple[Key, ...]:
            out = []
            for k in keys:
                gain = shot_speed if any(k.vel) else 1.0
                vx, vy, vz = (v * gain / ts for v in k.vel)
                out.append(Key(k.t * ts, k.pos, (vx, vy, vz)))
            return tuple(out)

        r = kind.region
        return replace(
            kind,
            foot_keys=stretch(kind.foot_keys, self.shot_speed),
            support_keys=stretch(kind.support_keys),
            com_keys=tuple((t * ts, x + (self.lean_x if y != 0 else 0.0), y) for t, x, y in kind.com_keys),
            duration=kind.duration * ts,
            shot=(shot_t[0] * ts, shot_t[1] * ts),
            region=KickRegion(r.x_min + self.ball_x, r.x_max + self.ball_x, r.y_min, r.y_max),
        )

    def kick_set(self, kinds: dict[str, KickType]) -> dict[str, KickType]:
        """The robot's kicks: those it has, tuned. An unknown name in `kicks` is a ValueError."""
        if self.kicks is not None:
            unknown = sorted(set(self.kicks) - set(kinds))
            if unknown:
                raise ValueError(f"unknown kick {unknown[0]!r}; known: {', '.join(sorted(kinds))}")
        if self.is_identity():
            return kinds
        chosen = {n: k for n, k in kinds.items() if self.kicks is None or n in self.kicks}
        return chosen if self.is_identity() else {n: self.apply(k) for n, k in chosen.items()}


def _forward_left() -> KickType:
    # Tuned in simulation (docs/gait.md): a lean of the trunk into the shot, or a stronger shot,
    # tips the robot over its support toe; both arms swung back add ~15% ball travel for free.
    return KickType(
        name="forward_left",
        foot="left",
        direction=(1.0, 0.0),
        region=KickRegion(0.12, 0.15, 0.03, 0.07),
        foot_keys=(
            Key(0.0, (0.0, 0.0, 0.0)),
            Key(0.6, (0.0, 0.0, 0.0)),
            Key(0.85, (-0.02, 0.0, 0.04)),
            Key(1.1, (-0.08, 0.0, 0.06)),
            # Shot key velocity 1.5 m/s (was 1.0): +6% ball travel; 1.6 fell 1/20, 1.8 fell 7/20.
            Key(1.25, (0.14, 0.0, 0.05), (1.5, 0.0, 0.0)),
            Key(1.5, (0.06, 0.0, 0.05)),
            Key(1.8, (0.0, 0.0, 0.03)),
            Key(2.0, (0.0, 0.0, 0.0)),
        ),
        support_keys=(Key(0.0, (0.0, 0.0, 0.0)), Key(2.8, (0.0, 0.0, 0.0))),
        com_keys=(
            (0.0, 0.0, 0.0),
            (0.6, 0.01, -0.9),
            (1.1, 0.0, -0.9),
            (1.6, 0.0, -0.9),
            (2.0, 0.0, -0.9),
            (2.6, 0.0, 0.0),
            (2.8, 0.0, 0.0),
        ),
        duration=2.8,
        arms_back=1.2,
        shot=(1.1, 1.3),
    )


def _side_right() -> KickType:
    """An inside-of-foot sweep: the left foot swings across in front of the right foot, ball goes right.

    The ball lies in front of the *support* foot (its centre ~0.15 m ahead, where the forward
    kick's ball also sits). The kicking foot steps forward to clear the support toe, winds up
    outward, then sweeps inward with the hip's adduction (and the support hip's yaw): a faster
    and stronger swing than the outward hip-roll one, which moved the ball ~0.2 m. The sweep
    stops 2 cm past the ball and the foot comes back slowly (a hard follow-through across the
    body threw the CoM behind the support heel). Keys found by a cross-entropy search in the
    kick drill (docs/gait.md); the kicking-side arm swings forward a little with the shot.
    """
    return KickType(
        name="side_right",
        foot="left",
        direction=(0.0, -1.0),
        region=KickRegion(0.131, 0.161, -0.062, -0.022),
        foot_keys=(
            Key(0.0, (0.0, 0.0, 0.0)),
            Key(0.6, (0.0, 0.0, 0.0)),
            Key(0.85, (0.03, 0.01, 0.04)),
            Key(1.1, (0.10, 0.047, 0.044)),
            Key(1.23, (0.10, -0.057, 0.044), (0.0, -1.57, 0.0)),
            Key(1.33, (0.10, -0.08, 0.044)),
            Key(2.14, (0.05, 0.0, 0.04)),
            Key(2.44, (0.0, 0.0, 0.03)),
            Key(2.64, (0.0, 0.0, 0.0)),
        ),
        support_keys=(Key(0.0, (0.0, 0.0, 0.0)), Key(3.44, (0.0, 0.0, 0.0))),
        com_keys=(
            (0.0, 0.0, 0.0),
            (0.6, 0.012, -0.9),
            (1.1, 0.012, -0.9),
            (1.73, 0.0025, -0.9),
            (2.64, 0.0, -0.9),
            (3.24, 0.0, 0.0),
            (3.44, 0.0, 0.0),
        ),
        duration=3.44,
        shot=(1.1, 1.23),
        arm_swing=-0.27,
    )


#: rad: the inner forward kick's ball turns this much toward the support foot (measured -18..+3 deg).
INNER_KICK_TURN = math.radians(-6.0)


def _forward_inner_left(forward: KickType) -> KickType:
    """The forward kick's script for a ball nearer the middle, in the gap between the feet.

    A walk that stops at the ball, or a dribble, leaves it centred between the feet, where no
    other region reaches (the side kicks start 2.2 cm out): the robot stood there until the kick
    timed out. Struck with the inside of the kicking foot's toe the ball goes 0.87-1.04 m, turned
    -18..+3 deg toward the support side (measured over the region's corners, no fall); at
    x = 0.125 the kicker tipped over (docs/gait.md). The region is 3 cm deep so that it keeps
    room inside the line-up's entry margin.
    """
    turn = INNER_KICK_TURN
    return replace(
        forward,
        name="forward_inner_left",
        direction=(math.cos(turn), math.sin(turn)),
        region=KickRegion(0.133, 0.163, 0.0, 0.03),
    )


def _registry() -> dict[str, KickType]:
    fl, sr = _forward_left(), _side_right()
    inner = _forward_inner_left(fl)
    kinds = (
        fl,
        fl.mirrored("right", "forward_right"),
        inner,
        inner.mirrored("right", "forward_inner_right"),
        sr,
        sr.mirrored("right", "side_left"),
    )
    return {k.name: k for k in kinds}


KICK_TYPES: dict[str, KickType] = _registry()


def register_kick(kind: KickType) -> None:
    """Adds a kick type (e.g. a tuned variant) to the registry behaviors and the manager use."""
    KICK_TYPES[kind.name] = kind


class KickSolver:
    """A whole-body IK of its own (so a kick never disturbs the walk's plan), reset per kick."""

    def __init__(self, desc: RobotModel, walk_config, dt: float = 0.01, robot: placo.HumanoidRobot | None = None):
        self.desc = desc
        self.walk_config = walk_config
        self.dt = dt
        self.robot = robot if robot is not None else load_placo_robot(desc)
        reset_placo_robot(self.robot)  # a reused model as a loaded one
        self.solver = placo.KinematicsSolver(self.robot)
        self.solver.enable_velocity_limits(True)
        self.solver.dt = dt
        self.solver.mask_fbase(False)
        eye = np.eye(4)
        self.left = self.solver.add_frame_task("left_foot", eye)
        self.right = self.solver.add_frame_task("right_foot", eye)
        self.com = self.solver.add_com_task(np.zeros(3))
        self.com.mask.set_axises("xy")
        self.trunk = self.solver.add_orientation_task("trunk", np.eye(3))
        self.joints = self.solver.add_joints_task()
        self.solver.add_regularization_task(1e-4)
        self._arms = dict(walk_config.arm_pose)
        self._arms.update({"head_yaw": 0.0, "head_pitch": 0.0})

    def reset(self, stand_pose: np.ndarray) -> None:
        self.robot.reset()
        for name, q in zip(JOINTS, stand_pose):
            self.robot.set_joint(name, float(q))
        self.robot.update_kinematics()
        self.robot.update_support_side("both")
        self.robot.ensure_on_floor()
        self.robot.update_kinematics()

    def targets(self) -> np.ndarray:
        return np.array([self.robot.get_joint(j) for j in JOINTS])


class KickMotion(Motion):
    """One kick, from the stand pose back to the stand pose; `done` when the foot is down again."""

    def __init__(self, kind: KickType, solver: KickSolver, stand_pose: np.ndarray):
        super().__init__()
        self.kind = kind
        self.name = kind.name
        self.duration = kind.duration
        self.ks = solver
        self.stand_pose = np.asarray(stand_pose, dtype=float)

    def start(self, p: Proprioception) -> None:
        super().start(p)
        ks, k = self.ks, self.kind
        ks.reset(self.stand_pose)
        r = ks.robot
        T_left = placo.flatten_on_floor(r.get_T_world_left())
        T_right = placo.flatten_on_floor(r.get_T_world_right())
        kick_T, sup_T = (T_left, T_right) if k.foot == "left" else (T_right, T_left)
        kicking, support = (ks.left, ks.right) if k.foot == "left" else (ks.right, ks.left)
        # The standing sole is a hard constraint; CoM and kicking foot trade off (weights tuned:
        # a CoM held much harder slows the foot, a foot held harder throws the CoM forward).
        kicking.configure("kick_foot", "soft", 10.0, 1.0)
        support.configure("support_foot", "hard", 1.0, 1.0)
        ks.com.configure("com", "soft", 10.0)
        ks.trunk.configure("trunk", "soft", 1.0)
        ks.joints.configure("arms", "soft", 0.5)
        self._tasks = (
            (kicking, kick_T, self._spline(k.foot_keys, kick_T[:3, 3]), k.foot_keys[-1].t),
            (support, sup_T, self._spline(k.support_keys, sup_T[:3, 3]), k.support_keys[-1].t),
        )
        com0 = r.com_world()
        mid = (kick_T[:3, 3] + sup_T[:3, 3]) / 2
        half = (kick_T[1, 3] - sup_T[1, 3]) / 2  # signed: towards the kicking foot
        self.com_spline = placo.CubicSpline3D()
        for t, x, y in k.com_keys:
            self.com_spline.add_point(t, np.array([com0[0] + x, mid[1] + y * half, com0[2]]), np.zeros(3))

    @staticmethod
    def _spline(keys, origin: np.ndarray) -> placo.CubicSpline3D:
        sp = placo.CubicSpline3D()
        for key in keys:
            sp.add_point(key.t, origin + np.array(key.pos), np.array(key.vel))
        return sp

    def _targets(self, t: float, p: Proprioception) -> np.ndarray:
        ks, k = self.ks, self.kind
        # (CubicSpline3D.duration() crashes in placo 0.10.2: the scripts' last key times are used.)
        for task, T0, spline, t_end in self._tasks:
            T = T0.copy()
            T[:3, 3] = spline.pos(min(t, t_end))
            task.T_world_frame = T
        ks.com.target_world = self.com_spline.pos(min(t, k.com_keys[-1][0]))
        w = self._shot_weight(t)
        pitch = w * k.trunk_pitch
        c, s = math.cos(pitch), math.sin(pitch)
        ks.trunk.R_world_frame = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        arms = dict(ks._arms)
        other = "right" if k.foot == "left" else "left"
        if k.arm_swing or k.arms_back:
            arms[f"{k.foot}_shoulder_pitch"] = w * (k.arms_back + k.arm_swing)
            arms[f"{other}_shoulder_pitch"] = w * (k.arms_back - k.arm_swing)
        ks.joints.set_joints(arms)
        ks.robot.update_kinematics()
        ks.solver.solve(True)
        ks.robot.update_kinematics()
        return ks.targets()

    def _shot_weight(self, t: float) -> float:
        """0 before the back-swing, 1 at the shot, back to 0 by the time the foot is down."""
        a, b = self.kind.shot
        if t < a - 0.25 or t > b + 0.5:
            return 0.0
        if t < a:
            return (t - (a - 0.25)) / 0.25
        if t <= b:
            return 1.0
        return 1.0 - (t - b) / 0.5
