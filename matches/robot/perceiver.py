"""From a robot's perception to its virtual sensors.

`SoccerPerceiver` runs the robot's `perception.RobotPerception` (its camera, detectors and world
model) and fills `behaviors.soccer.SoccerSensors` from the world model's snapshot, the motion
state, the referee's broadcast and the team messages. Its mode is the world model's: `camera`
(the robot acts on what its head camera sees) or the explicitly named `oracle` / `noisy-oracle`.

Frames: perception works in the fixed world frame (x toward the goal away defends in half 1); behaviors
always attack +x, so for a team that attacks -x every field position is turned by a half turn on
the way in (and the runner turns beliefs back for the recording). At half time the teams change
ends: `change_ends` gives the perceiver its new side and restarts its localization at the pose the
robot was placed at, so the behaviors' frame turns with the team.
"""

from __future__ import annotations

from collections.abc import Iterable

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from behaviors.soccer.commands import TeamMessageOut
from behaviors.soccer.sensors import (
    BallBelief,
    FieldDims,
    GameInfo,
    GoalBelief,
    KickRegion,
    MotionInfo,
    Obstacle,
    PoseBelief,
    RobotId,
    SoccerSensors,
    TeammateInfo,
)
from gait import JOINTS
from gait.kicks import KICK_TYPES, KickType
from matches.arena.truth import WorldTruth
from matches.robot.agent import mirror_xy
from robot_models.pitch import mirror_pose
from robot_models.pitch import BallSpec, FieldSpec
from perception.ball_rest import BallRest
from perception.obstacle_memory import ObstacleMemory
from perception.opponent_goal import opponent_goal
from perception.mirror_check import SharedBall
from perception.world_model import Odometry, OracleTruth

_HEAD_YAW, _HEAD_PITCH = JOINTS.index("head_yaw"), JOINTS.index("head_pitch")
#: A ball seen within this long counts as "seen recently" for the behaviors.
SEEN_RECENTLY_S = 1.0


#: Median ball travel of each kick (m), measured by tests/benchmarks/bench_gait.py (docs/gait.md).
MEASURED_KICK_TRAVEL_M = {
    "forward_left": 1.0,
    "forward_right": 1.0,
    "forward_inner_left": 0.95,
    "forward_inner_right": 0.95,
    "side_left": 0.75,
    "side_right": 0.75,
}


def kick_regions(kinds: Iterable[KickType] | None = None) -> tuple[KickRegion, ...]:
    """A robot's kicks (the motion manager's `kicks`; None: the registry's) as behavior data:
    where the ball must be, where and how far it goes."""
    out = []
    for kind in KICK_TYPES.values() if kinds is None else kinds:
        r = kind.region
        out.append(
            KickRegion(
                kind.name,
                r.x_min,
                r.x_max,
                r.y_min,
                r.y_max,
                direction_robot=math.atan2(kind.direction[1], kind.direction[0]),
                distance=MEASURED_KICK_TRAVEL_M.get(kind.name, 0.5),
            )
        )
    return tuple(out)


KICKS = kick_regions()


@dataclass(frozen=True)
class PerceptionView:
    """What the agent reports about its beliefs this tick (world frame, for logs)."""

    snapshot: Any
    ball_field: tuple[float, float] | None  # in this team's field frame
    ball_confidence: float
    pose_field: tuple[float, float, float] | None
    camera_frame: Any = None
    head: tuple[float, float] = (0.0, 0.0)  # measured head yaw, pitch (encoders)


#: Referee phases the GameController does not broadcast, as a robot receives them: between the
#: halves the GameController is in INITIAL of the second half.
_BROADCAST_PHASE = {"HALF_TIME": "INITIAL"}


def _game_info(game: Any, team: str, robot: str) -> GameInfo:
    if game is None:
        return GameInfo()
    penalty_left = next((s for name, s in game.penalized if name == robot), 0.0)
    return GameInfo(
        phase=_BROADCAST_PHASE.get(game.phase.value, game.phase.value),
        set_play=game.set_play.value,
        kicking_team_is_us=None if game.kicking_team is None else game.kicking_team == team,
        penalized=game.is_penalized(robot),
        penalty_seconds_remaining=penalty_left,
        seconds_remaining=game.seconds_remaining,
        secondary_seconds_remaining=game.secondary_seconds_remaining,
        first_half=game.half == 1,
        score_us=game.score_of(team),
        score_them=sum(goals for name, goals in game.score if name != team),
    )


def _teammates(inbox: dict, now: float) -> tuple[TeammateInfo, ...]:
    out = []
    for _sender, msg in sorted(inbox.items()):
        p: TeamMessageOut = msg.payload
        out.append(
            TeammateInfo(
                name=p.name,
                number=p.number,
                pose_field=(p.pose_field[0], p.pose_field[1], p.pose_field[2]),
                pose_confidence=p.pose_confidence,
                ball_field=p.ball_field,
                ball_confidence=p.ball_confidence,
                time_to_ball_s=p.time_to_ball_s,
                role=p.role,
                fallen=p.fallen,
                penalized=p.penalized,
                age_s=max(0.0, now - msg.sent_at),
            )
        )
    return tuple(out)


def field_dims(pitch: FieldSpec, ball: BallSpec) -> FieldDims:
    """The behaviours' field dimensions, from the match's pitch (behaviors/ imports none of ours)."""
    return FieldDims(
        half_length=pitch.half_length,
        half_width=pitch.half_width,
        goal_half_width=pitch.goal_width / 2,
        goal_depth=pitch.goal_depth,
        goal_area_length=pitch.goal_area_depth,
        goal_area_half_width=pitch.goal_area_width / 2,
        penalty_area_length=pitch.penalty_area_depth,
        penalty_area_half_width=pitch.penalty_area_width / 2,
        penalty_mark_distance=pitch.penalty_mark_distance,
        centre_circle_radius=pitch.centre_circle_diameter / 2,
        ball_radius=ball.radius,
    )


class SoccerPerceiver:
    """Perception + virtual sensors for one soccer robot."""

    def __init__(self, perception: Any, side_sign: float, field: FieldDims, kicks: tuple[KickRegion, ...] = KICKS):
        """`kicks`: the robot's own (kick_regions of its motion manager's kicks)."""
        self.kicks = kicks
        self.perception = perception
        self.side_sign = side_sign
        self.field = field
        self.mode = perception.mode
        self._frame_shown: Any = None
        self.obstacles = ObstacleMemory()
        self.ball_rest = BallRest()

    def use_timer(self, timer: Any) -> None:
        self.perception.timer = timer if timer.enabled else None

    def prefetch_camera(self, data: Any, t: float) -> bool:
        return bool(self.perception.prefetch(data, t))

    def discard_camera_prefetch(self) -> None:
        self.perception.camera.discard_prefetch()

    def close(self) -> None:
        self.perception.close()

    def localization_events(self) -> dict[str, int] | None:
        """The camera robot's doubts about its own pose (RobotPerception); None in the oracle modes."""
        return self.perception.localization_events() if self.mode == "camera" else None

    def reset(self) -> None:
        """After the referee placed the robot: forget nearby robots and the ball's rest; localization
        re-converges from posts."""
        self.obstacles.reset()
        self.ball_rest.reset()

    def change_ends(self, side_sign: float, pose_world: tuple[float, float, float]) -> None:
        """Half time: the team now attacks toward `side_sign`; the robot stands at `pose_world`."""
        self.side_sign = side_sign
        self.perception.relocalize(pose_world)
        self.reset()

    def reentered(self, spots_world: list[tuple[float, float, float]]) -> None:
        """Back from a penalty at one of the rules' re-entry spots (world frame), not told which
        (the runner has already called `reset`)."""
        self.perception.relocalize_among(spots_world)

    def update(
        self,
        t: float,
        proprio: Any,
        odometry: tuple[float, float, float],
        data: Any,
        truth: WorldTruth | None,
        inbox: dict,
    ) -> PerceptionView:
        oracle = None
        if self.mode != "camera" and self.perception.camera.would_fire(t):  # read only when a frame is due
            oracle = self._oracle_truth(truth)
        if inbox:
            self.perception.world.fuse_teammates_ball(self._shared_balls(inbox, t))
        snap = self.perception.step(data, t, Odometry(*odometry), oracle=oracle, proprio=proprio)
        self.obstacles.move(*odometry)
        if snap.frame_processed:
            self.obstacles.observe(t, [(o.position[0], o.position[1], o.team, o.truncated) for o in snap.obstacles])
        self.obstacles.forget(t)
        frame = None
        last = self.perception.last_frame
        if self.mode == "camera" and last is not None and last is not self._frame_shown:
            self._frame_shown = last
            ball = last.ball
            circle = (ball.u, ball.v, ball.radius_px) if ball is not None else None
            posts = [(p.u, p.v) for p in last.goal.posts] if hasattr(last.goal, "posts") else []
            frame = (self.perception.last_image, circle, posts)
        ball_world = tuple(snap.ball.position_field) if snap.ball.confidence > 0 else None
        pose_world = (snap.pose.x, snap.pose.y, snap.pose.theta)
        return PerceptionView(
            snapshot=snap,
            ball_field=mirror_xy(ball_world, self.side_sign),
            ball_confidence=float(snap.ball.confidence),
            pose_field=mirror_pose(pose_world, self.side_sign),
            camera_frame=frame,
            head=(float(proprio.joint_pos[_HEAD_YAW]), float(proprio.joint_pos[_HEAD_PITCH])),
        )

    def _shared_balls(self, inbox: dict, now: float) -> list[SharedBall]:
        """The teammates' balls from their messages, in the world frame."""
        out = []
        for msg in inbox.values():
            p = msg.payload
            if p.ball_field is not None:  # which one has weight is the world model's to say
                x, y = np.asarray(mirror_xy(p.ball_field, self.side_sign), dtype=float)
                out.append(
                    SharedBall((float(x), float(y)), float(p.ball_confidence), now - msg.sent_at, p.role == "Goalie")
                )
        return out

    def _oracle_truth(self, truth: WorldTruth | None) -> OracleTruth:
        if truth is None:
            raise ValueError(
                f"perception mode {self.mode!r} needs simulator truth; the runner passes it only in the oracle modes"
            )
        me = self.perception.robot
        mine = truth.robots[me]
        others = tuple((r.x, r.y, name.split("_")[0]) for name, r in truth.robots.items() if name != me)
        return OracleTruth(
            robot_pose=(mine.x, mine.y, mine.yaw),
            ball_xy=truth.ball_xy,
            ball_velocity=truth.ball_velocity,
            obstacles=others,
        )

    def sensors(self, view: PerceptionView, agent: Any, game: Any, inbox: dict, now: float) -> SoccerSensors:
        snap = view.snapshot
        s = self.side_sign
        b = snap.ball
        has_ball = b.confidence > 0 and math.isfinite(b.time_since_seen)
        ball = BallBelief(
            seen_recently=bool(has_ball and b.time_since_seen <= SEEN_RECENTLY_S),
            confidence=float(b.confidence),
            position_robot=tuple(b.position_robot) if has_ball else None,
            position_field=view.ball_field if has_ball else None,
            velocity_field=(s * b.velocity_field[0], s * b.velocity_field[1]),
            seconds_since_seen=float(b.time_since_seen),
            seconds_still=self.ball_rest.update(
                view.ball_field if has_ball else None, now, (float(b.velocity_field[0]), float(b.velocity_field[1]))
            ),
        )
        pose_std = snap.pose.std_xy
        assert view.pose_field is not None  # this perceiver's update always believes a pose
        px, py, pyaw = view.pose_field
        pose = PoseBelief(px, py, pyaw, confidence=float(max(0.0, min(1.0, 1.0 - pose_std / 1.0))))
        goal = self._goal_belief(snap, pose)
        team = agent.team
        obstacles = tuple(
            Obstacle((o.x, o.y), team_is_mine=(o.team == team) if o.team in ("home", "away") else None)
            for o in self.obstacles.tracks
        )
        motion = agent.motion.state
        return SoccerSensors(
            now=now,
            me=RobotId(agent.name, team, agent.number),
            ball=ball,
            pose=pose,
            goal=goal,
            obstacles=obstacles,
            game=_game_info(game, team, agent.name),
            team=_teammates(inbox, now),
            motion=MotionInfo(
                state=motion.mode.value,
                current_kick=motion.kick,
                last_kick_done=motion.last_kick_done,
                can_kick=bool(motion.stable),
                head_yaw=view.head[0],
                head_pitch=view.head[1],
            ),
            kicks=self.kicks,
            field=self.field,
        )

    def _goal_belief(self, snap: Any, pose: PoseBelief) -> GoalBelief:
        g = opponent_goal(
            snap.goal, (pose.x_field, pose.y_field, pose.yaw_field), pose.confidence, self.field.half_length
        )
        return GoalBelief(
            source=g.source,
            bearing_robot=g.bearing_robot,
            distance=g.distance,
            posts_visible=g.posts_visible,
            left_post_robot=g.left_post_robot,
            right_post_robot=g.right_post_robot,
            seconds_since_seen=g.seconds_since_seen,
        )


class BlindPerceiver:
    """For robots that need no perception (the stand-still baseline): sees nothing, costs nothing."""

    mode = "none"

    def reset(self) -> None:
        """Nothing to forget."""

    def localization_events(self) -> None:
        """No localization."""

    def change_ends(self, side_sign: float, pose_world: tuple[float, float, float]) -> None:
        """Nothing to turn."""

    def reentered(self, spots_world: list[tuple[float, float, float]]) -> None:
        """Nothing to localize."""

    def update(self, t, proprio, odometry, data, truth, inbox) -> PerceptionView:
        return PerceptionView(snapshot=None, ball_field=None, ball_confidence=0.0, pose_field=None)

    def sensors(self, view, agent, game, inbox, now) -> None:
        return None

    def use_timer(self, timer: Any) -> None:
        """Nothing to time."""

    def prefetch_camera(self, data: Any, t: float) -> bool:
        return False

    def discard_camera_prefetch(self) -> None:
        """No camera."""

    def close(self) -> None:
        """Nothing open."""


@dataclass(frozen=True)
class _StandCommands:
    gait: tuple[float, float, float] = (0.0, 0.0, 0.0)
    head: tuple[float, float] = (0.0, 0.35)
    kick: str | None = None
    message: Any = None
    role: str | None = None
    result: Any = None


class StandStillBrain:
    """A team that stands still: the baseline a working team must beat."""

    def tick(self, sensors: Any, now: float) -> _StandCommands:
        return _StandCommands()
