"""One robot's whole perception, as the match runner calls it once per control tick.

    perception = RobotPerception(model, "home_1", landmarks, initial_pose=(x, y, yaw))
    snapshot = perception.step(data, sim_time, odometry)          # mode 'camera'
    snapshot = perception.step(data, sim_time, odometry, oracle=truth)  # modes 'oracle'/'noisy-oracle'

The camera fires at its own rate; between frames the world model only predicts. What is read from
`data` is the robot's sensors (encoders, IMU) and the rendered image, never body poses.
"""

from __future__ import annotations

import contextlib
import math

import mujoco
import numpy as np

from robot_models import DARWIN_OP, RobotDescription
from robot_models.proprioception import Proprioception, SensorReader

from .camera import CameraConfig, HeadCamera
from .camera_rig import CameraRig
from .field_model import FieldLandmarks
from .kinematics import HeadKinematics
from .pipeline import FrameConfig, FrameObservation, FramePerception
from .world_model import Odometry, OracleTruth, WorldModel, WorldModelConfig, WorldSnapshot


_NULL = contextlib.nullcontext()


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
        description: RobotDescription = DARWIN_OP,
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
        self.fall = FallGuard()
        #: Turn from the IMU's yaw change (a gyro) instead of the gait's planned turn: the plan
        #: misses pushes, contacts and falls (a 3v3 match: 30 deg unseen in a centre-circle shove).
        self.gyro_heading = True
        self._imu_yaw: float | None = None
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
            odometry = self._with_imu_turn(imu, odometry or Odometry())
        self.world.predict(sim_time, odometry)
        if self.camera.due(sim_time):
            if self.mode == "camera":
                if proprio is None:
                    proprio = self.sensors.read(data)
                state = self.fall.update(proprio.imu_quat)
                if state == "up again":  # the IMU already turned the cloud if gyro_heading
                    self.world.localization.after_fall(0.0 if self.gyro_heading else self.fall.yaw_change)
                if state != "upright" or self.fall.tilt > self.fall.unsteady:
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
        self._imu_yaw = None
        self.fall = FallGuard()

    def _with_imu_turn(self, imu_quat, odometry: Odometry) -> Odometry:
        """The odometry with its dtheta replaced by the IMU's yaw change since the last tick."""
        _, yaw = FallGuard.tilt_and_yaw(imu_quat)
        previous, self._imu_yaw = self._imu_yaw, yaw
        if previous is None:
            return odometry
        return Odometry(odometry.dx, odometry.dy, math.remainder(yaw - previous, 2 * math.pi))

    def close(self) -> None:
        self.camera.close()


class FallGuard:
    """Tells from the IMU when the robot lies down and when it is up again.

    Tilt above `down_deg` is a fall; below `up_deg` for `settle_frames` camera frames it is up
    again, and `yaw_change` is the IMU's yaw then minus its yaw before the fall (only the change
    is used: a gyro gives it over a few seconds, the absolute yaw of an IMU drifts).
    """

    def __init__(
        self, down_deg: float = 45.0, up_deg: float = 20.0, settle_frames: int = 8, unsteady_deg: float = 15.0
    ):
        self.down = math.radians(down_deg)
        self.unsteady = math.radians(unsteady_deg)  # walking tilts < 5 deg; beyond this it is falling
        self.tilt = 0.0
        self.up = math.radians(up_deg)
        self.settle_frames = settle_frames
        self.fallen = False
        self._settled = 0
        self._yaw_upright = 0.0
        self.yaw_change = 0.0

    @staticmethod
    def tilt_and_yaw(q) -> tuple[float, float]:
        w, x, y, z = (float(v) for v in q)
        n = math.sqrt(w * w + x * x + y * y + z * z)
        w, x, y, z = w / n, x / n, y / n, z / n
        up_z = 1.0 - 2.0 * (x * x + y * y)  # the body z axis's vertical component
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        return math.acos(max(-1.0, min(1.0, up_z))), yaw

    def update(self, q) -> str:
        """'upright', 'down' (fallen or getting up) or 'up again' (once, when it stood up)."""
        tilt, yaw = self.tilt_and_yaw(q)
        self.tilt = tilt
        if not self.fallen:
            if tilt > self.down:
                self.fallen, self._settled = True, 0
                return "down"
            self._yaw_upright = yaw
            return "upright"
        self._settled = self._settled + 1 if tilt < self.up else 0
        if self._settled < self.settle_frames:
            return "down"
        self.fallen = False
        self.yaw_change = math.remainder(yaw - self._yaw_upright, 2 * math.pi)
        self._yaw_upright = yaw
        return "up again"
