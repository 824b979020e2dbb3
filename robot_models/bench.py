"""A one-robot bench: one robot and the ball on the KidSize pitch, its IO, and ground truth.

What the motion layer's tests and the drills (matches/drills) run on, without the match layer.
The robot's controller sees only `RobotIO.read()`; the bench's true trunk and ball poses are
there to *score* what happened (distance walked, falls, ball travel), never to steer. The model is
the match world's with one robot (the same pitch, ball and robot builders), so what a drill
measures is what a match gets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .description import DARWIN_OP
from .mjcf import RobotLook, standing_qpos
from .pitch_mjcf import pitch_spec
from .robot_io import RobotIO
from .robot_model import RobotModel

CONTROL_DT = 0.01  # 100 Hz control, 5 physics steps of 2 ms each


@dataclass
class TruePose:
    x: float
    y: float
    z: float
    yaw: float
    tilt: float  # angle of the trunk z axis from vertical, rad


class RobotBench:
    """One robot and the ball on the pitch."""

    PREFIX = "robot/"

    def __init__(
        self,
        x: float = 0.0,
        y: float = 0.0,
        yaw: float = 0.0,
        ball_xy: tuple[float, float] = (3.0, 2.5),
        description: RobotModel = DARWIN_OP,
    ):
        spec = pitch_spec(ball_xy=ball_xy, name="robot_bench")
        description.add_to(
            spec, prefix=self.PREFIX, look=RobotLook(), pos=(x, y, description.standing_sole_height()), yaw=yaw
        )
        self.model = spec.compile()
        self.prefix = self.PREFIX
        self.data = self._standing_data(description)
        self.io = RobotIO(self.model, self.prefix)
        self.substeps = max(1, round(CONTROL_DT / self.model.opt.timestep))
        self.trunk_id = self.model.body(self.prefix + "trunk").id
        self.ball_id = self.model.body("ball").id
        self.ball_qadr = self.model.jnt_qposadr[self.model.joint("ball_root").id]
        self.ball_vadr = self.model.jnt_dofadr[self.model.joint("ball_root").id]
        root = self.model.joint(self.prefix + "root").id
        self.root_qadr = self.model.jnt_qposadr[root]
        self.root_vadr = self.model.jnt_dofadr[root]

    def _standing_data(self, description: RobotModel) -> mujoco.MjData:
        """The robot standing, its actuators holding the standing pose."""
        data = mujoco.MjData(self.model)
        data.qpos[:] = standing_qpos(self.model, description, self.prefix)
        for name, angle in description.standing_pose().items():
            data.ctrl[self.model.actuator(self.prefix + name).id] = angle
        mujoco.mj_forward(self.model, data)
        return data

    @property
    def time(self) -> float:
        return float(self.data.time)

    def read(self):
        return self.io.read(self.data)

    def step(self, targets: np.ndarray, force: np.ndarray | None = None) -> None:
        """Writes targets, then advances one control tick (optionally pushing the trunk)."""
        self.io.write(self.data, targets)
        if force is not None:
            self.data.xfrc_applied[self.trunk_id, :3] = force
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
        if force is not None:
            self.data.xfrc_applied[self.trunk_id, :3] = 0.0

    def trunk(self) -> TruePose:
        p = self.data.xpos[self.trunk_id]
        R = self.data.xmat[self.trunk_id].reshape(3, 3)
        return TruePose(
            float(p[0]), float(p[1]), float(p[2]), math.atan2(R[1, 0], R[0, 0]), math.acos(max(-1.0, min(1.0, R[2, 2])))
        )

    def ball_xy(self) -> np.ndarray:
        return self.data.xpos[self.ball_id, :2].copy()

    def ball_speed(self) -> float:
        return float(np.linalg.norm(self.data.qvel[self.ball_vadr : self.ball_vadr + 3]))

    def place_ball(self, x: float, y: float) -> None:
        r = self.model.geom("ball").size[0]
        self.data.qpos[self.ball_qadr : self.ball_qadr + 7] = [x, y, r, 1, 0, 0, 0]
        self.data.qvel[self.ball_vadr : self.ball_vadr + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def lay_down(self, face: str) -> None:
        """Puts the robot lying on its front ('front'), back ('back') or a flank ('left',
        'right': that side down), joints at their targets."""
        if face not in ("front", "back", "left", "right"):
            raise ValueError(f"lay_down: face must be front, back, left or right, got {face!r}")
        q = self.data.qpos
        yaw = self.trunk().yaw
        qy = np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
        on_flank = face in ("left", "right")
        angle = math.pi / 4 if face in ("front", "right") else -math.pi / 4  # half of +-90 deg
        axis = (1.0, 0.0) if on_flank else (0.0, 1.0)  # roll about x for a flank, pitch about y
        qp = np.array([math.cos(angle), axis[0] * math.sin(angle), axis[1] * math.sin(angle), 0.0])
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, qy, qp)
        q[self.root_qadr + 2] = 0.09 if on_flank else 0.08
        q[self.root_qadr + 3 : self.root_qadr + 7] = quat
        self.data.qvel[self.root_vadr : self.root_vadr + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)
