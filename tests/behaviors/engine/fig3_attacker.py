"""The paper's Fig. 3 'Field Player - Attacker' built on fake virtual sensors (test helper)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from behaviors import (
    HSM,
    ActuatorSet,
    Behavior,
    Command,
    ControlState,
    Priority,
    Superposition,
    Threshold,
    Transition,
    VirtualActuator,
    VirtualSensors,
    Voting,
    after,
    child_finished,
    condition,
)

KICKS = ("right_forward", "left_forward", "right_side", "left_side")


@dataclass(frozen=True)
class FakeWorld(VirtualSensors):
    ball_seen: bool = False
    ball_distance: float | None = None  # m
    ball_bearing: float = 0.0  # rad, robot frame
    goal_in_front: bool = False
    robot_in_way: bool = False
    obstacle: tuple[float, float] | None = None  # robot frame (x, y), m


@condition(name="Ball Found")
def ball_found(s, ctx):
    return s.ball_seen


@condition(name="Ball Lost")
def ball_lost(s, ctx):
    return not s.ball_seen


@condition(name="Open Shot")
def open_shot(s, ctx):
    return s.goal_in_front and not s.robot_in_way


ball_close = Threshold(
    "Ball Close", lambda s, c: s.ball_distance if s.ball_seen else None, enter_below=0.4, leave_above=0.6
)


def walk_to_ball(s, ctx):
    if not s.ball_seen:
        return None
    v = ctx.params["speed"]
    return (v * math.cos(s.ball_bearing), v * math.sin(s.ball_bearing), 0.5 * s.ball_bearing)


def avoid_obstacle(s, ctx):
    if s.obstacle is None:
        return None  # abstain
    x, y = s.obstacle
    d = math.hypot(x, y)
    if d > ctx.params["radius"]:
        return None
    push = ctx.params["gain"] * (ctx.params["radius"] - d) / d
    return (-push * x / d, -push * y / d, 0.0)


LookAround = Behavior.leaf("LookAround", {"head": lambda s, ctx: (math.sin(ctx.time_since_activation), 0.3)})
TurnInPlace = Behavior.leaf("TurnInPlace", {"gait": (0.0, 0.0, 0.5)})
WalkToBall = Behavior.leaf("WalkToBall", {"gait": walk_to_ball}, params={"speed": 0.2})
TrackBall = Behavior.leaf("TrackBall", {"head": lambda s, ctx: Command((s.ball_bearing, -0.3), priority=1.0)})
AvoidObstacle = Behavior.leaf("AvoidObstacle", {"gait": avoid_obstacle}, params={"radius": 0.5, "gain": 0.4})
LineUpForKick = Behavior.leaf("LineUpForKick", {"gait": lambda s, ctx: (0.05, -0.3 * s.ball_bearing, 0.0)})
KickBall = Behavior(
    "KickBall",
    [
        ControlState("Swing", policies={"kick": "right_forward"}, transitions=[Transition("Done", after(0.3))]),
        ControlState("Done", final=True),
    ],
    writes=("kick",),
)

Attacker = Behavior(
    "Attacker",
    [
        ControlState(
            "SearchBall", activates=[LookAround, TurnInPlace], transitions=[Transition("ApproachBall", ball_found)]
        ),
        ControlState(
            "ApproachBall",
            activates=[WalkToBall, TrackBall, AvoidObstacle],
            transitions=[Transition("SearchBall", ball_lost, hold=0.5), Transition("LineUp", ball_close)],
        ),
        ControlState(
            "LineUp",
            activates=[LineUpForKick, TrackBall],
            transitions=[
                Transition("SearchBall", ball_lost, hold=0.5),
                Transition("ApproachBall", ~ball_close, name="Ball Far"),
                Transition("Kick", open_shot),
            ],
        ),
        ControlState(
            "Kick",
            activates=[KickBall, TrackBall],
            transitions=[Transition("SearchBall", child_finished("KickBall"), name="Kick Done")],
        ),
    ],
    initial="SearchBall",
)


def actuators() -> ActuatorSet:
    return ActuatorSet(
        [
            VirtualActuator(
                "gait",
                Superposition(dims=3, limits=[(-0.3, 0.3), (-0.2, 0.2), (-1.0, 1.0)], max_norm=0.3, norm_axes=(0, 1)),
                default=(0.0, 0.0, 0.0),
            ),
            VirtualActuator("head", Priority(), default=(0.0, 0.0)),
            VirtualActuator("kick", Voting(options=KICKS)),
        ]
    )


def make_hsm() -> HSM:
    return HSM(Attacker, actuators())
