"""The brain of a robot the environment controls: it plays the latest action, nothing else.

It takes the place of the robot's HSM in its `RobotAgent` and returns the commands the HSM would
return (gait vector, kick name or none, head target, team message), so the motion layer, the
team messages and the referee see an ordinary robot. It keeps the last virtual-sensor snapshot:
that is the robot's observation. Outside PLAYING, or while penalized, the team's HSM plays the
robot (`hsm_outside_play`), so walking to the kick-off formation is not the policy's job.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

from behaviors.soccer import HeadTarget, SoccerCommands, SoccerSensors, TeamConfig
from behaviors.soccer.policy import PolicyAction, decode_action
from behaviors.soccer.robot import flat_params
from behaviors.soccer.team import team_message
from gait import ManagerConfig
from matches.robot.perceiver import KICKS


@dataclass(frozen=True)
class ActionLimits:
    """What an action may ask: the gait's own limits (gait/limits.py), the head VA's limits
    ([head] of the team config) and the robot's kick set (gait/kicks.py, in KICK_TYPES order)."""

    gait_low: tuple[float, float, float]
    gait_high: tuple[float, float, float]
    head_low: tuple[float, float]
    head_high: tuple[float, float]
    kicks: tuple[str, ...]

    @classmethod
    def default(cls) -> ActionLimits:
        g = ManagerConfig().walk.limits
        h = TeamConfig().head
        return cls(
            gait_low=(-g.max_vx_backward, -g.max_vy, -g.max_wz),
            gait_high=(g.max_vx_forward, g.max_vy, g.max_wz),
            head_low=(-h.max_yaw, h.min_pitch),
            head_high=(h.max_yaw, h.max_pitch),
            kicks=tuple(k.name for k in KICKS),
        )

    def clip(self, action: PolicyAction) -> PolicyAction:
        """The action with its gait and head clipped into the limits (a missing one: stand, look ahead)."""
        gait = action.gait or (0.0, 0.0, 0.0)
        head = action.head or HeadTarget()
        return PolicyAction(
            gait=tuple(min(max(v, lo), hi) for v, lo, hi in zip(gait, self.gait_low, self.gait_high)),  # type: ignore[arg-type]
            kick=action.kick,
            head=HeadTarget(*(min(max(v, lo), hi) for v, lo, hi in zip(head, self.head_low, self.head_high))),
        )


STAND = PolicyAction(gait=(0.0, 0.0, 0.0), kick=None, head=HeadTarget())


class ControlledBrain:
    """Plays `action` (set by the environment between decisions, see `check`); keeps the last snapshot."""

    def __init__(self, hsm: Any, config: TeamConfig, limits: ActionLimits, hsm_outside_play: bool = True):
        self.hsm = hsm  # the team's SoccerRobot for this robot (outside PLAYING)
        self.limits = limits
        self.hsm_outside_play = hsm_outside_play
        self._message_ctx = SimpleNamespace(params=flat_params(config))
        self.total_behaviors = 0
        self.action: PolicyAction = STAND
        self.sensors: SoccerSensors | None = None

    @property
    def snapshot(self) -> SoccerSensors:
        """The last virtual-sensor snapshot (the robot's observation): there is one once the robot has ticked."""
        assert self.sensors is not None, "the robot has not ticked yet"
        return self.sensors

    def check(self, action: Any) -> PolicyAction:
        """An action (a mapping gait/kick/head, see behaviors.soccer.policy) decoded and clipped
        to the limits; a malformed one is a ValueError. Play it by assigning `action`."""
        return self.limits.clip(decode_action(action, KICKS))

    @property
    def in_control(self) -> bool:
        """Whether the action plays the robot now (else its HSM does)."""
        s = self.sensors
        if s is None:
            return False
        return not self.hsm_outside_play or (s.game.phase == "PLAYING" and not s.game.penalized)

    def tick(self, sensors: SoccerSensors, now: float) -> SoccerCommands:
        self.sensors = sensors
        if not self.in_control:
            return self.hsm.tick(sensors, now)
        a = self.action
        assert a.gait is not None and a.head is not None  # `check` (ActionLimits.clip) and STAND set both
        return SoccerCommands(
            gait=a.gait,
            head=a.head,
            kick=a.kick,
            message=team_message(sensors, self._message_ctx, None),
            role=None,
        )
