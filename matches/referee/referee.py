"""A game controller that follows the KidSize rules, as pure logic over ground truth.

The referee is the only code that reads the simulator's truth about the ball and robots on the
match side; it answers with events (goals, falls, penalties, restarts) and with placements (move
the ball, remove or return a robot) that the match runner carries out. It imports no MuJoCo, so
its rules are tested with plain numbers (tests/matches/referee/test_referee.py).

Rules implemented (RoboCup Humanoid KidSize 2025, virtual-league where they differ):
- INITIAL -> READY (walk to formation) -> SET (ball on the centre spot) -> PLAYING -> ... -> FINISHED;
  with two halves, PLAYING -> HALF_TIME (`half_time_seconds`) -> READY -> SET -> PLAYING of half 2.
- A goal when the whole ball is past the goal line, between the posts and under the crossbar;
  counted once, then READY with kick-off for the conceding team. No goal directly from a kick-off
  (only the kicker touched the ball): a goal kick instead.
- The ball is in play once it moves 5 cm or 10 s after the kick-off signal.
- Ball out over a touch line: throw-in for the other team where it left. Over a goal line (no goal):
  corner kick if the defenders touched it last, goal kick otherwise.
- Dropped ball when the ball moves less than 5 cm in `stuck_seconds` of play.
- A fall is counted each time a robot goes down; a robot down for 20 s gets a 10 s removal penalty
  and re-enters on the touch line level with its own penalty mark.
- Two halves; the clock runs in PLAYING. Teams change ends at half time: `attacking_sign` flips for
  both teams when HALF_TIME begins (an `EndsChanged` event says so), and everything that reads it
  follows (goal crediting, goal kicks, penalty re-entry, the runner's formations and shots). The
  field frame of the simulator stays fixed; only which team attacks +x changes. The second half's
  kick-off goes to the team that did not kick off the first; penalties still running at the end of
  a half are lifted (the robots are placed for the second half during the break).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robot_models.pitch import BallSpec, FieldSpec, mirror_pose

from .game_state import GamePhase, GameStateView, SetPlay


#: The reason a removal penalty for a robot that did not get up gives (the play figures count them).
FALLEN_PENALTY_REASON = "fallen for 20 s"


@dataclass(frozen=True)
class RefereeConfig:
    half_seconds: float = 600.0
    halves: int = 2
    ready_seconds: float = 45.0
    set_seconds: float = 5.0
    #: The break between the halves (the rules' 5 minutes); the robots stand and are re-placed.
    half_time_seconds: float = 300.0
    kickoff_free_seconds: float = 10.0  # ball in play this long after the signal, moved or not
    ball_moved_in_play_m: float = 0.05
    set_play_seconds: float = 10.0  # opponents keep 0.75 m away this long
    stuck_seconds: float = 120.0
    fallen_penalty_after_seconds: float = 20.0
    removal_seconds: float = 10.0
    #: m: a ball put back into play is placed this far from every robot's trunk, slid along its
    #: line from where it left (placed into a robot's feet, it went out again at once: five
    #: throw-ins in one second).
    placement_clearance_m: float = 0.35
    #: Drills start in PLAYING with the ball free (no READY/SET, no kick-off restrictions).
    start_playing: bool = False
    #: A half's first READY (robots walking in from the touch line) lasts up to this long; 0:
    #: `ready_seconds`, as every READY after a goal.
    entry_ready_seconds: float = 0.0
    #: That READY ends early once every robot is on the field (0.3 m in from the touch lines)
    #: and none has moved more than `still_radius_m` for this long: the robots stand in their
    #: positions, and a simulation need not wait out the clock. 0: never.
    entry_ready_still_seconds: float = 0.0
    still_radius_m: float = 0.05

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"RefereeConfig.{name} must be a non-negative number, got {value!r}")
        if self.halves not in (1, 2):
            raise ValueError(f"RefereeConfig.halves must be 1 or 2, got {self.halves}")
        if self.half_seconds <= 0:
            raise ValueError("RefereeConfig.half_seconds must be positive")


@dataclass(frozen=True)
class RobotTruth:
    name: str
    team: str
    x: float
    y: float
    fallen: bool


# ---- what the referee says ---------------------------------------------------------------------


@dataclass(frozen=True)
class Goal:
    t: float
    team: str  # the team credited
    scorer: str | None  # last robot to touch the ball (may be an own goal)
    half: int = 1


@dataclass(frozen=True)
class Restart:
    t: float
    kind: SetPlay
    team: str | None
    x: float
    y: float


@dataclass(frozen=True)
class FallCounted:
    t: float
    robot: str


@dataclass(frozen=True)
class Penalty:
    t: float
    robot: str
    reason: str
    seconds: float


@dataclass(frozen=True)
class PhaseChange:
    t: float
    phase: GamePhase
    half: int


@dataclass(frozen=True)
class EndsChanged:
    """Half time: the teams change ends. `plus_x_team` attacks the goal at +x from now on; the
    runner re-places the robots on their new sides and tells each robot which side it attacks."""

    t: float
    half: int
    plus_x_team: str


@dataclass(frozen=True)
class PlaceBall:
    x: float
    y: float


@dataclass(frozen=True)
class PlaceRobot:
    """The referee moves a robot: off the field for a removal penalty (`penalized`), or back on
    when it is over. The runner stands it up at (x, y, yaw) either way."""

    robot: str
    x: float
    y: float
    yaw: float
    penalized: bool


@dataclass
class RefereeOutput:
    events: list = field(default_factory=list)
    placements: list = field(default_factory=list)


@dataclass
class _RobotRecord:
    team: str
    fallen_since: float | None = None
    falls: int = 0
    penalized_until: float | None = None


class Referee:
    """Call `update` once per control tick with the truth; read `view()` for the robots."""

    def __init__(
        self,
        teams: tuple[str, ...],
        config: RefereeConfig = RefereeConfig(),
        field: FieldSpec = FieldSpec(),
        ball: BallSpec = BallSpec(),
        first_kickoff: str | None = None,
    ):
        if len(teams) != 2 or teams[0] == teams[1]:
            raise ValueError(f"a match needs two differently named teams, got {teams!r}")
        self.teams = teams
        self.config = config
        self.field = field
        self.ball_radius = ball.radius
        self.score = {t: 0 for t in teams}
        self.half = 1
        self.phase = GamePhase.INITIAL
        self.set_play = SetPlay.NONE
        self.kicking_team: str | None = first_kickoff or teams[0]
        self.first_kickoff = self.kicking_team
        self._phase_since = 0.0
        self._set_play_since = 0.0
        self._clock = 0.0  # seconds played in this half
        self._last_t: float | None = None
        self._ball_in_play = False
        self._kickoff_spot = (0.0, 0.0)
        self._robot_xy: list[tuple[float, float]] = []
        self._touched_since_kickoff: set[str] = set()
        self._kicker: str | None = None
        self._last_touch: str | None = None
        self._stuck_anchor: tuple[float, float, float] | None = None  # x, y, since
        self._robots: dict[str, _RobotRecord] = {}
        self.goals: list[Goal] = []
        self._ends_changed = False  # True in the second half: teams[1] attacks +x
        self._entry_ready = False  # this READY is a half's first, robots walking in
        self._still: tuple[float, list[tuple[float, float]]] | None = None  # since, robots' xy then

    # ---- queries -----------------------------------------------------------------------------

    def attacking_sign(self, team: str) -> float:
        """+1 if `team` attacks the goal at +x: the first team in the first half, the second team
        after the teams changed ends at half time."""
        first = 1.0 if team == self.teams[0] else -1.0
        return -first if self._ends_changed else first

    def plus_x_team(self) -> str:
        """The team that attacks the goal at +x now."""
        return self.teams[0] if self.attacking_sign(self.teams[0]) > 0 else self.teams[1]

    def defending(self, x: float) -> str:
        """The team whose own goal is at the end of the field where `x` lies."""
        plus = self.plus_x_team()
        return self.other(plus) if x > 0 else plus

    def other(self, team: str) -> str:
        return self.teams[1] if team == self.teams[0] else self.teams[0]

    def falls(self, robot: str) -> int:
        rec = self._robots.get(robot)
        return rec.falls if rec else 0

    def view(self, t: float) -> GameStateView:
        cfg = self.config
        if self.phase == GamePhase.READY:
            secondary = self._ready_limit() - (t - self._phase_since)
        elif self.phase == GamePhase.SET:
            secondary = cfg.set_seconds - (t - self._phase_since)
        elif self.phase == GamePhase.HALF_TIME:
            secondary = cfg.half_time_seconds - (t - self._phase_since)
        elif self.set_play != SetPlay.NONE:
            secondary = cfg.set_play_seconds - (t - self._set_play_since)
        else:
            secondary = 0.0
        penalized = tuple(
            (name, max(0.0, rec.penalized_until - t))
            for name, rec in sorted(self._robots.items())
            if rec.penalized_until is not None
        )
        return GameStateView(
            phase=self.phase,
            set_play=self.set_play,
            kicking_team=self.kicking_team,
            score=tuple((team, self.score[team]) for team in self.teams),
            half=self.half,
            seconds_remaining=max(0.0, cfg.half_seconds - self._clock),
            secondary_seconds_remaining=max(0.0, secondary),
            ball_in_play=self._ball_in_play,
            penalized=penalized,
        )

    # ---- the rules -----------------------------------------------------------------------------

    def update(
        self, t: float, ball_xyz: tuple[float, float, float], robots: list[RobotTruth], touches: list[str]
    ) -> RefereeOutput:
        out = RefereeOutput()
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        for r in robots:
            self._robots.setdefault(r.name, _RobotRecord(team=r.team))
        self._robot_xy = [(r.x, r.y) for r in robots]
        if touches:
            self._last_touch = touches[-1]
            self._touched_since_kickoff.update(touches)
            if self._kicker is None:
                self._kicker = touches[0]
        if self.phase == GamePhase.INITIAL and self.config.start_playing:
            self._enter(GamePhase.PLAYING, t, out)
            self._start_play(t, ball_xyz)
            self.set_play, self.kicking_team, self._ball_in_play = SetPlay.NONE, None, True
        elif self.phase == GamePhase.INITIAL:
            self._enter(GamePhase.READY, t, out)
            self._entry_ready = self.config.entry_ready_seconds > 0
        elif self.phase == GamePhase.HALF_TIME and t - self._phase_since >= self.config.half_time_seconds:
            self._enter(GamePhase.READY, t, out)
            self._entry_ready = self.config.entry_ready_seconds > 0
        elif self.phase == GamePhase.READY and self._ready_over(t):
            self._entry_ready = False
            self._enter(GamePhase.SET, t, out)
            out.placements.append(PlaceBall(*self._kickoff_spot))
        elif self.phase == GamePhase.SET and t - self._phase_since >= self.config.set_seconds:
            self._enter(GamePhase.PLAYING, t, out)
            self._start_play(t, ball_xyz)
        elif self.phase == GamePhase.PLAYING:
            self._clock += dt
            self._play(t, ball_xyz, touches, out)
        if self.phase not in (GamePhase.INITIAL, GamePhase.HALF_TIME, GamePhase.FINISHED):
            self._robot_rules(t, robots, ball_xyz, out)
        return out

    def _ready_limit(self) -> float:
        return self.config.entry_ready_seconds if self._entry_ready else self.config.ready_seconds

    def _ready_over(self, t: float) -> bool:
        """READY's time is up, or (the entry READY) every robot has stood still long enough."""
        cfg = self.config
        if t - self._phase_since >= self._ready_limit():
            return True
        if not self._entry_ready or cfg.entry_ready_still_seconds <= 0:
            return False
        xy = self._robot_xy
        inside = self.field.half_width - cfg.still_radius_m - 0.25  # off the touch line they came from
        if any(abs(y) > inside or abs(x) > self.field.half_length for x, y in xy):
            self._still = None
            return False
        if (
            self._still is None
            or len(xy) != len(self._still[1])
            or any(math.hypot(x - x0, y - y0) > cfg.still_radius_m for (x, y), (x0, y0) in zip(xy, self._still[1]))
        ):
            self._still = (t, list(xy))
            return False
        return t - self._still[0] >= cfg.entry_ready_still_seconds

    def _enter(self, phase: GamePhase, t: float, out: RefereeOutput) -> None:
        self.phase = phase
        self._phase_since = t
        if phase in (GamePhase.READY, GamePhase.SET):
            self.set_play = SetPlay.KICK_OFF
        out.events.append(PhaseChange(t, phase, self.half))

    def _start_play(self, t: float, ball_xyz) -> None:
        self._ball_in_play = False
        self._set_play_since = t
        self._touched_since_kickoff = set()
        self._kicker = None
        self._stuck_anchor = (ball_xyz[0], ball_xyz[1], t)

    def _play(self, t: float, ball_xyz, touches: list[str], out: RefereeOutput) -> None:
        cfg, f = self.config, self.field
        bx, by, bz = ball_xyz
        if not self._ball_in_play:
            moved = math.hypot(bx - self._kickoff_spot[0], by - self._kickoff_spot[1])
            if moved >= cfg.ball_moved_in_play_m or t - self._set_play_since >= cfg.kickoff_free_seconds:
                self._ball_in_play = True
        if self.set_play != SetPlay.NONE and t - self._set_play_since >= cfg.set_play_seconds:
            self.set_play = SetPlay.NONE
            self.kicking_team = None
        if self._clock >= cfg.half_seconds:
            self._end_half(t, out)
            return
        r = self.ball_radius
        if abs(bx) > f.half_length + r:
            defending = self.defending(bx)
            attacking = self.other(defending)
            if abs(by) < f.goal_width / 2 - r and bz < f.goal_height - r:
                self._goal(t, attacking, defending, out)
            else:
                self._goal_line_out(t, bx, by, attacking, defending, out)
            return
        if abs(by) > f.half_width + r:
            last_team = self._team_of(self._last_touch)
            team = self.other(last_team) if last_team else None
            x = max(-f.half_length + 0.5, min(f.half_length - 0.5, bx))
            y = math.copysign(f.half_width, by)
            self._restart(t, SetPlay.THROW_IN, team, x, y, out)
            return
        ax, ay, since = self._stuck_anchor or (bx, by, t)
        if math.hypot(bx - ax, by - ay) >= cfg.ball_moved_in_play_m:
            self._stuck_anchor = (bx, by, t)
        elif t - since >= cfg.stuck_seconds:
            x = max(-f.half_length + 0.5, min(f.half_length - 0.5, bx))
            y = max(-f.half_width + 0.5, min(f.half_width - 0.5, by))
            self._restart(t, SetPlay.DROPPED_BALL, None, x, y, out)

    def _team_of(self, robot: str | None) -> str | None:
        if robot is None:
            return None
        rec = self._robots.get(robot)
        return rec.team if rec else None

    def _goal(self, t: float, attacking: str, defending: str, out: RefereeOutput) -> None:
        direct_from_kickoff = (
            self.set_play == SetPlay.KICK_OFF
            and self.kicking_team == attacking
            and len(self._touched_since_kickoff) <= 1
        )
        if direct_from_kickoff:
            self._goal_kick(t, defending, out)
            return
        self.score[attacking] += 1
        goal = Goal(t=t, team=attacking, scorer=self._last_touch, half=self.half)
        self.goals.append(goal)
        out.events.append(goal)
        self.kicking_team = defending
        self._enter(GamePhase.READY, t, out)

    def _goal_line_out(
        self, t: float, bx: float, by: float, attacking: str, defending: str, out: RefereeOutput
    ) -> None:
        if self._team_of(self._last_touch) == defending:
            x = math.copysign(self.field.half_length, bx)
            y = math.copysign(self.field.half_width, by)
            self._restart(t, SetPlay.CORNER_KICK, attacking, x, y, out)
        else:
            self._goal_kick(t, defending, out, by)

    def _goal_kick(self, t: float, defending: str, out: RefereeOutput, by: float = 0.0) -> None:
        f = self.field
        own_goal_x = -self.attacking_sign(defending) * f.half_length
        x = own_goal_x + self.attacking_sign(defending) * f.goal_area_depth
        y = math.copysign(f.goal_area_width / 2, by) if by else 0.0
        self._restart(t, SetPlay.GOAL_KICK, defending, x, y, out)

    def _clear_spot(self, x: float, y: float, along: tuple[float, float]) -> tuple[float, float]:
        """The point nearest (x, y) along the unit direction ``along`` that keeps
        ``placement_clearance_m`` from every robot, within the field; (x, y) if none does."""
        f, clear = self.field, self.config.placement_clearance_m
        for k in range(41):
            step = 0.1 * ((k + 1) // 2) * (1 if k % 2 else -1)
            px = max(-f.half_length, min(f.half_length, x + step * along[0]))
            py = max(-f.half_width, min(f.half_width, y + step * along[1]))
            if all(math.hypot(px - rx, py - ry) >= clear for rx, ry in self._robot_xy):
                return px, py
        return x, y

    def _restart(self, t: float, kind: SetPlay, team: str | None, x: float, y: float, out: RefereeOutput) -> None:
        along = (0.0, 1.0) if kind == SetPlay.GOAL_KICK else (1.0, 0.0)  # along its line
        x, y = self._clear_spot(x, y, along)
        self.set_play = kind
        self.kicking_team = team
        self._set_play_since = t
        self._stuck_anchor = (x, y, t)
        self._touched_since_kickoff = set()
        out.events.append(Restart(t, kind, team, x, y))
        out.placements.append(PlaceBall(x, y))

    def _end_half(self, t: float, out: RefereeOutput) -> None:
        if self.half < self.config.halves:
            self._change_ends(t, out)
        else:
            self._enter(GamePhase.FINISHED, t, out)
            self.set_play = SetPlay.NONE

    def _change_ends(self, t: float, out: RefereeOutput) -> None:
        """Half time: the next half's clock, kick-off and ends; the break starts with the ball on
        the centre spot and no penalty running (the robots are placed anew)."""
        self.half += 1
        self._clock = 0.0
        self._ends_changed = not self._ends_changed
        self.kicking_team = self.other(self.first_kickoff)
        self._ball_in_play = False
        for rec in self._robots.values():
            rec.penalized_until = rec.fallen_since = None
        self._enter(GamePhase.HALF_TIME, t, out)
        self.set_play = SetPlay.NONE
        out.events.append(EndsChanged(t, self.half, self.plus_x_team()))
        out.placements.append(PlaceBall(*self._kickoff_spot))

    def _robot_rules(self, t: float, robots: list[RobotTruth], ball_xyz, out: RefereeOutput) -> None:
        f = self.field
        for r in robots:
            rec = self._robots[r.name]
            if rec.penalized_until is not None:
                if t >= rec.penalized_until:
                    rec.penalized_until = None
                    rec.fallen_since = None
                    sign = self.attacking_sign(r.team)
                    spots = [mirror_pose(spot, sign) for spot in f.penalty_reentry_spots()]
                    # the touch line farther from the ball (+y when level with it)
                    x, y, yaw = max(spots, key=lambda s: (abs(s[1] - ball_xyz[1]), s[1]))
                    out.placements.append(PlaceRobot(r.name, x, y, yaw, penalized=False))
                continue
            if r.fallen:
                if rec.fallen_since is None:
                    rec.fallen_since = t
                    rec.falls += 1
                    out.events.append(FallCounted(t, r.name))
                elif t - rec.fallen_since >= self.config.fallen_penalty_after_seconds:
                    self.penalize(t, r.name, FALLEN_PENALTY_REASON, out, r.x, r.y)
            else:
                rec.fallen_since = None

    def penalize(self, t: float, robot: str, reason: str, out: RefereeOutput, x: float = 0.0, y: float = 0.0) -> None:
        """A removal penalty: the robot leaves the field for `removal_seconds`."""
        rec = self._robots[robot]
        rec.penalized_until = t + self.config.removal_seconds
        rec.fallen_since = None
        side = 1.0 if y >= 0 else -1.0
        out.events.append(Penalty(t, robot, reason, self.config.removal_seconds))
        out.placements.append(
            PlaceRobot(robot, x, side * (self.field.half_width + 0.7), -side * math.pi / 2, penalized=True)
        )
