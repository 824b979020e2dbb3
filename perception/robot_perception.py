"""One robot's whole perception, as the match runner calls it once per control tick.

    perception = RobotPerception(model, "home_1", landmarks, initial_pose=(x, y, yaw))
    snapshot = perception.step(data, sim_time, odometry)          # mode 'camera'
    snapshot = perception.step(data, sim_time, odometry, oracle=truth)  # modes 'oracle'/'noisy-oracle'

The camera fires at its own rate; between frames the world model only predicts. What is read from
`data` is the robot's sensors (encoders, IMU) and the rendered image, never body poses.
"""

from __future__ import annotations

import mujoco
import numpy as np

from robot_models import DARWIN_OP, RobotDescription

from .camera import CameraConfig, HeadCamera
from .field_model import FieldLandmarks
from .kinematics import HeadKinematics
from .pipeline import FrameConfig, FrameObservation, FramePerception
from .sensors import SensorReader
from .world_model import Odometry, OracleTruth, WorldModel, WorldModelConfig, WorldSnapshot


class RobotPerception:
    def __init__(self, model: mujoco.MjModel, robot: str, landmarks: FieldLandmarks,
                 initial_pose: tuple[float, float, float], *, camera: CameraConfig = CameraConfig(),
                 frame: FrameConfig = FrameConfig(), world: WorldModelConfig = WorldModelConfig(),
                 description: RobotDescription = DARWIN_OP, rng: np.random.Generator | None = None,
                 renderer: mujoco.Renderer | None = None):
        self.robot = robot.rstrip("/")
        self.camera = HeadCamera(model, self.robot, camera, renderer=renderer)
        self.sensors = SensorReader(model, self.robot)
        self.kinematics = HeadKinematics(description)
        self.frames = FramePerception(self.camera.intrinsics, frame)
        self.world = WorldModel(landmarks, initial_pose, world, rng=rng, intrinsics=self.camera.intrinsics)
        self.last_frame: FrameObservation | None = None
        self.last_image: np.ndarray | None = None

    @property
    def mode(self) -> str:
        return self.world.mode

    def step(self, data: mujoco.MjData, sim_time: float, odometry: Odometry | None = None,
             oracle: OracleTruth | None = None) -> WorldSnapshot:
        self.world.predict(sim_time, odometry)
        if self.camera.due(sim_time):
            if self.mode == "camera":
                pose = self.kinematics.camera_pose(self.sensors.read(data))
                self.last_image = self.camera.render(data)
                self.last_frame = self.frames.process(self.last_image, pose, sim_time)
                self.world.observe(self.last_frame, self.camera.period)
            else:
                if oracle is None:
                    raise ValueError(f"mode {self.mode!r} needs the simulator truth (oracle=OracleTruth(...))")
                self.world.observe_oracle(oracle)
        return self.world.snapshot()

    def close(self) -> None:
        self.camera.close()
