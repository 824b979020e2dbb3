"""The soccer virtual-sensor snapshot: everything a soccer behavior may read, nothing more.

Behaviors decide from this snapshot only (paper §3.2: policies are functions of virtual sensors).
It is filled once per tick by the match runner from *perception* (camera mode) or from an oracle,
never from simulator ground truth in camera mode: nothing here is a body pose read from MuJoCo.

Frames (every position says its frame in its name):

* ``*_robot``: robot frame, metres; x forward, y left, origin between the feet on the ground;
  bearings in radians, counter-clockwise positive (left).
* ``*_field``: field frame, metres; origin the centre spot, **x toward the opponent goal of this
  robot's team**, y to the left when looking along +x.  The runner mirrors the away team, so every
  behavior always attacks +x and defends the goal at x = -half_length.

All values are plain floats, bools, strings and tuples; the dataclasses are frozen, so the engine
can hand one snapshot to every behavior without copying.  Every field has a default so tests can
build a snapshot with just what they need (``SoccerSensors(ball=BallBelief(...))``).

The outgoing side (``TeamMessageOut``, ``HeadTarget``, ``SoccerCommands``) lives in
``behaviors.soccer.commands``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from behaviors.engine.sensors import VirtualSensors

Vec2 = tuple[float, float]
Pose2 = tuple[float, float, float]  # (x, y, yaw) in the frame its name says

PHASES = ("INITIAL", "READY", "SET", "PLAYING", "FINISHED")
MOTION_STATES = ("standing", "walking", "kicking", "getting_up", "fallen")
ROLES = ("Goalie", "Attacker", "Supporter", "Defender")


@dataclass(frozen=True)
class RobotId:
    """Who this robot is: the runner's name ("home_2"), its team and its player number (1 = goalie)."""

    name: str = "home_1"
    team: str = "home"
    number: int = 1


@dataclass(frozen=True)
class BallBelief:
    """The robot's own ball estimate (from its camera, filtered), not the team's.

    ``seen_recently`` is the perception layer's verdict (e.g. seen in the last ~1 s);
    ``confidence`` 0..1 decays while unseen.  ``position_robot`` may still be set (predicted) when not
    seen recently; behaviors gate on ``seen_recently``/``confidence``.
    """

    seen_recently: bool = False
    confidence: float = 0.0
    position_robot: Vec2 | None = None
    position_field: Vec2 | None = None
    velocity_field: Vec2 = (0.0, 0.0)
    seconds_since_seen: float = math.inf
    seconds_still: float = 0.0  # how long the ball estimate has stayed at one spot (0: moving or unknown)

    @property
    def distance(self) -> float | None:
        """Range to the ball in metres (robot frame), or None if no estimate."""
        if self.position_robot is None:
            return None
        return math.hypot(*self.position_robot)

    @property
    def bearing(self) -> float | None:
        """Bearing to the ball in radians (robot frame, left positive), or None."""
        if self.position_robot is None:
            return None
        return math.atan2(self.position_robot[1], self.position_robot[0])


@dataclass(frozen=True)
class PoseBelief:
    """Self-localisation on the field (field frame); ``confidence`` 0..1 (0 = lost)."""

    x_field: float = 0.0
    y_field: float = 0.0
    yaw_field: float = 0.0
    confidence: float = 0.0

    @property
    def pose_field(self) -> Pose2:
        return (self.x_field, self.y_field, self.yaw_field)


@dataclass(frozen=True)
class GoalBelief:
    """Where the opponent goal is, as the robot believes it.

    ``source`` says where the numbers come from: "posts" (posts seen now, most trustworthy for a
    shot), "pose" (computed from the localisation), or "none" (no idea: bearing/distance None).
    ``left_post_robot``/``right_post_robot`` are set when that post is visible.
    """

    source: str = "none"
    bearing_robot: float | None = None  # to the goal centre, rad
    distance: float | None = None  # to the goal centre, m
    posts_visible: int = 0
    left_post_robot: Vec2 | None = None
    right_post_robot: Vec2 | None = None
    seconds_since_seen: float = math.inf  # since a post was last seen


@dataclass(frozen=True)
class Obstacle:
    """A robot seen nearby. ``team_is_mine`` is None when the jersey colour was not recognised."""

    position_robot: Vec2
    team_is_mine: bool | None = None
    radius: float = 0.15  # footprint radius, m

    @property
    def distance(self) -> float:
        return math.hypot(*self.position_robot)


@dataclass(frozen=True)
class GameInfo:
    """The game controller's state as this robot received it."""

    phase: str = "PLAYING"  # one of PHASES
    set_play: str = "NONE"  # "NONE", "KICK_OFF", "FREE_KICK", "CORNER_KICK", ...
    kicking_team_is_us: bool | None = None  # who has the kick-off / set play; None: nobody/unknown
    penalized: bool = False  # this robot is penalized (removed / must not move)
    penalty_seconds_remaining: float = 0.0
    seconds_remaining: float = 600.0  # in the half
    secondary_seconds_remaining: float = 0.0  # e.g. READY countdown, ball-free delay after kick-off
    first_half: bool = True
    score_us: int = 0
    score_them: int = 0


@dataclass(frozen=True)
class TeammateInfo:
    """The last message received from one teammate (see ``commands.TeamMessageOut``).

    ``age_s`` is now minus the message's send time; the team layer treats old messages as a
    missing robot.  ``time_to_ball_s`` is the teammate's own estimate (None: it does not see the
    ball), so every robot can rank the team from the same numbers.
    """

    name: str
    number: int
    pose_field: Pose2 = (0.0, 0.0, 0.0)
    pose_confidence: float = 0.0
    ball_field: Vec2 | None = None
    ball_confidence: float = 0.0
    time_to_ball_s: float | None = None
    role: str | None = None  # the role it claims (one of ROLES) or None
    fallen: bool = False
    penalized: bool = False
    age_s: float = 0.0


@dataclass(frozen=True)
class MotionInfo:
    """What the motion layer is doing (read-only mirror of its state)."""

    state: str = "standing"  # one of MOTION_STATES
    current_kick: str | None = None  # the kick being executed, if any
    last_kick_done: str | None = None  # the name of a kick that finished this tick
    can_kick: bool = True  # stable enough to start a kick now
    head_yaw: float = 0.0  # measured head pan, rad (left positive)
    head_pitch: float = 0.0  # measured head tilt, rad (positive looks down)

    @property
    def kick_done(self) -> bool:
        return self.last_kick_done is not None

    @property
    def fallen(self) -> bool:
        return self.state in ("fallen", "getting_up")


@dataclass(frozen=True)
class KickRegion:
    """Where the ball must be (robot frame, m) to use one kick, and where the ball then goes.

    Provided as data by the motion layer, so behaviors never hard-code kick geometry.
    ``direction_robot`` is the ball's travel direction (rad, robot frame); ``distance`` how far it
    typically travels (m).
    """

    name: str
    x_min: float
    x_max: float
    y_min: float
    y_max: float
    direction_robot: float = 0.0
    distance: float = 2.0

    def contains(self, ball_robot: Vec2, margin: float = 0.0) -> bool:
        """Whether a robot-frame ball position lies in the region shrunk by ``margin`` on each side."""
        x, y = ball_robot
        return self.x_min + margin <= x <= self.x_max - margin and self.y_min + margin <= y <= self.y_max - margin

    @property
    def centre_robot(self) -> Vec2:
        return (0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max))


@dataclass(frozen=True)
class FieldDims:
    """KidSize field geometry (rules 2025), metres. In a match, matches/ fills it from the pitch
    (robot_models.pitch, the one description: matches.robot.perceiver.field_dims); these defaults are
    that pitch's, for behaviours run on their own, and a test keeps them equal to it."""

    half_length: float = 4.5
    half_width: float = 3.0
    goal_half_width: float = 1.3
    goal_depth: float = 0.6
    goal_area_length: float = 1.0
    goal_area_half_width: float = 1.5
    penalty_area_length: float = 2.0
    penalty_area_half_width: float = 2.5
    penalty_mark_distance: float = 1.5  # from the goal line
    centre_circle_radius: float = 0.75
    ball_radius: float = 0.0725

    @property
    def opponent_goal_field(self) -> Vec2:
        return (self.half_length, 0.0)

    @property
    def own_goal_field(self) -> Vec2:
        return (-self.half_length, 0.0)


#: Kicks a robot has when the motion layer provides none (tests, oracle drills).  Behaviors must
#: read ``SoccerSensors.kicks``; this is only the snapshot's default.
DEFAULT_KICKS: tuple[KickRegion, ...] = (
    KickRegion("forward_left", 0.08, 0.22, 0.01, 0.10, 0.0, 2.5),
    KickRegion("forward_right", 0.08, 0.22, -0.10, -0.01, 0.0, 2.5),
    KickRegion("side_left", 0.00, 0.14, -0.02, 0.09, math.pi / 2, 1.2),
    KickRegion("side_right", 0.00, 0.14, -0.09, 0.02, -math.pi / 2, 1.2),
)


@dataclass(frozen=True)
class SoccerSensors(VirtualSensors):
    """One robot's virtual sensors at one tick (see the module docstring for frames)."""

    now: float = 0.0
    me: RobotId = field(default_factory=RobotId)
    ball: BallBelief = field(default_factory=BallBelief)
    pose: PoseBelief = field(default_factory=PoseBelief)
    goal: GoalBelief = field(default_factory=GoalBelief)
    obstacles: tuple[Obstacle, ...] = ()
    game: GameInfo = field(default_factory=GameInfo)
    team: tuple[TeammateInfo, ...] = ()  # teammates only, not this robot
    motion: MotionInfo = field(default_factory=MotionInfo)
    kicks: tuple[KickRegion, ...] = DEFAULT_KICKS
    field: FieldDims = field(default_factory=FieldDims)
