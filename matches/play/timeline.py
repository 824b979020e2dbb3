"""A compact match timeline for reports: game state, ball possession and each robot's role, state
and status over time, sampled at a few Hz and run-length encoded, plus where the ball and each
robot were once a second.

result.json's per-robot statistics are totals; the HTML report (matches/report/) plots how they
came about. Runs are `[t, value]` pairs, a new pair only when the value changes, so a minute of
play costs a few hundred bytes per robot. Times are simulated seconds (never wall clock), so the
same seed gives the same timeline. Positions are in the simulator's fixed field frame (x toward the
goal the home team attacks in the first half): the teams change ends at half time, and result.json's
`halves` says which way each team attacked when (`FRAME`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

#: Samples per simulated second (the control loop runs at 100 Hz; a report needs far fewer).
TIMELINE_HZ = 5.0
#: The team of the nearest robot within this distance of the ball has possession; nobody otherwise.
POSSESSION_RADIUS_M = 0.5
#: Cumulative distance walked, and the ball's and every robot's field position, are sampled this
#: often (they change smoothly: no run-length code). The positions are what a reader needs to see
#: where play stalls (two Attackers at one ball, the ball by a touch line) without replaying.
DISTANCE_EVERY_S = 1.0
NO_POSSESSION = "none"
#: How to read ball_xy and robots.<name>.xy (kept in the timeline for a reader of result.json).
FRAME = "field frame, fixed: x toward the goal home attacks in half 1; halves[].attacks gives each half's ends"


@dataclass(frozen=True)
class RobotSample:
    """One robot at a sample time, as the runner sees it."""

    team: str
    role: str  # "-" before roles exist
    state: str  # the role behavior's control state (the video label's second line)
    status: str  # playing | fallen | penalized | removed
    xy: tuple[float, float]
    distance_m: float  # cumulative distance walked


@dataclass
class RunLengths:
    """A categorical signal as `[[t, value], ...]`: one pair per change."""

    runs: list[list] = field(default_factory=list)

    def add(self, t: float, value: str) -> None:
        if not self.runs or self.runs[-1][1] != value:
            self.runs.append([round(t, 2), value])


@dataclass
class _RobotTrack:
    team: str
    role: RunLengths = field(default_factory=RunLengths)
    state: RunLengths = field(default_factory=RunLengths)
    status: RunLengths = field(default_factory=RunLengths)
    distance_m: list[float] = field(default_factory=list)
    xy: list[list[float]] = field(default_factory=list)


def _cm(xy: tuple[float, float]) -> list[float]:
    return [round(float(xy[0]), 2), round(float(xy[1]), 2)]


def possession(
    ball_xy: tuple[float, float], robots: dict[str, RobotSample], radius: float = POSSESSION_RADIUS_M
) -> str:
    """The team of the robot on the field nearest to the ball, if within `radius`; else "none"."""
    best, team = radius, NO_POSSESSION
    for name in sorted(robots):  # sorted: ties go the same way every run
        r = robots[name]
        if r.status != "playing":
            continue
        d = math.hypot(r.xy[0] - ball_xy[0], r.xy[1] - ball_xy[1])
        if d < best:
            best, team = d, r.team
    return team


class MatchTimeline:
    """Fed by the runner every control tick; keeps a sample every 1/hz simulated seconds."""

    def __init__(self, hz: float = TIMELINE_HZ, distance_every_s: float = DISTANCE_EVERY_S):
        if hz <= 0 or distance_every_s <= 0:
            raise ValueError("timeline rates must be positive")
        self.hz = hz
        self.distance_every_s = distance_every_s
        self._samples = 0
        self._distance_samples = 0
        self.t_end = 0.0
        self.game = RunLengths()
        self.possession = RunLengths()
        self.ball_xy: list[list[float]] = []
        self.robots: dict[str, _RobotTrack] = {}

    def due(self, t: float) -> bool:
        """True when a sample is due at simulated time `t` (counted, so no drift over a long match)."""
        return t + 1e-9 >= self._samples / self.hz

    def sample(self, t: float, game: str, ball_xy: tuple[float, float], robots: dict[str, RobotSample]) -> None:
        self._samples = math.floor(t * self.hz + 1e-9) + 1
        self.t_end = round(t, 2)
        self.game.add(t, game)
        self.possession.add(t, possession(ball_xy, robots))
        take_distance = t + 1e-9 >= self._distance_samples * self.distance_every_s
        if take_distance:
            self._distance_samples = math.floor(t / self.distance_every_s + 1e-9) + 1
            self.ball_xy.append(_cm(ball_xy))
        for name, r in robots.items():
            track = self.robots.setdefault(name, _RobotTrack(r.team))
            track.role.add(t, r.role)
            track.state.add(t, r.state)
            track.status.add(t, r.status)
            if take_distance:
                track.distance_m.append(round(r.distance_m, 2))
                track.xy.append(_cm(r.xy))

    def as_dict(self) -> dict:
        return {
            "hz": self.hz,
            "t_end": self.t_end,
            "possession_radius_m": POSSESSION_RADIUS_M,
            "distance_every_s": self.distance_every_s,
            "xy_frame": FRAME,
            "game": list(self.game.runs),
            "possession": list(self.possession.runs),
            "ball_xy": list(self.ball_xy),
            "robots": {
                name: {
                    "team": tr.team,
                    "role": list(tr.role.runs),
                    "state": list(tr.state.runs),
                    "status": list(tr.status.runs),
                    "distance_m": list(tr.distance_m),
                    "xy": list(tr.xy),
                }
                for name, tr in self.robots.items()
            },
        }
