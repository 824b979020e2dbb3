"""Whether a match played soccer: goals, shots, kicks, falls, contacts and idle ball, per 10 minutes
of PLAYING, so that a 2-minute regression match and a 20-minute game compare.

`PlayTracker` is fed once per control tick by the runner from the truth (the ball, who touches it)
and the robots' own outputs (who started a kick); `play_figures` turns it and the per-robot and
per-team counts into result.json's `play` section. Tournament and ablation summaries average
these per-match figures with 95 % intervals.

A kick's *gain* is how far it moved the ball toward the goal its team attacks: from the kick's
start until ``KICK_GAIN_S`` later, or until another robot touches the ball or the referee places
it. A kick whose gain is below ``-KICK_BACK_M`` went *back*, toward the kicker's own goal. The
mean gain per kick and the share of kicks that went back say whether kicks move play forward.
A kick still being measured when the match ends is not counted.

A *shot* is a kick whose ball path crosses the attacked goal line between the posts: while the
kicker is the last robot to have touched the ball, the ball's straight rolling path (its stopping
distance from the rolling deceleration below) reaches the goal mouth, or the ball crosses it. The
path starts from the speed the ball will roll at once it stops sliding, not from the speed it
leaves the foot with: a ball struck without spin keeps 60 % of it, so its path is a third as long.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robot_models.pitch import SHELL_INERTIA_RATIO, FieldSpec

#: Seconds of PLAYING one rate is given per: a KidSize half.
RATE_SECONDS = 600.0
#: A ball nobody has touched for this long is idle.
IDLE_AFTER_S = 30.0
#: Rolling deceleration of the ball (m/s^2): the arena's ball, rolling friction 0.0068, stops from
#: 2 m/s in about 4 m (docs/world.md). A shot's path is the distance it rolls before it stops,
#: with a tenth added for the spread of that figure.
BALL_DECELERATION = 0.5
PATH_MARGIN = 1.1
#: A kick's ball path is judged from its start until this long after it (the kick motion is up to
#: 3.5 s, the ball rolls a few seconds more); another robot's touch or a restart ends it sooner.
SHOT_WINDOW_S = 6.0
#: Below this speed the ball is not rolling anywhere.
ROLLING_SPEED = 0.1
#: A kick's gain is measured this long after it starts: the ball is struck about 1.25 s into
#: the kick and a 1 m kick rolls for about 2 s.
KICK_GAIN_S = 4.0
#: A kick that moved the ball this far toward the kicker's own goal went back.
KICK_BACK_M = 0.2


def per_ten_minutes(count: float, playing_s: float) -> float | None:
    """A count as a rate per 10 minutes of PLAYING (None before any play)."""
    return round(count * RATE_SECONDS / playing_s, 3) if playing_s > 0 else None


@dataclass
class _Kick:
    robot: str
    team: str
    attack_sign: float  # +1: the team attacks the goal at +x
    until: float


def rolling_velocity(vel: tuple[float, float], spin: tuple[float, float, float], radius: float) -> tuple[float, float]:
    """The ball's velocity (world xy) once it rolls without slipping, from its velocity and its
    angular velocity (world frame, rad/s) now; a ball rolling already keeps its velocity.

    The ball is a hollow shell, I = k m r^2 (`SHELL_INERTIA_RATIO`). A struck ball slides until
    ground friction has matched its spin to its speed; its angular momentum about the contact
    point is kept, so it then rolls at (v + k r (w x z)) / (1 + k)."""
    k = SHELL_INERTIA_RATIO
    return ((vel[0] + k * radius * spin[1]) / (1.0 + k), (vel[1] - k * radius * spin[0]) / (1.0 + k))


def path_reaches_goal(
    x: float, y: float, vx: float, vy: float, attack_sign: float, spec: FieldSpec, ball_radius: float
) -> bool:
    """The ball at (x, y) rolling (not sliding) at (vx, vy) crosses the goal line at
    x = attack_sign * half_length between the posts before it stops."""
    line = attack_sign * spec.half_length
    if abs(x) > spec.half_length and x * attack_sign > 0:  # already over the line
        return abs(y) < spec.goal_width / 2 - ball_radius
    v = math.hypot(vx, vy)
    if v < ROLLING_SPEED or vx * attack_sign <= 0:
        return False
    s = (line - x) / vx  # time-like parameter: the line is reached at (x, y) + s * (vx, vy)
    cross_y = y + s * vy
    if abs(cross_y) >= spec.goal_width / 2:
        return False
    path = PATH_MARGIN * v * v / (2.0 * BALL_DECELERATION)
    return s * v <= path


@dataclass
class _Gain:
    robot: str
    attack_sign: float
    start_x: float
    until: float


@dataclass
class PlayTracker:
    """Shots, idle ball and PLAYING time, tick by tick."""

    spec: FieldSpec
    ball_radius: float
    playing_s: float = 0.0
    idle_s: float = 0.0
    shots: dict[str, int] = field(default_factory=dict)
    #: Each shot as it was counted: {"t", "team", "robot"} (result.json "shot_events", highlights).
    shot_events: list[dict] = field(default_factory=list)
    #: Each finished kick's gain (m toward the goal its team attacks), in order.
    kick_gains: list[float] = field(default_factory=list)
    _kicks: list[_Kick] = field(default_factory=list)
    _gains: list[_Gain] = field(default_factory=list)
    _last_ball: tuple[float, float] | None = None
    _last_touch_t: float | None = None
    _last_toucher: str | None = None

    def on_tick(
        self,
        t: float,
        dt: float,
        playing: bool,
        ball: tuple[float, float],
        ball_vel: tuple[float, float],
        touching: set[str],
        kicks_started: list[tuple[str, str, float]],
        restarted: bool,
        ball_spin: tuple[float, float, float] | None = None,
    ) -> None:
        """`kicks_started`: (robot, team, attack sign) of each kick that began this tick;
        `restarted`: the referee placed the ball this tick (a goal, an out, a dropped ball);
        `ball_spin`: the ball's angular velocity (world frame), None for a ball known to roll."""
        self._track_gains(t, ball, touching, kicks_started, restarted)
        if touching:
            self._last_touch_t = t
            self._last_toucher = sorted(touching)[-1] if self._last_toucher not in touching else self._last_toucher
        for robot, team, sign in kicks_started:
            self.shots.setdefault(team, 0)
            self._kicks = [k for k in self._kicks if k.robot != robot]
            self._kicks.append(_Kick(robot, team, sign, t + SHOT_WINDOW_S))
        if restarted:
            self._kicks.clear()
        if playing:
            if self._last_touch_t is None:
                self._last_touch_t = t  # play starts: the clock for an idle ball starts with it
            self.playing_s += dt
            if t - self._last_touch_t > IDLE_AFTER_S:
                self.idle_s += dt
        if not self._kicks:
            return
        roll = ball_vel if ball_spin is None else rolling_velocity(ball_vel, ball_spin, self.ball_radius)
        kept = []
        for k in self._kicks:
            if t > k.until or (touching and k.robot not in touching):
                continue  # its time is up, or another robot touched the ball
            if self._last_toucher == k.robot and path_reaches_goal(
                ball[0], ball[1], roll[0], roll[1], k.attack_sign, self.spec, self.ball_radius
            ):
                self.shots[k.team] = self.shots.get(k.team, 0) + 1
                self.shot_events.append({"t": round(t, 3), "team": k.team, "robot": k.robot})
                continue
            kept.append(k)
        self._kicks = kept

    def _track_gains(
        self,
        t: float,
        ball: tuple[float, float],
        touching: set[str],
        kicks_started: list[tuple[str, str, float]],
        restarted: bool,
    ) -> None:
        """Ends the gains of kicks whose time is up, whose ball another robot touched, or whose ball
        the referee placed (at the ball's last position before the placement), then starts new ones."""
        last = self._last_ball if restarted and self._last_ball is not None else ball
        open_gains = []
        for g in self._gains:
            if restarted or t >= g.until or (touching and g.robot not in touching):
                self.kick_gains.append(g.attack_sign * (last[0] - g.start_x))
            else:
                open_gains.append(g)
        self._gains = open_gains
        for robot, _team, sign in kicks_started:
            self._gains = [g for g in self._gains if g.robot != robot]
            self._gains.append(_Gain(robot, sign, ball[0], t + KICK_GAIN_S))
        self._last_ball = ball


def play_figures(
    tracker: PlayTracker,
    goals: dict[str, int],
    robots: list[dict],
    teams: dict[str, dict],
    fallen_penalties: dict[str, int],
) -> dict:
    """result.json's `play`: counts and rates per 10 minutes of PLAYING.

    `robots`: per-robot dicts with `team`, `falls`, `kicks`; `teams`: per-team dicts with
    `robot_contacts_teammates` and `robot_contacts_opponents` (as in result.json).
    """
    p = tracker.playing_s
    n_robots = max(1, len(robots))
    falls = sum(r["falls"] for r in robots)
    kicks = sum(r["kicks"] for r in robots)
    goals_total = sum(goals.values())
    shots_total = sum(tracker.shots.values())
    teammate = sum(t["robot_contacts_teammates"] for t in teams.values())
    # An opponent pair is counted in both teams' figures: once here.
    opponent = sum(t["robot_contacts_opponents"] for t in teams.values()) / 2
    per_team = {}
    for team, t in teams.items():
        members = [r for r in robots if r["team"] == team]
        m = max(1, len(members))
        per_team[team] = {
            "goals": goals.get(team, 0),
            "shots": tracker.shots.get(team, 0),
            "goals_per_10min": per_ten_minutes(goals.get(team, 0), p),
            "shots_per_10min": per_ten_minutes(tracker.shots.get(team, 0), p),
            "kicks_per_robot_per_10min": per_ten_minutes(sum(r["kicks"] for r in members) / m, p),
            "falls_per_robot_per_10min": per_ten_minutes(sum(r["falls"] for r in members) / m, p),
            "fallen_penalties": fallen_penalties.get(team, 0),
            "teammate_contacts_per_10min": per_ten_minutes(t["robot_contacts_teammates"], p),
            "opponent_contacts_per_10min": per_ten_minutes(t["robot_contacts_opponents"], p),
        }
    return {
        "playing_seconds": round(p, 2),
        "rates_per": f"{RATE_SECONDS:g} s of PLAYING",
        "goals": goals_total,
        "goals_per_10min": per_ten_minutes(goals_total, p),
        "shots": shots_total,
        "shots_per_10min": per_ten_minutes(shots_total, p),
        "kicks_per_robot_per_10min": per_ten_minutes(kicks / n_robots, p),
        "falls_per_robot_per_10min": per_ten_minutes(falls / n_robots, p),
        "fallen_penalties": sum(fallen_penalties.values()),
        "teammate_contacts_per_team_per_10min": per_ten_minutes(teammate / max(1, len(teams)), p),
        "opponent_contacts_per_10min": per_ten_minutes(opponent, p),
        "idle_ball_share": round(tracker.idle_s / p, 4) if p > 0 else None,
        "ball_gain_per_kick_m": _mean(tracker.kick_gains),
        "kicks_back_share": _mean([1.0 if g < -KICK_BACK_M else 0.0 for g in tracker.kick_gains]),
        "teams": per_team,
    }


def _mean(values: list[float]) -> float | None:
    return round(sum(values) / len(values), 3) if values else None


#: The per-match figures of `play` that tournament and ablation summaries average (key: label).
SUMMARY_FIGURES = {
    "goals_per_10min": "goals (both teams) per 10 min",
    "shots_per_10min": "shots (both teams) per 10 min",
    "kicks_per_robot_per_10min": "kicks per robot per 10 min",
    "falls_per_robot_per_10min": "falls per robot per 10 min",
    "fallen_penalties": "fallen-for-20-s penalties per match",
    "teammate_contacts_per_team_per_10min": "teammate contacts per team per 10 min",
    "opponent_contacts_per_10min": "opponent contacts per 10 min",
    "idle_ball_share": "idle-ball share of PLAYING",
    "ball_gain_per_kick_m": "ball gain toward the attacked goal per kick",
    "kicks_back_share": "share of kicks that sent the ball back",
}
#: Units of the figures that are not a rate per 10 minutes of PLAYING.
PLAY_UNITS = {
    "fallen_penalties": "penalties",
    "idle_ball_share": "share",
    "ball_gain_per_kick_m": "m",
    "kicks_back_share": "share",
}
