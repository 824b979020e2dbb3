"""A 2-D kinematic stand-in for the simulator, to close the loop in unit tests (test helper).

The robot integrates the gait command exactly; the ball is seen only inside the camera's 58 deg
horizontal field of view around the commanded head yaw and within 4.5 m, with ~5% range and
~2 deg bearing noise; a kick takes 0.6 s and moves the ball along the kick direction.  Field
frame as in behaviors.soccer.sensors (+x attacks).  Deterministic for a seed.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field

from behaviors.soccer import BallBelief, GameInfo, MotionInfo, Obstacle, PoseBelief, RobotId, SoccerSensors
from behaviors.soccer.geometry import field_to_robot, wrap

HALF_FOV = math.radians(29.0)


@dataclass
class KinematicWorld:
    seed: int
    robot: tuple[float, float, float] = (-2.0, 0.0, 0.0)
    ball: tuple[float, float] = (0.0, 0.0)
    obstacles: list[tuple[float, float]] = field(default_factory=list)
    range_noise: float = 0.05
    bearing_noise: float = math.radians(2.0)
    number: int = 2

    def __post_init__(self) -> None:
        self.rng = random.Random(self.seed)
        self.last_seen = -math.inf
        self.est: tuple[float, float] | None = None
        self.kick: str | None = None
        self.kick_until = 0.0
        self.kick_done: str | None = None
        self.kicks_made: list[str] = []
        self.head_yaw = 0.0
        self.min_obstacle_distance = math.inf

    def goal_scored(self) -> bool:
        return self.ball[0] > 4.5 and abs(self.ball[1]) < 1.3

    def sensors(self, now: float) -> SoccerSensors:
        rel = field_to_robot(self.robot, self.ball)
        d, b = math.hypot(*rel), math.atan2(rel[1], rel[0])
        visible = d < 4.5 and abs(wrap(b - self.head_yaw)) < HALF_FOV
        if visible:
            dn = d * (1.0 + self.rng.gauss(0.0, self.range_noise))
            bn = b + self.rng.gauss(0.0, self.bearing_noise)
            self.est = (dn * math.cos(bn), dn * math.sin(bn))
            self.last_seen = now
        elif self.est is not None:
            self.est = rel  # the filter's prediction from odometry
        since = now - self.last_seen
        ball = BallBelief(
            seen_recently=since < 1.0,
            confidence=max(0.0, 1.0 - since / 3.0),
            position_robot=self.est,
            position_field=None,
            seconds_since_seen=since,
        )
        obstacles = tuple(
            Obstacle(field_to_robot(self.robot, o), team_is_mine=False)
            for o in self.obstacles
            if math.hypot(*field_to_robot(self.robot, o)) < 3.0
        )
        motion = MotionInfo(
            state="kicking" if self.kick else "walking",
            current_kick=self.kick,
            last_kick_done=self.kick_done,
            head_yaw=self.head_yaw,
        )
        return SoccerSensors(
            now=now,
            me=RobotId(f"home_{self.number}", "home", self.number),
            ball=ball,
            pose=PoseBelief(*self.robot, confidence=0.9),
            obstacles=obstacles,
            game=GameInfo(phase="PLAYING"),
            motion=motion,
        )

    def step(self, cmd, now: float, dt: float) -> None:
        self.kick_done = None
        self.head_yaw = cmd.head.yaw
        if self.kick is not None:
            if now >= self.kick_until:
                self._release_kick()
            return
        if cmd.kick is not None:
            self.kick, self.kick_until = cmd.kick, now + 0.6
            return
        x, y, yaw = self.robot
        vx, vy, wz = cmd.gait
        c, s = math.cos(yaw), math.sin(yaw)
        self.robot = (x + (c * vx - s * vy) * dt, y + (s * vx + c * vy) * dt, wrap(yaw + wz * dt))
        rel = field_to_robot(self.robot, self.ball)
        if math.hypot(*rel) < 0.11:  # walking into the ball nudges it
            self.ball = (self.ball[0] + 0.05 * c, self.ball[1] + 0.05 * s)
        for o in self.obstacles:
            self.min_obstacle_distance = min(
                self.min_obstacle_distance, math.hypot(self.robot[0] - o[0], self.robot[1] - o[1])
            )

    def _release_kick(self) -> None:
        from behaviors.soccer.sensors import DEFAULT_KICKS

        k = next(k for k in DEFAULT_KICKS if k.name == self.kick)
        rel = field_to_robot(self.robot, self.ball)
        if k.contains(rel, -0.02):
            direction = self.robot[2] + k.direction_robot + self.rng.gauss(0.0, math.radians(4.0))
            dist = k.distance * (1.0 + self.rng.gauss(0.0, 0.1))
            self.ball = (self.ball[0] + dist * math.cos(direction), self.ball[1] + dist * math.sin(direction))
        self.kicks_made.append(self.kick)
        self.kick_done, self.kick = self.kick, None


def run(world: KinematicWorld, robot, seconds: float, dt: float = 0.05, until=None):
    """Tick robot and world; returns (time, list of commands)."""
    t, log = 0.0, []
    while t < seconds:
        cmd = robot.tick(world.sensors(t), t)
        log.append(cmd)
        world.step(cmd, t, dt)
        if until is not None and until(world):
            break
        t += dt
    return t, log
