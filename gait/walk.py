"""The walk: placo's footstep planner, ZMP pattern generator and whole-body IK, replanned online.

Why this shape:
- The gait vector may change every tick; footsteps are replanned at most every `replan_period`
  and only where placo allows it (not in double support, start or end supports), which is the
  soonest a new command can take effect without a discontinuity.
- A zero command must not step in place (placo's repetitive planner would): the walk replans
  a two-step stop, lets the trajectory end in double support, and then holds that pose.
- The engine integrates a kinematic model of the robot (placo's floating base), so its own plan
  is its odometry: the flattened trunk pose in placo's world, differenced between reads.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np
import placo

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel

from .limits import Clip, GaitLimits, clip
from .model import load_placo_robot, reset_placo_robot
from .proprioception import JOINTS


@dataclass(frozen=True)
class WalkConfig:
    """placo walk parameters (see docs/gait.md for how each was chosen)."""

    single_support_duration: float = 0.25
    single_support_timesteps: int = 10
    double_support_ratio: float = 0.2
    startend_double_support_ratio: float = 1.5
    planned_timesteps: int = 48
    com_height: float = 0.20
    trunk_pitch: float = 0.0
    foot_height: float = 0.02
    foot_rise_ratio: float = 0.2
    zmp_margin: float = 0.01
    #: Soonest replan after the last one (s), when the command changed.
    replan_period: float = 0.1
    #: Replan at least this often (s) to keep the planned horizon ahead, even on a steady command.
    refresh_period: float = 0.6
    #: A command change smaller than this (m/s, rad/s per component) does not trigger a replan.
    replan_tolerance: float = 0.005
    #: A changed command is replanned only if it moves one of the next `footstep_lookahead`
    #: supports' footsteps by more than this (m, rad): the footstep plan is cheap, the CoM QP
    #: (replan) is not, and a few millimetres of footstep are below what the robot can place.
    footstep_tolerance_xy: float = 0.005
    footstep_tolerance_yaw: float = 0.02
    footstep_lookahead: int = 4
    #: Footsteps per plan. The CoM QP spans every planned support and its cost grows ~cubically
    #: with them; a constraint 1.2 s ahead moves today's CoM by ~exp(-omega * 1.2 s) ~ 2e-4 of
    #: it (omega = sqrt(g / com_height)), so 4 steps (1.2 s) plan the same motion as 6 (joint
    #: targets within 2e-4 rad) at ~40 % of the walk's cost; replans keep it 2 steps ahead.
    plan_steps: int = 4
    stop_steps: int = 2
    #: Largest change of the commanded vector per second (m/s^2, rad/s^2): smooth starts and stops.
    accel_v: float = 0.5
    accel_wz: float = 3.0
    #: placo's planner delivers only part of a lateral step: commanded dy is scaled by this.
    lateral_gain: float = 1.45
    #: Likewise for turning (measured: 0.64 of the commanded yaw rate without it).
    turn_gain: float = 1.55
    #: What the robot really covers per planned metre forward (slip and compliance): odometry scale.
    odometry_forward_scale: float = 1.0
    limits: GaitLimits = field(default_factory=GaitLimits)
    arm_pose: dict[str, float] = field(
        default_factory=lambda: {
            "left_shoulder_pitch": 0.0,
            "right_shoulder_pitch": 0.0,
            "left_shoulder_roll": math.radians(8.0),
            "right_shoulder_roll": -math.radians(8.0),
            "left_elbow": -math.radians(30.0),
            "right_elbow": -math.radians(30.0),
        }
    )

    @property
    def step_period(self) -> float:
        return self.single_support_duration * (1.0 + self.double_support_ratio)


class WalkPhase(enum.Enum):
    STANDING = "standing"
    WALKING = "walking"
    STOPPING = "stopping"


def _yaw(T: np.ndarray) -> float:
    return math.atan2(T[1, 0], T[0, 0])


class WalkEngine:
    """Turns a gait vector into 20 joint targets each control tick (`step`)."""

    def __init__(
        self,
        desc: RobotModel = DARWIN_OP,
        config: WalkConfig = WalkConfig(),
        dt: float = 0.01,
        robot: placo.HumanoidRobot | None = None,
    ):
        """`robot`: a placo model of `desc` to plan on (reset here), instead of loading one; see
        `MotionManager.afresh` for why."""
        self.desc = desc
        self.config = config
        self.dt = dt
        self.robot = robot if robot is not None else load_placo_robot(desc)
        self._reset_model()  # before the tasks below read it: a reused model as a loaded one
        # Where each of JOINTS sits in placo's configuration vector: one fancy index per tick
        # instead of 20 get_joint calls.
        self._q_index = np.array([self.robot.get_joint_offset(j) for j in JOINTS])
        self.params = self._parameters()
        self.solver = placo.KinematicsSolver(self.robot)
        self.solver.enable_velocity_limits(True)
        self.solver.dt = dt
        self.tasks = placo.WalkTasks()
        self.tasks.initialize_tasks(self.solver, self.robot)
        self.joints_task = self.solver.add_joints_task()
        self._upper = dict(config.arm_pose)
        self._upper.update({"head_yaw": 0.0, "head_pitch": 0.0})
        self.joints_task.set_joints(self._upper)
        self.joints_task.configure("upper_body", "soft", 1.0)
        self.planner = placo.FootstepsPlannerRepetitive(self.params)
        self.pattern = placo.WalkPatternGenerator(self.robot, self.params)
        self.phase = WalkPhase.STANDING
        self.t = 0.0
        self.trajectory = None
        self._last_replan = -1e9
        self.command = (0.0, 0.0, 0.0)  # ramped, what the planner is executing
        self.last_clip = Clip((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        self.replans = 0
        self.reset_pose()

    def _parameters(self) -> placo.HumanoidParameters:
        c, d = self.config, self.desc
        p = placo.HumanoidParameters()
        p.single_support_duration = c.single_support_duration
        p.single_support_timesteps = c.single_support_timesteps
        p.double_support_ratio = c.double_support_ratio
        p.startend_double_support_ratio = c.startend_double_support_ratio
        p.planned_timesteps = c.planned_timesteps
        p.walk_com_height = c.com_height
        p.walk_foot_height = c.foot_height
        p.walk_trunk_pitch = c.trunk_pitch
        p.walk_foot_rise_ratio = c.foot_rise_ratio
        p.foot_length = d.foot_length
        p.foot_width = d.foot_width
        p.feet_spacing = d.stand_feet_spacing
        p.zmp_margin = c.zmp_margin
        p.foot_zmp_target_x = 0.0
        p.foot_zmp_target_y = 0.0
        L = c.limits
        T = c.step_period
        p.walk_max_dx_forward = L.max_vx_forward * T
        p.walk_max_dx_backward = L.max_vx_backward * T
        p.walk_max_dy = L.max_vy * T * max(1.0, c.lateral_gain)
        p.walk_max_dtheta = L.max_wz * T * max(1.0, c.turn_gain)
        if d.stand_feet_spacing - d.foot_width <= 0.02:
            raise ValueError("feet_spacing - foot_width must exceed 0.02 m or placo shrinks every step")
        return p

    # ---- the stand pose ------------------------------------------------------------------------

    def _reset_model(self) -> None:
        reset_placo_robot(self.robot)
        for name, value in self.desc.standing_pose().items():
            self.robot.set_joint(name, value)
        self.robot.update_kinematics()

    def reset_pose(self) -> None:
        """Puts the kinematic model in the walk's stand pose (feet at the origin), forgets any plan."""
        self._reset_model()
        self.tasks.reach_initial_pose(
            np.eye(4), self.params.feet_spacing, self.config.com_height, self.config.trunk_pitch
        )
        self.phase = WalkPhase.STANDING
        self.trajectory = None
        self.command = (0.0, 0.0, 0.0)
        self._planned_command = self.command
        self._odom_ref = self._trunk_pose()

    def stand_targets(self) -> np.ndarray:
        return self.targets()

    def targets(self) -> np.ndarray:
        return self.robot.state.q[self._q_index]

    def set_head(self, yaw: float, pitch: float) -> None:
        self.robot.set_joint("head_yaw", yaw)
        self.robot.set_joint("head_pitch", pitch)
        if self._upper["head_yaw"] != yaw or self._upper["head_pitch"] != pitch:
            self._upper["head_yaw"] = yaw  # the joints task's target changes only with the gaze
            self._upper["head_pitch"] = pitch
            self.joints_task.set_joints(self._upper)

    # ---- ticking --------------------------------------------------------------------------------

    def step(self, vector) -> np.ndarray:
        """Advances one control tick with gait vector `vector`; returns 20 joint targets (rad).

        Raises InvalidGaitVector for NaN/inf; the clip applied is in `last_clip`.
        """
        self.last_clip = clip(vector, self.config.limits)
        self._ramp(self.last_clip.command)
        self.t += self.dt
        want_move = not self.last_clip.is_zero
        if self.phase is WalkPhase.STANDING:
            if want_move:
                self._start()
            else:
                self.command = (0.0, 0.0, 0.0)
                return self.targets()
        self._maybe_replan(want_move)
        traj = self.trajectory
        assert traj is not None  # walking: _start or _maybe_replan planned one
        self.tasks.update_tasks_from_trajectory(traj, self.t)
        self.robot.update_kinematics()
        self.solver.solve(True)
        if not traj.support_is_both(self.t):
            self.robot.update_support_side(str(traj.support_side(self.t)))
            self.robot.ensure_on_floor()
        if self.t >= traj.t_end:
            self.phase = WalkPhase.STANDING
            self.trajectory = None
            self.command = (0.0, 0.0, 0.0)
        return self.targets()

    def _ramp(self, target: tuple[float, float, float]) -> None:
        c = self.config
        lim = (c.accel_v * self.dt, c.accel_v * self.dt, c.accel_wz * self.dt)
        vx, vy, wz = (cur + min(max(tgt - cur, -m), m) for cur, tgt, m in zip(self.command, target, lim))
        self.command = (vx, vy, wz)

    def _configure_planner(self, steps: int) -> None:
        T = self.config.step_period
        vx, vy, wz = self.command
        self._planned_command = self.command
        c = self.config
        self.planner.configure(vx * T, vy * T * c.lateral_gain, wz * T * c.turn_gain, steps)

    def _start(self) -> None:
        self._configure_planner(self.config.plan_steps)
        T_left = placo.flatten_on_floor(self.robot.get_T_world_left())
        T_right = placo.flatten_on_floor(self.robot.get_T_world_right())
        footsteps = self.planner.plan(placo.HumanoidRobot_Side.left, T_left, T_right)
        supports = placo.FootstepsPlanner.make_supports(footsteps, self.t, True, self.params.has_double_support(), True)
        self.trajectory = self.pattern.plan(supports, self.robot.com_world(), self.t)
        self._last_replan = self.t
        self.phase = WalkPhase.WALKING
        self.replans += 1

    def _maybe_replan(self, want_move: bool) -> None:
        if self.phase is WalkPhase.STOPPING and not want_move:
            return  # the stop is planned; let it finish
        since = self.t - self._last_replan
        if since < self.config.replan_period:
            return
        changed = any(abs(a - b) > self.config.replan_tolerance for a, b in zip(self.command, self._planned_command))
        stop_now = not want_move and self.phase is WalkPhase.WALKING
        if not (changed or stop_now or since >= self.config.refresh_period):
            return
        if not self.pattern.can_replan_supports(self.trajectory, self.t):
            return
        only_changed = not stop_now and since < self.config.refresh_period and self.phase is WalkPhase.WALKING
        planned = self._planned_command
        if want_move:
            self._configure_planner(self.config.plan_steps)
            self.phase = WalkPhase.WALKING
        else:
            self.command = (0.0, 0.0, 0.0)
            self._configure_planner(self.config.stop_steps)
            self.phase = WalkPhase.STOPPING
        supports = self.pattern.replan_supports(self.planner, self.trajectory, self.t, self._last_replan)
        if only_changed and want_move and self._same_footsteps(supports):
            self._planned_command = planned  # still what the trajectory executes
            return
        self.trajectory = self.pattern.replan(supports, self.trajectory, self.t)
        self._last_replan = self.t
        self.replans += 1

    def _same_footsteps(self, supports) -> bool:
        """Whether the next supports of a new footstep plan match the trajectory's, within the
        footstep tolerances (then replanning the CoM would change nothing the robot can do)."""
        c = self.config
        if len(supports) <= c.footstep_lookahead:
            return False
        assert self.trajectory is not None  # only asked while a trajectory runs
        for n in range(c.footstep_lookahead, 0, -1):  # the farthest footsteps move most: they decide first
            new, old = supports[n], self.trajectory.get_next_support(self.t, n)
            # placo's Footsteps are indexed, not iterated: its iterator costs ~5 us a support
            new_steps, old_steps = new.footsteps, old.footsteps
            count = len(new_steps)
            if new.is_both() != old.is_both() or count != len(old_steps) or old.end:
                return False
            for k in range(count):
                fa, fb = new_steps[k], old_steps[k]
                a, b = fa.frame, fb.frame
                if str(fa.side) != str(fb.side):
                    return False
                if math.hypot(a[0, 3] - b[0, 3], a[1, 3] - b[1, 3]) > c.footstep_tolerance_xy:
                    return False
                if abs(math.remainder(_yaw(a) - _yaw(b), 2 * math.pi)) > c.footstep_tolerance_yaw:
                    return False
        return True

    # ---- odometry -------------------------------------------------------------------------------

    def _trunk_pose(self) -> tuple[float, float, float]:
        T = self.robot.get_T_world_trunk()
        return float(T[0, 3]), float(T[1, 3]), _yaw(T)

    def read_odometry(self) -> tuple[float, float, float]:
        """(dx, dy, dyaw) of the trunk since the last read, in the robot frame of the last read.

        This is what the walk *planned* (and the servos were asked to do), not a measurement: slip
        and pushes are not in it.
        """
        x0, y0, a0 = self._odom_ref
        x1, y1, a1 = self._trunk_pose()
        self._odom_ref = (x1, y1, a1)
        c, s = math.cos(a0), math.sin(a0)
        dx, dy = x1 - x0, y1 - y0
        dyaw = math.atan2(math.sin(a1 - a0), math.cos(a1 - a0))
        fwd = (c * dx + s * dy) * (self.config.odometry_forward_scale if c * dx + s * dy > 0 else 1.0)
        return fwd, -s * dx + c * dy, dyaw

    @property
    def is_walking(self) -> bool:
        return self.phase is not WalkPhase.STANDING
