"""Per-robot motion arbitration: stand, walk, kick, get up; exactly one at a time.

Rules (why):
- A fall interrupts everything: whatever runs is dropped the tick the IMU says *falling*; the
  get-up starts only once the robot lies still (FallDetector), from the side it lies on.
- A kick starts only from a stable stand: a kick's balance shift assumes both feet flat and the
  trunk quiet, so a kick asked while walking, fallen, getting up or wobbling is refused with the
  reason (in `state.refusal`), and the behavior asks again once it has stopped.
- The head follows the head target in every mode except on the ground, so the walk never fights
  the behaviors' gaze.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field, replace

import numpy as np
import placo

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel
from robot_models.fall import FallConfig, FallDetector, FallStatus

from .getup import GetupTuning, make_getup
from .kicks import KICK_TYPES, KickMotion, KickSolver, KickTuning, KickType
from .limits import validate
from .motion import Motion, MoveTo
from .proprioception import JOINTS, Proprioception
from .stabilizer import Stabilizer, StabilizerConfig
from .walk import WalkConfig, WalkEngine

_HEAD = (JOINTS.index("head_yaw"), JOINTS.index("head_pitch"))
#: No walk moves the trunk 5 cm in one 10 ms tick (5 m/s); a planned step that does is an artefact.
MAX_ODOMETRY_STEP_M = 0.05


class MotionMode(enum.Enum):
    STANDING = "standing"
    WALKING = "walking"
    KICKING = "kicking"
    GETTING_UP = "getting_up"
    FALLEN = "fallen"


@dataclass
class MotionState:
    """What the manager is doing, for logs and behaviors. Read it; do not write it."""

    mode: MotionMode = MotionMode.STANDING
    kick: str | None = None  # the kick running, if any
    last_kick_done: str | None = None  # set the tick a kick finishes
    refusal: str | None = None  # why the last kick request was refused (None if accepted)
    stable: bool = False  # standing still long enough to kick
    fall_side: str = ""
    falls: int = 0
    getups: int = 0
    gait_requested: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gait_command: tuple[float, float, float] = (0.0, 0.0, 0.0)  # after clipping
    gait_clipped: bool = False
    odometry: tuple[float, float, float] = (0.0, 0.0, 0.0)  # accumulated since last read_odometry
    odometry_discarded: int = 0  # implausible steps dropped (see MAX_ODOMETRY_STEP_M)
    time: float = 0.0

    def as_dict(self) -> dict:
        return {
            "mode": self.mode.value,
            "kick": self.kick,
            "last_kick_done": self.last_kick_done,
            "refusal": self.refusal,
            "stable": self.stable,
            "fall_side": self.fall_side,
            "falls": self.falls,
            "getups": self.getups,
            "gait_requested": list(self.gait_requested),
            "gait_command": list(self.gait_command),
            "gait_clipped": self.gait_clipped,
            "odometry": list(self.odometry),
            "odometry_discarded": self.odometry_discarded,
            "time": self.time,
        }


@dataclass(frozen=True)
class ManagerConfig:
    walk: WalkConfig = field(default_factory=WalkConfig)
    #: The robot's kicks against the built-in scripts (gait/kicks.py; gait/derived.py fills it).
    kick: KickTuning = field(default_factory=KickTuning)
    #: The robot's get-ups against the built-in scripts (gait/getup.py), from the front and back.
    getup_front: GetupTuning = field(default_factory=GetupTuning)
    getup_back: GetupTuning = field(default_factory=GetupTuning)
    fall: FallConfig = field(default_factory=FallConfig)
    stabilizer: StabilizerConfig = field(default_factory=StabilizerConfig)
    stable_gyro: float = 0.25  # rad/s
    stable_tilt: float = math.radians(8.0)
    stable_time: float = 0.3  # s
    #: After a get-up that did not stand the robot up, it lies still this long per failed try
    #: (plus up to `getup_retry_jitter`, from the clock) before it tries again: a get-up fails
    #: mostly against a robot lying or rising beside it, and two robots retrying in step fail
    #: again together.
    getup_retry_pause: float = 1.0  # s
    getup_retry_jitter: float = 1.0  # s
    dt: float = 0.01

    def getup(self, side: str) -> GetupTuning:
        """The get-up tuning for lying on `side` ('back', else the front's)."""
        return self.getup_back if side == "back" else self.getup_front

    def with_getup(self, side: str, tuning: GetupTuning) -> ManagerConfig:
        return replace(self, getup_back=tuning) if side == "back" else replace(self, getup_front=tuning)


class MotionManager:
    """Call `tick` once per control period; it returns the 20 joint targets to send."""

    def __init__(
        self,
        desc: RobotModel = DARWIN_OP,
        config: ManagerConfig = ManagerConfig(),
        placo_robots: tuple[placo.HumanoidRobot, placo.HumanoidRobot] | None = None,
    ):
        """`placo_robots`: the walk's and the kicks' placo models to reuse (`afresh`), else loaded."""
        self.desc = desc
        self.config = config
        self.dt = config.dt
        walk_robot, kick_robot = placo_robots if placo_robots is not None else (None, None)
        self.walk = WalkEngine(desc, config.walk, dt=config.dt, robot=walk_robot)
        self.kick_solver = KickSolver(desc, config.walk, dt=config.dt, robot=kick_robot)
        self.fall = FallDetector(config.fall)
        self.stabilizer = Stabilizer(config.stabilizer)
        self.state = MotionState()
        self.head_limits = (desc.joint_limits()["head_yaw"], desc.joint_limits()["head_pitch"])
        self._kicks: dict[str, KickType] | None = None
        self._motion: Motion | None = None
        self._stand = self.walk.stand_targets()
        self._stable_since: float | None = None
        self._failed_getups = 0
        self._retry_at = -math.inf
        self._last_targets: np.ndarray | None = None
        self._started = False

    # ---- public API -------------------------------------------------------------------------------

    def afresh(self) -> MotionManager:
        """A new manager for this robot, as if just built, planning on this one's placo models.

        Every placo model loaded keeps about 0.9 MB of native memory that is never freed, even
        once the model is dropped; a match that rebuilt its managers at each placement (half
        time, penalties) grew by 1.8 MB a robot each time. The walk and the kick solver put a
        reused model back in its loaded state (`gait.model.reset_placo_robot`), and the robot
        moves bitwise as with a new manager (tests/gait/test_manager_afresh.py; a 2 x 40 s match
        gives the same result.json). Use this one no longer.
        """
        return MotionManager(self.desc, self.config, placo_robots=(self.walk.robot, self.kick_solver.robot))

    @property
    def mode(self) -> MotionMode:
        return self.state.mode

    @property
    def kicks(self) -> dict[str, KickType]:
        """This robot's kick types by name: the registry with the config's tuning, or with none
        the registry itself (live: a kick registered later, gait.kicks.register_kick, is known)."""
        if self._kicks is None:
            self._kicks = self.config.kick.kick_set(KICK_TYPES)
        return self._kicks

    def read_odometry(self) -> tuple[float, float, float]:
        """(dx, dy, dyaw) the robot's own motion planned since the last call, robot frame."""
        odo = self.state.odometry
        self.state.odometry = (0.0, 0.0, 0.0)
        return odo

    def request_kick(self, name: str) -> str | None:
        """Checks a kick request against the current state; returns the refusal reason or None."""
        if name not in self.kicks:
            return f"unknown kick {name!r}; known: {', '.join(sorted(self.kicks))}"
        m = self.state.mode
        if m is MotionMode.FALLEN or m is MotionMode.GETTING_UP:
            return f"robot is {m.value}: kicks wait until it stands"
        if m is MotionMode.KICKING:
            return f"already kicking ({self.state.kick})"
        if m is MotionMode.WALKING:
            return "robot is walking: send a zero gait vector and kick once it stands still"
        if not self.state.stable:
            return "not yet stable: standing still for a moment first"
        return None

    def tick(
        self, p: Proprioception, gait=(0.0, 0.0, 0.0), kick: str | None = None, head: tuple[float, float] = (0.0, 0.0)
    ) -> np.ndarray:
        """One control tick. Raises InvalidGaitVector (a ValueError) for a NaN/inf gait vector."""
        gait = validate(gait)
        head = self._clip_head(head)
        st = self.state
        st.time = p.time
        st.last_kick_done = None
        st.gait_requested = gait
        if not self._started:
            self._begin(p)
        status = self.fall.update(p)
        if st.mode is not MotionMode.GETTING_UP and status is not FallStatus.UPRIGHT:
            if st.mode is not MotionMode.FALLEN:
                self._enter_fallen()
        if kick is not None:
            st.refusal = self.request_kick(kick)
        if st.mode is MotionMode.FALLEN:
            out = self._fallen(p, status)
        elif st.mode is MotionMode.GETTING_UP:
            out = self._getting_up(p)
        elif st.mode is MotionMode.KICKING:
            out = self._kicking(p)
        else:
            if kick is not None and st.refusal is None:
                out = self._start_kick(p, kick)
            else:
                out = self._walk_or_stand(p, gait, head)
        if st.mode in (MotionMode.STANDING, MotionMode.WALKING, MotionMode.KICKING):
            out = out.copy()
            out[_HEAD[0]], out[_HEAD[1]] = head
        self._update_stable(p)
        self._last_targets = out
        return out

    # ---- modes ----------------------------------------------------------------------------------

    def _begin(self, p: Proprioception) -> None:
        self._started = True
        self._motion = MoveTo(self._stand, 0.5, "to_stand")
        self._motion.start(p)

    def _enter_fallen(self) -> None:
        self.state.mode = MotionMode.FALLEN
        self.state.kick = None
        self._motion = None
        self.walk.reset_pose()
        self.stabilizer.reset()

    def _fallen(self, p: Proprioception, status: FallStatus) -> np.ndarray:
        st = self.state
        st.fall_side = self.fall.side
        st.falls = self.fall.falls
        if status is FallStatus.FALLEN and p.time < self._retry_at:
            return make_getup("brace", self.desc).brace_pose(p)  # lie still: let the way clear first
        if status is FallStatus.FALLEN:
            side = self.fall.side
            self._motion = make_getup(side, self.desc, self._stand, self.config.getup(side), self._failed_getups)
            self._motion.start(p)
            st.mode = MotionMode.GETTING_UP
            return self._motion.step(p, self.dt)
        if status is FallStatus.UPRIGHT:  # caught itself
            self._to_standing(p)
            return self._running().step(p, self.dt)
        # Falling or rolling: hold a compact, arms-forward pose that protects the head.
        return make_getup("brace", self.desc).brace_pose(p)

    def _running(self) -> Motion:
        """The motion of a mode that runs one (getting up, kicking, moving to the stand pose)."""
        assert self._motion is not None, f"mode {self.state.mode.value} runs no motion"
        return self._motion

    def _getting_up(self, p: Proprioception) -> np.ndarray:
        motion = self._running()
        out = motion.step(p, self.dt)
        if motion.done:
            if p.tilt() < self.config.fall.upright_tilt:
                self.state.getups += 1
                self._failed_getups = 0
                self.fall.reset()
                self._to_standing(p)
            else:  # did not make it: lie still a while, then try again
                self._failed_getups += 1
                c = self.config
                self._retry_at = (
                    p.time + c.getup_retry_pause * self._failed_getups + c.getup_retry_jitter * ((p.time * 7.31) % 1.0)
                )
                self.fall.reset()
                self.fall.status = FallStatus.FALLING
                self.state.mode = MotionMode.FALLEN
                self._motion = None
        return out

    def _to_standing(self, p: Proprioception) -> None:
        self.walk.reset_pose()
        self.stabilizer.reset()
        self._stand = self.walk.stand_targets()
        self._motion = MoveTo(self._stand, 0.6, "to_stand")
        self._motion.start(p)
        self.state.mode = MotionMode.STANDING
        self._stable_since = None

    def _start_kick(self, p: Proprioception, name: str) -> np.ndarray:
        self._motion = KickMotion(self.kicks[name], self.kick_solver, self._stand)
        self._motion.start(p)
        self.state.mode = MotionMode.KICKING
        self.state.kick = name
        return self._motion.step(p, self.dt)

    def _kicking(self, p: Proprioception) -> np.ndarray:
        motion = self._running()
        out = motion.step(p, self.dt)
        if motion.done:
            self.state.last_kick_done = self.state.kick
            self.state.kick = None
            self.state.mode = MotionMode.STANDING
            self._motion = None
            self._stable_since = None
        return out

    def _walk_or_stand(self, p: Proprioception, gait, head) -> np.ndarray:
        st = self.state
        if self._motion is not None:  # moving into the stand pose: finish first
            out = self._motion.step(p, self.dt)
            if self._motion.done:
                self._motion = None
            st.mode = MotionMode.STANDING
            return out
        self.walk.set_head(*head)
        targets = self.walk.step(gait)
        clip = self.walk.last_clip
        st.gait_command = clip.command
        st.gait_clipped = clip.clipped
        dx, dy, da = self.walk.read_odometry()
        if math.hypot(dx, dy) > MAX_ODOMETRY_STEP_M:
            # The kinematic model re-settles on the first solve after a reset (a fall, a get-up):
            # that is not motion of the robot, so it is not reported.
            dx = dy = da = 0.0
            st.odometry_discarded += 1
        ox, oy, oa = st.odometry
        c, s = math.cos(oa), math.sin(oa)
        st.odometry = (ox + c * dx - s * dy, oy + s * dx + c * dy, oa + da)
        st.mode = MotionMode.WALKING if self.walk.is_walking else MotionMode.STANDING
        return self.stabilizer.apply(targets, p, self.walk)

    def _update_stable(self, p: Proprioception) -> None:
        c = self.config
        quiet = (
            self.state.mode is MotionMode.STANDING
            and self._motion is None
            and math.hypot(*p.imu_gyro) < c.stable_gyro
            and p.tilt() < c.stable_tilt
        )
        if not quiet:
            self._stable_since = None
            self.state.stable = False
            return
        if self._stable_since is None:
            self._stable_since = p.time
        self.state.stable = p.time - self._stable_since >= c.stable_time

    def _clip_head(self, head) -> tuple[float, float]:
        try:
            yaw, pitch = (float(v) for v in head)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"head target is (yaw, pitch) in rad, got {head!r}") from exc
        if not (math.isfinite(yaw) and math.isfinite(pitch)):
            raise ValueError(f"head target must be finite, got {head!r}")
        (ylo, yhi), (plo, phi) = self.head_limits
        return min(max(yaw, ylo), yhi), min(max(pitch, plo), phi)
