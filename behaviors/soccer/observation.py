"""One robot's virtual sensors as a flat vector of floats: what a learned policy observes.

The learning environments (``matches.learn``) and ``PolicyBehavior`` build the observation with
the same ``observe``, so a policy trained in the environment runs unchanged inside a team's
hierarchy.  It holds only what the behaviors see (``SoccerSensors``: beliefs, never simulator
truth); frames as in ``sensors.py``: ``*_field`` attacks +x, ``*_robot`` is x forward, y left.

Every entry has a name and bounds (``OBSERVATION``); values are clipped into them, so the vector
always lies in the environment's Box.  Absent things (no ball estimate, no fourth teammate) are
zeros with their ``*_present`` / ``*_known`` flag at 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .geometry import clamp
from .sensors import MOTION_STATES, PHASES, SoccerSensors

#: Teammates (by player number) and seen robots (nearest first) the vector has room for.
MAX_TEAMMATES = 3
MAX_OBSTACLES = 6
#: Caps for open-ended quantities (s, m, m/s): beyond them a policy learns nothing new.
MAX_SECONDS = 600.0
MAX_AGE_S = 10.0
MAX_RANGE_M = 12.0
MAX_SPEED = 10.0
MAX_SCORE = 99.0


@dataclass(frozen=True)
class Entry:
    """One observation entry: its name and the bounds its value is clipped into."""

    name: str
    low: float
    high: float


def _flag(name: str) -> Entry:
    return Entry(name, 0.0, 1.0)


def _unit(name: str) -> Entry:
    return Entry(name, -1.0, 1.0)


def _pos(name: str) -> Entry:
    return Entry(name, -MAX_RANGE_M, MAX_RANGE_M)


def _layout() -> tuple[Entry, ...]:
    out: list[Entry] = [
        _pos("pose_x_field"),
        _pos("pose_y_field"),
        _unit("pose_cos_yaw"),
        _unit("pose_sin_yaw"),
        _flag("pose_confidence"),
        _flag("ball_seen_recently"),
        _flag("ball_confidence"),
        _flag("ball_known"),
        _pos("ball_x_robot"),
        _pos("ball_y_robot"),
        _pos("ball_x_field"),
        _pos("ball_y_field"),
        Entry("ball_vx_field", -MAX_SPEED, MAX_SPEED),
        Entry("ball_vy_field", -MAX_SPEED, MAX_SPEED),
        Entry("ball_seconds_since_seen", 0.0, MAX_AGE_S),
        _flag("goal_known"),
        _flag("goal_from_posts"),
        _unit("goal_cos_bearing"),
        _unit("goal_sin_bearing"),
        Entry("goal_distance", 0.0, MAX_RANGE_M),
    ]
    out += [_flag(f"phase_{p.lower()}") for p in PHASES]
    out += [
        _flag("set_play"),
        _unit("set_play_ours"),
        _flag("penalized"),
        Entry("seconds_remaining", 0.0, MAX_SECONDS),
        Entry("secondary_seconds_remaining", 0.0, MAX_SECONDS),
        Entry("score_us", 0.0, MAX_SCORE),
        Entry("score_them", 0.0, MAX_SCORE),
    ]
    out += [_flag(f"motion_{m}") for m in MOTION_STATES]
    out += [
        _flag("kick_in_progress"),
        _flag("motion_can_kick"),
        Entry("head_yaw", -2.0, 2.0),
        Entry("head_pitch", -2.0, 2.0),
    ]
    for i in range(MAX_TEAMMATES):
        t = f"teammate{i}_"
        out += [
            _flag(t + "present"),
            _pos(t + "x_field"),
            _pos(t + "y_field"),
            _unit(t + "cos_yaw"),
            _unit(t + "sin_yaw"),
            Entry(t + "age_s", 0.0, MAX_AGE_S),
            _flag(t + "fallen"),
        ]
    for i in range(MAX_OBSTACLES):
        o = f"obstacle{i}_"
        out += [_flag(o + "present"), _pos(o + "x_robot"), _pos(o + "y_robot"), _unit(o + "team")]
    return tuple(out)


#: The layout, in order: ``OBSERVATION[i].name`` names entry i of ``observe(s)``.
OBSERVATION: tuple[Entry, ...] = _layout()
OBSERVATION_NAMES: tuple[str, ...] = tuple(e.name for e in OBSERVATION)
INDEX = {name: i for i, name in enumerate(OBSERVATION_NAMES)}


def _one_hot(value: str, options: tuple[str, ...]) -> list[float]:
    return [1.0 if value == o else 0.0 for o in options]


def _xy(p: tuple[float, float] | None) -> list[float]:
    return [0.0, 0.0] if p is None else [float(p[0]), float(p[1])]


def _team_sign(mine: bool | None) -> float:
    return 0.0 if mine is None else (1.0 if mine else -1.0)


def observe(s: SoccerSensors) -> tuple[float, ...]:
    """The observation of one snapshot, laid out as ``OBSERVATION`` (clipped into its bounds)."""
    b, g, m, game = s.ball, s.goal, s.motion, s.game
    yaw = s.pose.yaw_field
    values: list[float] = [s.pose.x_field, s.pose.y_field, math.cos(yaw), math.sin(yaw), s.pose.confidence]
    values += [float(b.seen_recently), b.confidence, float(b.position_robot is not None)]
    values += _xy(b.position_robot) + _xy(b.position_field) + _xy(b.velocity_field)
    values.append(min(b.seconds_since_seen, MAX_AGE_S))
    bearing = g.bearing_robot if g.bearing_robot is not None else 0.0
    known = g.source != "none" and g.bearing_robot is not None
    values += [
        float(known),
        float(g.source == "posts"),
        math.cos(bearing) if known else 0.0,
        math.sin(bearing) if known else 0.0,
        float(g.distance or 0.0),
    ]
    values += _one_hot(game.phase, PHASES)
    ours = game.kicking_team_is_us
    values += [
        float(game.set_play != "NONE"),
        0.0 if ours is None else (1.0 if ours else -1.0),
        float(game.penalized),
        game.seconds_remaining,
        game.secondary_seconds_remaining,
        float(game.score_us),
        float(game.score_them),
    ]
    values += _one_hot(m.state, MOTION_STATES)
    values += [float(m.current_kick is not None), float(m.can_kick), m.head_yaw, m.head_pitch]
    mates = sorted((t for t in s.team if t.number != s.me.number), key=lambda t: t.number)[:MAX_TEAMMATES]
    for i in range(MAX_TEAMMATES):
        if i < len(mates):
            t = mates[i]
            values += [
                1.0,
                t.pose_field[0],
                t.pose_field[1],
                math.cos(t.pose_field[2]),
                math.sin(t.pose_field[2]),
                min(t.age_s, MAX_AGE_S),
                float(t.fallen),
            ]
        else:
            values += [0.0] * 7
    seen = sorted(s.obstacles, key=lambda o: o.distance)[:MAX_OBSTACLES]
    for i in range(MAX_OBSTACLES):
        if i < len(seen):
            o = seen[i]
            values += [1.0, o.position_robot[0], o.position_robot[1], _team_sign(o.team_is_mine)]
        else:
            values += [0.0] * 4
    return tuple(clamp(float(v) if math.isfinite(v) else 0.0, e.low, e.high) for v, e in zip(values, OBSERVATION))
