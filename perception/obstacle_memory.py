"""Short-term memory of robots seen nearby, carried along by the robot's own odometry.

The head camera sees 58 degrees at a time and the head sweeps, so a robot just ahead is out of view
most of the time. Obstacle avoidance needs it anyway: each track keeps its robot-frame position,
moved by odometry every tick and corrected whenever the camera sees it again, and is forgotten after
`memory_s` unseen. Detections closer than `merge_radius`, or along one bearing, are one robot (a jersey seen in pieces).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ObstacleMemoryConfig:
    memory_s: float = 3.0
    merge_radius: float = 0.3  # m: detections this close are the same robot ...
    merge_bearing: float = 0.12  # rad: ... and so are detections along one bearing (a robot's feet,
    # jersey and cap project to different ground ranges); the nearest range is kept
    smoothing: float = 0.5  # weight of a new detection against the track

    def __post_init__(self) -> None:
        if self.memory_s <= 0 or self.merge_radius <= 0 or not 0 < self.smoothing <= 1:
            raise ValueError("ObstacleMemoryConfig needs memory_s > 0, merge_radius > 0, 0 < smoothing <= 1")


@dataclass
class ObstacleTrack:
    x: float
    y: float
    team: str
    last_seen: float
    truncated: bool = False

    @property
    def distance(self) -> float:
        return math.hypot(self.x, self.y)

    @property
    def bearing(self) -> float:
        return math.atan2(self.y, self.x)


class ObstacleMemory:
    def __init__(self, config: ObstacleMemoryConfig = ObstacleMemoryConfig()):
        self.config = config
        self.tracks: list[ObstacleTrack] = []

    def move(self, dx: float, dy: float, dtheta: float) -> None:
        """The robot moved by (dx, dy, dtheta) in its previous frame: re-express every track."""
        if not (dx or dy or dtheta):
            return
        c, s = math.cos(dtheta), math.sin(dtheta)
        for t in self.tracks:
            px, py = t.x - dx, t.y - dy
            t.x, t.y = c * px + s * py, -s * px + c * py

    def observe(self, now: float, detections: list[tuple[float, float, str, bool]]) -> None:
        """Robot-frame detections (x, y, team, truncated) from one camera frame."""
        merged: list[list] = []
        for x, y, team, truncated in detections:
            for m in merged:
                same_bearing = (
                    abs(math.remainder(math.atan2(m[1], m[0]) - math.atan2(y, x), math.tau)) < self.config.merge_bearing
                )
                close = math.hypot(m[0] - x, m[1] - y) < self.config.merge_radius
                if m[2] == team and (close or same_bearing):
                    if math.hypot(x, y) < math.hypot(m[0], m[1]):  # keep the nearer estimate
                        m[0], m[1] = x, y
                    break
            else:
                merged.append([x, y, team, truncated])
        w = self.config.smoothing
        for x, y, team, truncated in merged:
            best = min(self.tracks, key=lambda t: math.hypot(t.x - x, t.y - y), default=None)
            if best is not None and math.hypot(best.x - x, best.y - y) < self.config.merge_radius * 2:
                best.x, best.y = (1 - w) * best.x + w * x, (1 - w) * best.y + w * y
                best.team, best.last_seen, best.truncated = team, now, truncated
            else:
                self.tracks.append(ObstacleTrack(x, y, team, now, truncated))

    def forget(self, now: float) -> None:
        self.tracks = [t for t in self.tracks if now - t.last_seen <= self.config.memory_s]

    def reset(self) -> None:
        self.tracks = []
