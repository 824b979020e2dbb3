"""Keeps one robot's physics blow-up from losing the match.

MuJoCo resets the *whole* simulation when it meets a non-finite or exploding state. Before each
control period the guard checks every robot's own slice of qpos/qvel; a robot whose state is
non-finite or absurd is put back on its feet (the runner decides where), and the rest play on. If
MuJoCo still reset the data inside a step, the guard restores the last good state.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

#: Speeds no walking robot reaches; above this a robot's state is a blow-up.
MAX_SANE_QVEL = 200.0


@dataclass(frozen=True)
class RobotSlices:
    qpos: np.ndarray  # indices into qpos (free joint first)
    qvel: np.ndarray
    free_qpos: int  # address of the free joint's 7 coordinates
    free_qvel: int


def robot_slices(model: mujoco.MjModel, prefix: str) -> RobotSlices:
    qpos: list[int] = []
    qvel: list[int] = []
    free_q = free_v = -1
    for j in range(model.njnt):
        if not model.joint(j).name.startswith(prefix):
            continue
        adr, dof = model.jnt_qposadr[j], model.jnt_dofadr[j]
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            free_q, free_v = adr, dof
            qpos += range(adr, adr + 7)
            qvel += range(dof, dof + 6)
        else:
            qpos.append(adr)
            qvel.append(dof)
    if free_q < 0:
        raise ValueError(f"robot {prefix!r} has no free joint in this model")
    return RobotSlices(np.array(qpos), np.array(qvel), free_q, free_v)


def is_blown_up(data: mujoco.MjData, s: RobotSlices) -> bool:
    q, v = data.qpos[s.qpos], data.qvel[s.qvel]
    return not (np.isfinite(q).all() and np.isfinite(v).all() and np.abs(v).max() < MAX_SANE_QVEL)


def all_sane(data: mujoco.MjData) -> bool:
    """True when the whole state is finite and slow: then no robot is blown up, and the per-robot
    checks can be skipped (the usual tick; one check instead of one per robot)."""
    return bool(np.isfinite(data.qpos).all() and np.abs(data.qvel).max() < MAX_SANE_QVEL)


def place_standing(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    s: RobotSlices,
    standing_qpos: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    sole_height: float,
) -> None:
    """Puts a robot upright at (x, y, yaw), joints in the standing pose, at rest."""
    data.qpos[s.qpos] = standing_qpos[s.qpos]
    data.qpos[s.free_qpos : s.free_qpos + 3] = [x, y, sole_height]
    data.qpos[s.free_qpos + 3 : s.free_qpos + 7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    data.qvel[s.qvel] = 0.0
    data.qacc_warmstart[s.qvel] = 0.0


class StateCheckpoint:
    """The last good physics state, to undo a whole-model reset by MuJoCo."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self.buffer = np.zeros(mujoco.mj_stateSize(model, self.spec))
        self.time = 0.0

    def save(self, data: mujoco.MjData) -> None:
        mujoco.mj_getState(self.model, data, self.buffer, self.spec)
        self.time = data.time

    def restore(self, data: mujoco.MjData) -> None:
        mujoco.mj_setState(self.model, data, self.buffer, self.spec)
