"""One robot's side of a match: its sensors in, its joint targets out, nothing else.

Per control tick: proprioception (encoders, IMU, foot touch) -> perception/world model (camera
frames at the camera rate) -> virtual sensors -> the behavior HSM and fusion -> the motion manager
-> joint targets. The agent sees the simulator only through `RobotIO` (its own sensors and
actuators) and its head camera; ground truth reaches it only when its perceiver is an oracle,
which is named so everywhere.

Drills are matches with fewer robots, so they use this same class.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import mujoco
import numpy as np

from gait import MotionManager, MotionMode
from matches.play.profiler import NO_TIMER
from robot_models.pitch import mirror_pose
from robot_models.robot_io import RobotIO
from matches.arena.truth import WorldTruth
from robot_models.proprioception import Proprioception
from robot_models.sensor_models import OnRobotSensors

if TYPE_CHECKING:  # the perceivers import this module for its frame helpers
    from matches.robot.perceiver import PerceptionView


@dataclass(frozen=True)
class AgentTick:
    """What one control tick of one robot produced (for actuators, messages, logs and stats)."""

    targets: np.ndarray
    gait: tuple[float, float, float] = (0.0, 0.0, 0.0)
    kick: str | None = None
    kick_started: bool = False
    message: Any = None
    role: str | None = None
    states: dict[str, str] = field(default_factory=dict)
    label: str = ""
    hsm_result: Any = None  # behaviors.TickResult: the activation path, rendered only when recorded
    transitions: tuple[str, ...] = ()
    belief_ball_world: tuple[float, float] | None = None
    belief_ball_confidence: float = 0.0
    belief_pose_world: tuple[float, float, float] | None = None
    camera_frame: Any = None  # (image, ball circle or None, post pixels) when a frame was taken
    behavior_cpu_s: float = 0.0  # this thread's CPU time in brain.tick (HSM + fusion)
    active_behaviors: int = 0  # behaviors on the activation path this tick
    decided: bool = True  # the brain ran this tick (else the gait used its last commands)


class Perceiver(Protocol):
    """A robot's perception as the agent drives it: `SoccerPerceiver` (camera or oracle), or
    `BlindPerceiver` for a brain that needs none. Only the oracle modes read `truth`."""

    def update(
        self,
        t: float,
        proprio: Proprioception,
        odometry: tuple[float, float, float],
        data: mujoco.MjData,
        truth: WorldTruth | None,
        inbox: dict,
    ) -> PerceptionView: ...

    def sensors(self, view: PerceptionView, agent: RobotAgent, game: Any, inbox: dict, now: float) -> Any: ...

    def reset(self) -> None: ...

    def change_ends(self, side_sign: float, pose_world: tuple[float, float, float]) -> None: ...

    def reentered(self, spots_world: list[tuple[float, float, float]]) -> None: ...

    def use_timer(self, timer: Any) -> None: ...

    def prefetch_camera(self, data: mujoco.MjData, t: float) -> bool: ...

    def discard_camera_prefetch(self) -> None: ...

    def localization_events(self) -> dict[str, int] | None: ...

    def close(self) -> None: ...


class Brain(Protocol):
    """Turns a virtual-sensor snapshot into fused commands (behaviors.soccer's robot is one).

    A brain with a hierarchy also has ``total_behaviors`` (result.json reports it; others: 0).
    """

    def tick(self, sensors: Any, now: float) -> Any: ...


def mirror_xy(xy: tuple[float, float] | None, sign: float) -> tuple[float, float] | None:
    if xy is None:
        return None
    return (sign * xy[0], sign * xy[1])


class RobotAgent:
    """The robot-side pipeline for one robot."""

    def __init__(
        self,
        name: str,
        team: str,
        number: int,
        io: RobotIO,
        motion: MotionManager,
        brain: Brain,
        perceiver: Perceiver,
        side_sign: float,
        behavior_period_s: float = 0.0,
        sensors: OnRobotSensors | None = None,
    ):
        """`sensors`: what the robot's own sensors make of the simulator's exact readings
        (robot_models/sensor_models.py); None: the exact readings."""
        self.name, self.team, self.number = name, team, number
        self.sensors = sensors
        # The brain decides at its own rate (like a real robot's cognition loop); the gait runs every
        # control tick on the latest fused commands. 0: every control tick.
        self.behavior_period_s = behavior_period_s
        self._next_decision_t = -math.inf
        self._commands: Any = None
        self.io = io
        self.motion = motion
        self.brain = brain
        self.perceiver = perceiver
        self.side_sign = side_sign  # +1: attacks +x in the world frame
        self._was_kicking = False
        self.timer: Any = NO_TIMER
        self.total_behaviors = int(getattr(brain, "total_behaviors", 0))

    def use_timer(self, timer: Any) -> None:
        """Stage timing (matches.play.profiler) for this agent and its perception; NO_TIMER turns it off."""
        self.timer = timer
        self.perceiver.use_timer(timer)

    def prefetch_camera(self, data: mujoco.MjData, t: float) -> bool:
        """If this robot's head camera fires at `t`, starts rendering its frame (see CameraRig);
        returns whether a frame is now being drawn."""
        return self.perceiver.prefetch_camera(data, t)

    def discard_camera_prefetch(self) -> None:
        """The world moved after the prefetch (a robot was reset mid-tick): render afresh."""
        self.perceiver.discard_camera_prefetch()

    def reset_after_placement(self) -> None:
        """The referee moved the robot (penalty, re-entry, reset): start motion afresh."""
        self.motion = self.motion.afresh()
        self._was_kicking = False
        self._next_decision_t = -math.inf
        self.perceiver.reset()

    def reentered(self, spots_world: list[tuple[float, float, float]]) -> None:
        """Back on the field after a penalty, at one of `spots_world`: what the robot is told."""
        self.perceiver.reentered(spots_world)

    def change_ends(self, side_sign: float, pose_world: tuple[float, float, float]) -> None:
        """Half time: the robot now attacks toward `side_sign` and was placed at `pose_world`. Its
        perception is told both (as the game controller and the handlers tell a real robot), so its
        field frame turns with the team and its localization restarts at the known pose."""
        self.side_sign = side_sign
        self.perceiver.change_ends(side_sign, pose_world)
        self.reset_after_placement()

    def control_tick(
        self, data: mujoco.MjData, t: float, game: Any, inbox: dict, truth: WorldTruth | None = None
    ) -> AgentTick:
        timer = self.timer
        with timer.stage("gait"):
            proprio = self.io.read(data)
            if self.sensors is not None:
                proprio = self.sensors.read(proprio)
            odometry = self.motion.read_odometry()
        with timer.stage("perception.world_model"):  # render and detect are timed inside, apart
            view = self.perceiver.update(t, proprio, odometry, data, truth, inbox)
        cpu = 0.0
        decided = t >= self._next_decision_t - 1e-9 or self._commands is None
        if decided:
            self._next_decision_t = t + self.behavior_period_s
            with timer.stage("behaviors"):
                sensors = self.perceiver.sensors(view, self, game, inbox, t)
                cpu_start = time.thread_time()  # this thread only: not the camera render thread
                self._commands = self.brain.tick(sensors, t)
                cpu = time.thread_time() - cpu_start
        commands = self._commands
        with timer.stage("gait"):
            targets = self.motion.tick(proprio, gait=commands.gait, kick=commands.kick, head=tuple(commands.head))
        kicking = self.motion.state.mode is MotionMode.KICKING
        kick_started = kicking and not self._was_kicking
        self._was_kicking = kicking
        return self._report(targets, commands, view, kick_started, cpu, decided)

    def _report(
        self, targets: np.ndarray, commands: Any, view: Any, kick_started: bool, cpu: float = 0.0, decided: bool = True
    ) -> AgentTick:
        result = getattr(commands, "result", None)
        states: dict[str, str] = {}
        transitions: tuple[str, ...] = ()
        if result is not None:
            states = {r.behavior: r.state for r in result.path}
            if decided:  # a held result's transitions were reported when it was made
                transitions = tuple(
                    f"{tr.behavior}: {tr.source} -> {tr.target} ({tr.condition})" for tr in result.transitions
                )
        # The label names the role and the role behavior's control state (Fig. 3's states for the
        # Attacker); before roles exist, the deepest decision behavior's state.
        focus = None
        if result is not None:
            focus = next((r for r in result.path if r.behavior == commands.role), None)
            focus = focus or next((r for r in reversed(result.path) if r.children), None)
        mode = self.motion.state.mode.value
        label = f"{commands.role or '-'}\n{(focus.behavior + '.' + focus.state) if focus else mode}"
        ball_world = mirror_xy(view.ball_field, self.side_sign) if view.ball_field is not None else None
        pose_world = mirror_pose(view.pose_field, self.side_sign) if view.pose_field is not None else None
        return AgentTick(
            targets=targets,
            gait=tuple(commands.gait),
            kick=commands.kick,
            kick_started=kick_started,
            message=commands.message,
            role=commands.role,
            states=states,
            label=label,
            hsm_result=result,
            transitions=transitions,
            belief_ball_world=ball_world,
            belief_ball_confidence=view.ball_confidence,
            belief_pose_world=pose_world,
            camera_frame=view.camera_frame,
            behavior_cpu_s=cpu,
            active_behaviors=len(result.path) if result is not None else 0,
            decided=decided,
        )
