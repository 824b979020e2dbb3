"""One robot's whole perception, as the match runner calls it once per control tick.

    perception = RobotPerception(model, "home_1", landmarks, initial_pose=(x, y, yaw))
    snapshot = perception.step(data, sim_time, odometry)          # mode 'camera'
    snapshot = perception.step(data, sim_time, odometry, oracle=truth)  # modes 'oracle'/'noisy-oracle'

The camera fires at its own rate; between frames the world model only predicts. What is read from
`data` is the robot's sensors (encoders, IMU) and the rendered image, never body poses.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
import math

import mujoco
import numpy as np

from robot_models import DARWIN_OP
from robot_models.robot_model import RobotModel
from robot_models.fall import FallDetector, FallStatus
from robot_models.proprioception import Proprioception, SensorReader, imu_yaw

from .camera import CameraConfig, HeadCamera
from .camera_rig import CameraRig
from .field_model import FieldLandmarks
from .kinematics import HeadKinematics
from .pipeline import FrameConfig, FrameObservation, FramePerception
from .world_model import Odometry, OracleTruth, WorldModel, WorldModelConfig, WorldSnapshot


_NULL = contextlib.nullcontext()
#: Past this trunk tilt the camera pose is too uncertain to project a frame (walking tilts < 5 deg;
#: a fall is the robot's fall detector's to call, robot_models/fall.py).
UNSTEADY_TILT = math.radians(15.0)
#: The robot was carried (a handler lifted and turned it, a kidnap) when, summed with a leak of
#: `CARRY_LEAK_S`, both the turn the IMU measured and the part of it the gait did not plan pass
#: `CARRY_TURN_RAD`, the same way. The IMU's turn alone is a walk's turn (0.8 rad/s planned:
#: 1.6 rad summed); the difference alone is also a planned turn the robot did not make (stuck
#: against a robot, wobbling: measured 0.77 rad/s planned, none made, in a camera match).
CARRY_TURN_RAD = 0.9
CARRY_LEAK_S = 2.0
#: s: a carry's search starts at once, but is undone if the robot falls within this time of the
#: turn. A robot that starts to fall turns too, before its fall detector calls the fall (a camera
#: match with the robots' own sensors: a dribbler tipping over against an opponent was "carried"
#: 0.6 s before it lay; its search settled 3.9 m off, in the wrong half, and it walked into its
#: Attacker). The fall's own widening (after_fall) is the one a fall needs.
CARRY_CONFIRM_S = 1.5
#: rad/s about the vertical: no fall turns the trunk this fast (a fall's twist is a few rad/s); a
#: turn faster than this within one tick is a hand's, and its carry is not undone by a fall after
#: it (the localization eval's kidnap: 90 deg in one step; the robot set down then fell 1 s
#: later, and the undo put it back 2 m off, where it stayed for the rest of the eval).
HAND_YAW_RATE = 20.0


class RobotPerception:
    def __init__(
        self,
        model: mujoco.MjModel,
        robot: str,
        landmarks: FieldLandmarks,
        initial_pose: tuple[float, float, float],
        *,
        camera: CameraConfig = CameraConfig(),
        frame: FrameConfig = FrameConfig(),
        world: WorldModelConfig = WorldModelConfig(),
        description: RobotModel = DARWIN_OP,
        rng: np.random.Generator | None = None,
        renderer: mujoco.Renderer | None = None,
        rig: CameraRig | None = None,
    ):
        self.robot = robot.rstrip("/")
        self.camera = HeadCamera(model, self.robot, camera, renderer=renderer, rig=rig)
        self.sensors = SensorReader(model, self.robot)
        self.kinematics = HeadKinematics(description)
        self.frames = FramePerception(self.camera.intrinsics, frame.for_pitch(landmarks.pitch, landmarks.ball))
        self.world = WorldModel(landmarks, initial_pose, world, rng=rng, intrinsics=self.camera.intrinsics)
        self.last_frame: FrameObservation | None = None
        self.last_image: np.ndarray | None = None
        self.fall = FallDetector()
        self._yaw_upright = 0.0  # the IMU's yaw the last time the robot stood
        #: Turn from the IMU's yaw change (a gyro) instead of the gait's planned turn: the plan
        #: misses pushes, contacts and falls (a 3v3 match: 30 deg unseen in a centre-circle shove).
        self.gyro_heading = True
        self._imu_yaw: float | None = None
        self._imu_turn = 0.0  # rad, leaking: see CARRY_TURN_RAD
        self._unexplained_turn = 0.0
        self.carries = 0  # times the robot was found carried
        self._carry_felt_at: float | None = None  # the turn of a carry that a fall may still undo
        self._yaw_at_carry = 0.0  # the IMU's yaw that the cloud kept for that undo has
        #: Optional stage timer (anything with `stage(name)` -> context manager, e.g.
        #: matches.play.profiler.StageTimer): times 'perception.render' and 'perception.detect'.
        self.timer = None

    def _stage(self, name: str):
        return self.timer.stage(name) if self.timer is not None else _NULL

    @property
    def mode(self) -> str:
        return self.world.mode

    def prefetch(self, data: mujoco.MjData, sim_time: float) -> bool:
        """If the camera fires at `sim_time`, starts rendering its frame now (with a CameraRig, on
        the rig's thread), so that `step` at the same time finds it ready; returns whether it did.
        The result of `step` is the same either way."""
        if self.mode == "camera" and self.camera.rig is not None and self.camera.would_fire(sim_time):
            self.camera.prefetch(data)
            return True
        return False

    def step(
        self,
        data: mujoco.MjData,
        sim_time: float,
        odometry: Odometry | None = None,
        oracle: OracleTruth | None = None,
        proprio: Proprioception | None = None,
    ) -> WorldSnapshot:
        """`proprio`: this tick's sensor reading if the caller has already taken it from `data`
        (the match agent reads it for the gait every tick); None: read here."""
        if self.mode == "camera" and self.gyro_heading:
            imu = proprio.imu_quat if proprio is not None else self.sensors.read_imu(data)
            gait = odometry or Odometry()
            odometry = self._with_imu_turn(imu, gait)
            self._watch_for_a_carry(sim_time, odometry.dtheta, gait.dtheta)
        self.world.predict(sim_time, odometry)
        if self.camera.due(sim_time):
            if self.mode == "camera":
                if proprio is None:
                    proprio = self.sensors.read(data)
                was_down = self.fall.status is not FallStatus.UPRIGHT
                down = self.fall.update(proprio) is not FallStatus.UPRIGHT
                yaw = imu_yaw(proprio.imu_quat)
                if was_down and not down:  # up again; the IMU already turned the cloud if gyro_heading
                    yaw_change = math.remainder(yaw - self._yaw_upright, 2 * math.pi)
                    self.world.localization.after_fall(0.0 if self.gyro_heading else yaw_change)
                if not down:
                    self._yaw_upright = yaw
                if down or proprio.tilt() > UNSTEADY_TILT:
                    # Falling or down: the camera pose is too uncertain to project anything.
                    return self.world.snapshot()
                pose = self.kinematics.camera_pose(proprio)
                with self._stage("perception.render"):
                    self.last_image = self.camera.render(data)
                with self._stage("perception.detect"):
                    self.last_frame = self.frames.process(self.last_image, pose, sim_time)
                self.world.observe(self.last_frame, self.camera.period)
            else:
                if oracle is None:
                    raise ValueError(f"mode {self.mode!r} needs the simulator truth (oracle=OracleTruth(...))")
                self.world.observe_oracle(oracle)
        return self.world.snapshot()

    def relocalize(self, pose: tuple[float, float, float]) -> None:
        """The robot was placed at `pose` (field frame) by hand: the world model restarts there,
        and the IMU's yaw jump from being turned over is not taken as a turn of the robot."""
        self.world.relocalize(pose)
        self._placed_by_hand()

    def relocalize_among(self, poses: Sequence[tuple[float, float, float]]) -> None:
        """The robot was placed at one of `poses` (field frame), not told which (WorldModel's)."""
        self.world.relocalize_among(poses)
        self._placed_by_hand()

    def _placed_by_hand(self) -> None:
        self._imu_yaw = None
        self._imu_turn = self._unexplained_turn = 0.0
        self._carry_felt_at = None
        self._yaw_at_carry = 0.0
        self.fall = FallDetector()
        self._yaw_upright = 0.0

    def _watch_for_a_carry(self, sim_time: float, imu_turn: float, gait_turn: float) -> None:
        """Sums the IMU's turn and the part of it the gait did not plan (leaking); when both pass
        CARRY_TURN_RAD the same way while the robot is upright (a fall turns it too, and has its
        own widening), the filter searches around its old estimate; a fall within
        ``CARRY_CONFIRM_S`` undoes that. A real robot also feels being lifted; this one only feels
        the turn."""
        dt = max(0.0, sim_time - self.world.time)  # since the last tick (predict has not run yet)
        if self.fall.status is not FallStatus.UPRIGHT:
            self._imu_turn = self._unexplained_turn = 0.0
            if self._carry_felt_at is not None:  # it was falling, not carried
                self._carry_felt_at = None
                self.carries -= 1
                # Back to the cloud from before the search, turned as the IMU turned since (this
                # tick's turn is still to come, in predict): a kidnap's turn, or the fall's, is real.
                turned = 0.0 if self._imu_yaw is None else self._imu_yaw - imu_turn - self._yaw_at_carry
                self.world.localization.not_carried(math.remainder(turned, 2 * math.pi))
            return
        if self._carry_felt_at is not None and sim_time - self._carry_felt_at >= CARRY_CONFIRM_S:
            self._carry_felt_at = None
            self.world.localization.carry_confirmed()
        leak = math.exp(-dt / CARRY_LEAK_S)
        self._imu_turn = self._imu_turn * leak + imu_turn
        self._unexplained_turn = self._unexplained_turn * leak + (imu_turn - gait_turn)
        turned, unplanned = self._imu_turn, self._unexplained_turn
        if min(abs(turned), abs(unplanned)) > CARRY_TURN_RAD and turned * unplanned > 0:
            self._imu_turn = self._unexplained_turn = 0.0
            if self._carry_felt_at is None:  # (a second turn while one may be undone is the same carry)
                self._carry_felt_at = sim_time
                self._yaw_at_carry = (self._imu_yaw or 0.0) - imu_turn  # the heading the kept cloud has
                self.carries += 1
                self.world.localization.carried()
                if dt > 0 and abs(imu_turn) > HAND_YAW_RATE * dt:
                    self._carry_felt_at = None
                    self.world.localization.carry_confirmed()

    def _with_imu_turn(self, imu_quat, odometry: Odometry) -> Odometry:
        """The odometry with its dtheta replaced by the IMU's yaw change since the last tick."""
        yaw = imu_yaw(imu_quat)
        previous, self._imu_yaw = self._imu_yaw, yaw
        if previous is None:
            return odometry
        return Odometry(odometry.dx, odometry.dy, math.remainder(yaw - previous, 2 * math.pi))

    def localization_events(self) -> dict[str, int]:
        """How often the robot's own pose was in doubt, for result.json: found carried, lost (the
        lost rule's searches), turned by the team's balls (the mirror check), odometry dropped."""
        pf = self.world.localization
        return {
            "carried": self.carries,
            "lost": pf.times_lost,
            "mirror_flips": self.world.mirror_check.flips,
            "odometry_jumps": pf.odometry_jumps,
        }

    def close(self) -> None:
        self.camera.close()
