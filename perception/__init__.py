"""Robot vision and world modelling: head camera, detectors, projection, filters.

Layering: imports robot_models, numpy, cv2, mujoco (rendering, sensor reads) and pinocchio; never
matches/, behaviors/ or gait/. Field dimensions come in as FieldLandmarks.
"""

from .ball_detector import BallDetection, BallDetector, BallDetectorConfig
from .camera import CameraConfig, CameraIntrinsics, HeadCamera
from .field_model import FieldLandmarks
from .goal_detector import GoalDetection, GoalDetector, GoalDetectorConfig, PostDetection
from .kinematics import CameraPose, HeadKinematics
from .localization import LocalizationConfig, ParticleFilter, PoseEstimate
from .obstacles import ObstacleDetection, ObstacleDetector, ObstacleDetectorConfig
from .pipeline import FrameConfig, FrameObservation, FramePerception
from .robot_perception import RobotPerception
from .world_model import (
    MODES,
    BallEstimate,
    GoalObservation,
    NoisyOracleConfig,
    Obstacle,
    Odometry,
    OracleTruth,
    WorldModel,
    WorldModelConfig,
    WorldSnapshot,
)

__all__ = [
    "BallDetection",
    "BallDetector",
    "BallDetectorConfig",
    "CameraConfig",
    "CameraIntrinsics",
    "HeadCamera",
    "FieldLandmarks",
    "GoalDetection",
    "GoalDetector",
    "GoalDetectorConfig",
    "PostDetection",
    "CameraPose",
    "HeadKinematics",
    "LocalizationConfig",
    "ParticleFilter",
    "PoseEstimate",
    "ObstacleDetection",
    "ObstacleDetector",
    "ObstacleDetectorConfig",
    "FrameConfig",
    "FrameObservation",
    "FramePerception",
    "RobotPerception",
    "MODES",
    "BallEstimate",
    "GoalObservation",
    "NoisyOracleConfig",
    "Obstacle",
    "Odometry",
    "OracleTruth",
    "WorldModel",
    "WorldModelConfig",
    "WorldSnapshot",
]
