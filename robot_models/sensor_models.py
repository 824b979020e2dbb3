"""What a kid-size robot's own sensors report, from the simulator's ideal readings (issue 17).

MuJoCo's IMU and encoders are exact. A real DARwIn-OP class robot has a MEMS IMU of the
MPU-6000 family and MX-28 servos, and computes its orientation itself:
- gyro: white noise plus a bias that wanders (a random walk), so an integrated heading drifts;
- accelerometer: white noise plus a fixed bias;
- orientation: a complementary filter on the robot (Mahony's proportional form): the gyro is
  integrated, and the accelerometer's gravity direction pulls roll and pitch back. Yaw has
  nothing to pull it back: it drifts with the gyro's z bias; tilt does not drift;
- encoders: the MX-28's 4096 ticks per turn, read at the control rate, a few milliseconds late.

`OnRobotSensors.read(true)` turns one ideal `Proprioception` into the robot's. It is seeded: the
same generator gives the same noise. The figures (docs/robot.md, "Sensor noise") are the
MPU-6000/6050 class's: the noise densities from the datasheet, the gyro's bias after a start-up
calibration and its wander within the class's bias instability (a few to tens of deg/h).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from .proprioception import Proprioception, earth_up

G = 9.81
#: Appended to a run's seed for its sensors' generator: the noise draws apart from the others
#: (start jitter, ball offsets), so they stay as they were.
SENSOR_STREAM = 17

#: A change of the true orientation between two reads this much larger (rad) than the true rate
#: explains is a move by hand. A falling robot's rate changes within a tick by far less; a hand
#: move is a teleport of tenths of a radian and more.
HAND_TURN_RAD = 0.1


@dataclass(frozen=True)
class ImuNoise:
    """MPU-6000-class figures, in SI units."""

    #: Gyro rate noise density: 0.005 deg/s/sqrt(Hz) (MPU-6000 datasheet).
    gyro_noise_density: float = math.radians(0.005)
    #: Gyro bias left after the start-up calibration a robot does standing still (rad/s, per axis,
    #: drawn once): 0.01 deg/s = 36 deg/h, the "tens of deg/h" of this class's bias instability
    #: (the zero-rate offset is up to a few deg/s before calibration).
    gyro_bias_initial: float = math.radians(0.01)
    #: Gyro bias random walk (rad/s per sqrt(s)): the bias wanders by about 0.004 deg/s (14 deg/h)
    #: a minute, within the class's bias instability.
    gyro_bias_walk: float = math.radians(0.0005)
    #: Accelerometer noise density: 400 micro-g/sqrt(Hz) (MPU-6000 datasheet).
    accel_noise_density: float = 400e-6 * G
    #: Accelerometer bias left after a calibration on level ground (m/s^2, per axis, drawn once;
    #: the datasheet's zero-g offset is +-50 mg before it). It tilts the robot's "up" by a
    #: fraction of a degree.
    accel_bias: float = 0.005 * G


@dataclass(frozen=True)
class EncoderModel:
    """MX-28: 12-bit magnetic encoder, read over the servo bus."""

    ticks_per_turn: int = 4096
    latency_s: float = 0.01  # one control period: a bus read returns the last tick's position


@dataclass(frozen=True)
class SensorNoise:
    """The robot's sensors; `enabled=False` gives the ideal ones (today's, `[sensors] noise = "off"`)."""

    enabled: bool = True
    imu: ImuNoise = field(default_factory=ImuNoise)
    encoders: EncoderModel = field(default_factory=EncoderModel)
    #: Complementary filter gain (1/s): how fast the accelerometer pulls the tilt back. A walking
    #: trunk's accelerations are often near 1 g in size but not in direction, and at 1/s they
    #: tipped the estimate 0.8 deg (median; p99 2.5 deg) off the truth while walking, which moves
    #: a ball seen 1 m away by 4 cm; 0.05/s (a 20 s time constant) keeps it at 0.2 deg (p99 0.6),
    #: and the gyro's bias (0.01 deg/s) leaves 0.2 deg at most (bench probe, three seeds).
    filter_gain: float = 0.05
    #: Accelerations this far from 1 g (m/s^2) are not trusted for the tilt (steps, impacts).
    #: 2 m/s^2 let a side-step's sway tilt the estimate, and the ankle feedback with it: 1 of 10
    #: side-step drills fell (0 with ideal sensors); at 0.5, 0 of 10, every drill as with ideal ones.
    accel_trust: float = 0.5


class OrientationFilter:
    """Mahony's complementary filter, proportional term only: q' = q * exp(omega_corrected dt / 2)."""

    def __init__(self, q0: np.ndarray, gain: float, accel_trust: float):
        self.q = np.asarray(q0, dtype=float) / np.linalg.norm(q0)
        self.gain = gain
        self.accel_trust = accel_trust

    def update(self, gyro: np.ndarray, accel: np.ndarray, dt: float) -> np.ndarray:
        omega = np.asarray(gyro, dtype=float).copy()
        norm = float(np.linalg.norm(accel))
        if norm > 1e-6 and abs(norm - G) < self.accel_trust:
            measured = np.asarray(accel, dtype=float) / norm  # specific force at rest: up, in the body
            omega += self.gain * np.cross(measured, earth_up(self.q))
        mujoco.mju_quatIntegrate(self.q, omega, dt)  # body-frame rate, normalised
        return self.q.copy()


class OnRobotSensors:
    """One robot's sensors: call `read` once per control tick with the simulator's ideal reading."""

    def __init__(self, config: SensorNoise, rng: np.random.Generator, dt: float = 0.01):
        self.config = config
        self.rng = rng
        self.dt = dt
        imu = config.imu
        self.gyro_bias = rng.normal(0.0, imu.gyro_bias_initial, 3)
        self.accel_bias = rng.normal(0.0, imu.accel_bias, 3)
        self.filter: OrientationFilter | None = None
        self._last_true: np.ndarray | None = None
        delay = int(round(config.encoders.latency_s / dt))
        self._encoders: deque[np.ndarray] = deque(maxlen=delay + 1)

    def _moved_by_hand(self, true: Proprioception) -> None:
        """A robot placed by hand (the referee's re-entry, a drill laying it down, a kidnap) is
        moved by the simulation in one step, which MuJoCo's gyro never sees. A real gyro would
        have measured that turn, so the estimate turns by it: the part of the true orientation's
        change since the last read that the true angular rate does not explain."""
        last, q = self._last_true, np.asarray(true.imu_quat, dtype=float)
        self._last_true = q.copy()
        if last is None or self.filter is None:
            return
        predicted = last.copy()
        mujoco.mju_quatIntegrate(predicted, np.asarray(true.imu_gyro, dtype=float), self.dt)
        hand, inverse = np.zeros(4), np.zeros(4)
        mujoco.mju_negQuat(inverse, predicted)
        mujoco.mju_mulQuat(hand, q / np.linalg.norm(q), inverse)  # world frame: q = hand * predicted
        if 2.0 * math.acos(min(1.0, abs(float(hand[0])))) < HAND_TURN_RAD:
            return
        moved = np.zeros(4)
        mujoco.mju_mulQuat(moved, hand, self.filter.q)
        self.filter.q = moved / np.linalg.norm(moved)

    def read(self, true: Proprioception) -> Proprioception:
        if not self.config.enabled:
            return true
        imu, dt = self.config.imu, self.dt
        self.gyro_bias = self.gyro_bias + self.rng.normal(0.0, imu.gyro_bias_walk * math.sqrt(dt), 3)
        gyro = true.imu_gyro + self.gyro_bias + self.rng.normal(0.0, imu.gyro_noise_density / math.sqrt(dt), 3)
        accel = true.imu_accel + self.accel_bias + self.rng.normal(0.0, imu.accel_noise_density / math.sqrt(dt), 3)
        if self.filter is None:  # boots aligned with the world: only the heading's drift matters
            self.filter = OrientationFilter(true.imu_quat, self.config.filter_gain, self.config.accel_trust)
        self._moved_by_hand(true)
        quat = self.filter.update(gyro, accel, dt)
        step = 2.0 * math.pi / self.config.encoders.ticks_per_turn
        self._encoders.append(np.round(np.asarray(true.joint_pos) / step) * step)
        return replace(true, joint_pos=self._encoders[0].copy(), imu_quat=quat, imu_gyro=gyro, imu_accel=accel)
