"""The match runner: owns the world, the clock and every rate, and wires the layers together.

Rates: physics every `timestep` (2 ms), control (perception update, behaviors, gait) at
`control_hz`, head cameras at their own rate inside each agent's perceiver, team messages at the
bus rate, the referee at the control rate, video and recording at their own frame rates.

Faults are isolated per robot: an exception in a robot's pipeline removes that robot from the
field (logged in result.json and the recording) and the match goes on; a physics blow-up in one
robot puts that robot back on its feet at its re-entry spot.

result.json is rewritten atomically every few simulated seconds and at the end, so Ctrl-C, a
SIGTERM or even a kill leaves a valid partial result; the video is a fragmented MP4 for the same
reason.
"""

from __future__ import annotations

import logging
import math
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from typing import Any
from collections.abc import Callable

import mujoco
import numpy as np

from behaviors import render_text
from gait import JOINTS
from matches.robot.agent import AgentTick, RobotAgent
from robot_models.pitch import mirror_pose
from matches.arena import World
from matches.arena.truth import WorldTruth, read_truth
from matches.recording.broadcast import Scoreboard
from matches.play.halves import HalfLog, HalfStart
from matches.robot.messages import MessageBus, MessageConfig
from matches.play.play_figures import PlayTracker, play_figures
from matches.arena.physics_guard import StateCheckpoint, all_sane, is_blown_up, place_standing, robot_slices
from matches.play.profiler import NO_TIMER
from matches.referee import (
    FALLEN_PENALTY_REASON,
    EndsChanged,
    FallCounted,
    GamePhase,
    Goal,
    Penalty,
    PhaseChange,
    PlaceBall,
    PlaceRobot,
    Referee,
    RefereeConfig,
    Restart,
    RobotTruth,
)
from matches.play.results import write_json_atomic
from matches.play.stats import RobotStats, TeamContacts, TeamRoleMonitor, team_summary
from matches.play.timeline import MatchTimeline, RobotSample

log = logging.getLogger("hsm_soccer.match")


@dataclass(frozen=True)
class RunnerConfig:
    seconds: float = 60.0
    seed: int = 0
    control_hz: float = 100.0
    record_hz: float = 5.0
    checkpoint_every_s: float = 5.0
    referee: RefereeConfig = field(default_factory=RefereeConfig)
    messages: MessageConfig = field(default_factory=MessageConfig)
    progress: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.seconds) and self.seconds > 0):
            raise ValueError(f"--seconds must be a positive number, got {self.seconds}")
        if not (0 < self.control_hz <= 500):
            raise ValueError(f"control_hz must be in (0, 500], got {self.control_hz}")
        if self.record_hz <= 0:
            raise ValueError("record_hz must be positive")


@dataclass
class RobotSlot:
    """The match's view of one robot: its agent, its state slices and bookkeeping."""

    name: str
    team: str
    number: int
    agent: RobotAgent | None
    slices: Any
    trunk_body: int
    geoms: np.ndarray
    stats: RobotStats
    active: bool = True  # False once removed for a fault
    penalized: bool = False
    fallen: bool = False  # the referee's view, with hysteresis: down below 60 deg up, up again above 35 deg
    last_tick: AgentTick | None = None
    unrecorded_transitions: list[str] = field(default_factory=list)  # since the last rerun frame


class MatchRunner:
    """Runs one match on a built world with one agent per robot."""

    def __init__(
        self,
        world: World,
        agents: dict[str, RobotAgent],
        config: RunnerConfig,
        extra_result: dict | None = None,
        recorder: Any = None,
        truth_for_oracle: bool = False,
        stop_when: Callable[[MatchRunner], bool] | None = None,
        timer: Any = NO_TIMER,
        match_log: Any = None,
    ):
        self.world = world
        #: matches.recording.match_log.MatchLogWriter: positions and overlay text at its own rate.
        self.match_log = match_log
        #: Stage timing (matches.play.profiler.StageTimer) for `hsm-soccer bench`; NO_TIMER costs nothing.
        self.timer = timer
        for agent in agents.values():
            agent.use_timer(timer)
        self.model = world.model
        self.data = world.make_data()
        self.config = config
        self.extra_result = extra_result or {}
        self.recorder = recorder
        self.truth_for_oracle = truth_for_oracle
        self.stop_when = stop_when
        self._robot_pairs_touching: set[tuple[int, int]] = set()
        teams = tuple(t.name for t in world.config.teams)
        if len(teams) == 1:  # a drill: a phantom opponent keeps the referee's two-team rules
            teams = (teams[0], "away" if teams[0] != "away" else "home")
        self.referee = Referee(teams, config.referee, world.config.field, world.config.ball)
        self.standing_qpos = world.initial_qpos()
        self.sole_height = {t.name: t.description.standing_sole_height() for t in world.config.teams}
        self.slots: dict[str, RobotSlot] = {}
        geom_body_names = [self.model.body(self.model.geom_bodyid[g]).name for g in range(self.model.ngeom)]
        for team in world.config.teams:
            for r in team.robots:
                name = f"{team.name}_{r.number}"
                prefix = name + "/"
                geoms = np.array([g for g, b in enumerate(geom_body_names) if b.startswith(prefix)])
                self.slots[name] = RobotSlot(
                    name=name,
                    team=team.name,
                    number=r.number,
                    agent=agents.get(name),
                    slices=robot_slices(self.model, prefix),
                    trunk_body=self.model.body(prefix + "trunk").id,
                    geoms=geoms,
                    stats=RobotStats(name, team.name),
                )
        self.ball_geom = self.model.geom("ball").id
        self.ball_body = self.model.body("ball").id
        self.ball_qpos = self.model.jnt_qposadr[self.model.joint("ball_root").id]
        self.ball_qvel = self.model.jnt_dofadr[self.model.joint("ball_root").id]
        self._trunk_bodies = {name: slot.trunk_body for name, slot in self.slots.items()}
        self._geom_owner = np.full(self.model.ngeom, -1)
        self._names = list(self.slots)
        for i, slot in enumerate(self.slots.values()):
            self._geom_owner[slot.geoms] = i
        self.buses = {
            t.name: MessageBus(
                tuple(f"{t.name}_{r.number}" for r in t.robots), config.messages, seed=config.seed * 1000 + k
            )
            for k, t in enumerate(world.config.teams)
        }
        self.role_monitors = {t.name: TeamRoleMonitor(t.name) for t in world.config.teams}
        self.team_contacts = {t.name: TeamContacts() for t in world.config.teams}
        self.events: list[dict] = []
        self.goals: list[dict] = []
        self.play = PlayTracker(world.config.field, world.config.ball.radius)
        self.fallen_penalties = {t.name: 0 for t in world.config.teams}
        self._ball_placed = False  # the referee placed the ball this tick (for the play figures)
        self.timeline = MatchTimeline()  # role/state/possession over time, for the HTML report
        #: Where each robot started, in its team's own frame (x toward the goal it attacks): at half
        #: time it is carried to the same pose on its new side.
        self.start_poses = {
            f"{t.name}_{r.number}": mirror_pose((r.x, r.y, r.yaw), self.referee.attacking_sign(t.name))
            for t in world.config.teams
            for r in t.robots
        }
        self.half_log = HalfLog(self.referee.teams)
        self._begin_half(0.0)
        self.checkpoint = StateCheckpoint(self.model)
        self._stop = False
        self._interrupted: str | None = None
        self.wall_start = time.perf_counter()
        self.result_path: str | None = None

    # ---- control ---------------------------------------------------------------------------------

    def request_stop(self, reason: str) -> None:
        self._stop = True
        self._interrupted = reason

    def _event(self, t: float, kind: str, **fields: Any) -> None:
        entry = {"t": round(t, 3), "kind": kind, **fields}
        self.events.append(entry)
        if self.recorder is not None:
            self.recorder.log_event(t, f"{kind}: {fields}", level="WARN" if kind == "fault" else "INFO")
        log.info("t=%.2f %s %s", t, kind, fields)

    def _truth(self) -> WorldTruth:
        """Ground truth for the referee, the stats and (only in oracle mode) the perceivers."""
        return read_truth(self.data, self._trunk_bodies, self.ball_body, self.ball_qvel)

    def _fault(self, slot: RobotSlot, t: float, what: str, exc: BaseException | None = None) -> None:
        detail = f"{type(exc).__name__}: {exc}" if exc else ""
        slot.stats.faults.append(f"t={t:.2f} {what} {detail}".strip())
        self._event(t, "fault", robot=slot.name, what=what, error=detail)
        if exc is not None:
            log.debug("".join(traceback.format_exception(exc)))

    def _remove_for_fault(self, slot: RobotSlot, t: float) -> None:
        """Takes a faulty robot off the field for good: it stands beside the touch line, inert."""
        slot.active = False
        slot.stats.removed = True
        k = self._names.index(slot.name)
        x = -4.0 + 0.6 * k
        self.place_robot(slot, x, -(3.0 + 0.8), math.pi / 2)
        self._hold_standing(slot)

    def _hold_standing(self, slot: RobotSlot) -> None:
        """An inert robot keeps its standing pose on its position servos."""
        if slot.agent is None:
            return
        team = next(t for t in self.world.config.teams if t.name == slot.team)
        pose = team.description.standing_pose()
        slot.agent.io.write(self.data, np.array([pose[j] for j in JOINTS]))

    def _control_tick(self, t: float, dt: float) -> None:
        timer = self.timer
        # Head cameras due now start rendering (on the rig's thread). Robots whose frame is being
        # drawn run last, so that the frame is drawn while the others run: robots of one tick do
        # not depend on each other (they read the tick's start state and messages delivered before).
        waiting: list[tuple[str, RobotSlot]] = []
        order: list[tuple[str, RobotSlot]] = []
        with timer.stage("perception.render"):
            for item in self.slots.items():
                slot = item[1]
                drawing = slot.active and slot.agent is not None and slot.agent.prefetch_camera(self.data, t)
                (waiting if drawing else order).append(item)
        order += waiting
        with timer.stage("referee/stats"):
            truth = self._truth()
            view = self.referee.view(t)
            for bus in self.buses.values():
                bus.deliver(t)
        sane = all_sane(self.data)
        for name, slot in order:
            if not slot.active or slot.agent is None:
                continue
            if not sane and is_blown_up(self.data, slot.slices):
                self._fault(slot, t, "physics blow-up: robot reset on its feet")
                self._reset_robot(slot)
                continue
            try:
                tick = slot.agent.control_tick(
                    self.data,
                    t,
                    view,
                    self.buses[slot.team].latest(name),
                    truth if self.truth_for_oracle else None,
                )
                with timer.stage("gait"):
                    slot.agent.io.write(self.data, tick.targets)
            except Exception as exc:  # one robot's fault must not lose the match
                self._fault(slot, t, "exception in the robot's pipeline: robot removed", exc)
                self._remove_for_fault(slot, t)
                continue
            slot.last_tick = tick
            if tick.decided:
                slot.stats.on_behavior_tick(
                    t,
                    tick.behavior_cpu_s,
                    tick.active_behaviors,
                    slot.agent.total_behaviors,
                    tick.hsm_result.transitions if tick.hsm_result is not None else (),
                )
            if self.recorder is not None and tick.transitions:
                slot.unrecorded_transitions.extend(f"t={t:.2f} {line}" for line in tick.transitions)
            if self.recorder is not None and tick.camera_frame is not None:
                # Every frame is offered as it is taken; the recorder's camera policy keeps some.
                with timer.stage("logging"):
                    image, circle, posts = tick.camera_frame
                    self.recorder.log_camera(t, name, image, circle, posts)
            bus = self.buses[slot.team]
            if tick.message is not None and bus.due(name, t):
                bus.send(name, t, tick.message)
        with timer.stage("referee/stats"):
            contacts = self._referee_tick(t, truth)
            self._stats_tick(t, dt, truth, contacts)

    def place_robot(self, slot: RobotSlot, x: float, y: float, yaw: float) -> None:
        """Sets the robot down standing at (x, y, yaw), world frame, at rest. Its agent is told
        nothing here: each caller tells it what a real robot would know. Call
        `after_placements` once the tick's placements are done."""
        place_standing(self.model, self.data, slot.slices, self.standing_qpos, x, y, yaw, self.sole_height[slot.team])

    def after_placements(self) -> None:
        """The world after robots were moved: its derived quantities, and camera frames afresh
        (those requested this tick show the world before the move)."""
        mujoco.mj_forward(self.model, self.data)
        for slot in self.slots.values():
            if slot.agent is not None:
                slot.agent.discard_camera_prefetch()

    def _reset_robot(self, slot: RobotSlot) -> None:
        # On the touch line of its own half, where a reset robot re-enters.
        x = -self.referee.attacking_sign(slot.team) * self.world.config.field.half_length * 2 / 3
        y = self.world.config.field.half_width * (1.0 if slot.number % 2 else -1.0)
        self.place_robot(slot, x, y, -math.copysign(math.pi / 2, y))
        if slot.agent is not None:
            slot.agent.reset_after_placement()
        self.after_placements()

    def _referee_tick(self, t: float, truth: WorldTruth) -> tuple[set[str], set[tuple[int, int]]] | None:
        """Runs the referee on this tick's truth and applies what it decides. Returns the contact
        pass it made (for the stats tick), or None when it moved anything, so that the stats
        see the contacts after the placement."""
        for name, slot in self.slots.items():
            up = truth.robots[name].up
            slot.fallen = up < 0.8 if slot.fallen else up < 0.5
        robots = [
            RobotTruth(name, slot.team, truth.robots[name].x, truth.robots[name].y, fallen=slot.fallen)
            for name, slot in self.slots.items()
            if slot.active
        ]
        contacts = self._contacts()
        out = self.referee.update(t, truth.ball, robots, sorted(contacts[0]))
        for ev in out.events:
            if isinstance(ev, Goal):
                self.goals.append({"t": round(ev.t, 3), "team": ev.team, "scorer": ev.scorer, "half": ev.half})
                self._event(t, "goal", team=ev.team, scorer=ev.scorer, score=dict(self.referee.score))
            elif isinstance(ev, FallCounted):
                self.slots[ev.robot].stats.falls += 1
                self._event(t, "fall", robot=ev.robot)
            elif isinstance(ev, Penalty):
                self.slots[ev.robot].penalized = True
                if ev.reason == FALLEN_PENALTY_REASON:
                    team = self.slots[ev.robot].team
                    self.fallen_penalties[team] = self.fallen_penalties.get(team, 0) + 1
                self._event(t, "penalty", robot=ev.robot, reason=ev.reason, seconds=ev.seconds)
            elif isinstance(ev, Restart):
                self._event(t, "restart", set_play=ev.kind.value, team=ev.team, x=ev.x, y=ev.y)
            elif isinstance(ev, PhaseChange):
                self._event(t, "phase", phase=ev.phase.value, half=ev.half)
            elif isinstance(ev, EndsChanged):
                self._event(t, "ends_changed", half=ev.half, plus_x_team=ev.plus_x_team)
                self._change_ends(t)
        for p in out.placements:
            if isinstance(p, PlaceBall):
                self._ball_placed = True
                self.data.qpos[self.ball_qpos : self.ball_qpos + 3] = [p.x, p.y, self.world.config.ball.radius]
                self.data.qpos[self.ball_qpos + 3 : self.ball_qpos + 7] = [1, 0, 0, 0]
                self.data.qvel[self.ball_qvel : self.ball_qvel + 6] = 0
            elif isinstance(p, PlaceRobot):
                slot = self.slots[p.robot]
                self.place_robot(slot, p.x, p.y, p.yaw)
                slot.penalized = p.penalized
                if slot.agent is not None:
                    slot.agent.reset_after_placement()
                    if not p.penalized:  # back from a penalty: it knows the rules' spots, not which
                        sign = self.referee.attacking_sign(slot.team)
                        spots = self.world.config.field.penalty_reentry_spots()
                        slot.agent.reentered([mirror_pose(spot, sign) for spot in spots])
        if out.placements:
            mujoco.mj_forward(self.model, self.data)
            return None
        return contacts

    def _begin_half(self, t: float) -> None:
        ref = self.referee
        self.half_log.begin(
            HalfStart(
                ref.half,
                t,
                {team: ref.attacking_sign(team) for team in ref.teams},
                ref.kicking_team,
                dict(self.play.shots),
            )
        )

    def _change_ends(self, t: float) -> None:
        """Half time: every robot still in the match is carried to its slot on its new side, and
        told which way it attacks now; team messages of the old ends are dropped."""
        self._begin_half(t)
        for bus in self.buses.values():
            bus.clear()
        for name, slot in self.slots.items():
            if not slot.active:
                continue
            sign = self.referee.attacking_sign(slot.team)
            pose = mirror_pose(self.start_poses[name], sign)
            self.place_robot(slot, *pose)
            slot.penalized = slot.fallen = False
            if slot.agent is not None:
                slot.agent.change_ends(sign, pose)
        mujoco.mj_forward(self.model, self.data)

    def _contacts(self) -> tuple[set[str], set[tuple[int, int]]]:
        """One pass over MuJoCo's contacts: the robots touching the ball (names), and the pairs of
        robots (indices into the slot order) whose geoms touch now."""
        n = self.data.ncon
        if n == 0:
            return set(), set()
        geoms = self.data.contact.geom[:n]
        owner, ball = self._geom_owner, self.ball_geom
        touching, pairs = set(), set()
        # Python ints: cheaper to loop over than numpy rows
        for (ga, gb), (a, b) in zip(geoms.tolist(), owner[geoms].tolist()):
            if a >= 0 and b >= 0:
                if a != b:
                    pairs.add((min(a, b), max(a, b)))
            elif ga == ball and b >= 0:
                touching.add(self._names[b])
            elif gb == ball and a >= 0:
                touching.add(self._names[a])
        return touching, pairs

    def _stats_tick(
        self, t: float, dt: float, truth: WorldTruth, contacts: tuple[set[str], set[tuple[int, int]]] | None = None
    ) -> None:
        touching, pairs = contacts if contacts is not None else self._contacts()
        for a, b in pairs - self._robot_pairs_touching:
            for k in (a, b):
                self.slots[self._names[k]].stats.robot_contacts += 1
            ta, tb = self.slots[self._names[a]].team, self.slots[self._names[b]].team
            if ta == tb:
                self.team_contacts[ta].teammates += 1
            else:
                for team in (ta, tb):
                    self.team_contacts[team].opponents += 1
        self._robot_pairs_touching = pairs
        roles: dict[str, list[str]] = {team: [] for team in self.role_monitors}
        for name, slot in self.slots.items():
            tick = slot.last_tick
            x, y = truth.robots[name].x, truth.robots[name].y
            slot.stats.on_tick(
                t,
                dt,
                (x, y),
                tick.role if tick else None,
                tick.states if tick else {},
                name in touching,
                bool(tick and tick.kick_started),
            )
            if slot.active and not slot.penalized and tick and tick.role:
                roles[slot.team].append(tick.role)
        playing = self.referee.phase == GamePhase.PLAYING
        if playing:
            for team, monitor in self.role_monitors.items():
                monitor.on_tick(t, roles[team])
        kicks = [
            (name, slot.team, self.referee.attacking_sign(slot.team))
            for name, slot in self.slots.items()
            if slot.last_tick is not None and slot.last_tick.kick_started
        ]
        self.play.on_tick(
            t, dt, playing, truth.ball_xy, truth.ball_velocity, touching, kicks, self._ball_placed, truth.ball_spin
        )
        self._ball_placed = False
        if self.timeline.due(t):
            self._timeline_sample(t, truth)

    def _timeline_sample(self, t: float, truth: WorldTruth) -> None:
        view = self.referee.view(t)
        game = view.phase.value + (f" {view.set_play.value}" if view.set_play.value != "NONE" else "")
        robots = {}
        for name, slot in self.slots.items():
            tick = slot.last_tick
            status = (
                "removed"
                if not slot.active
                else "penalized"
                if slot.penalized
                else "fallen"
                if slot.fallen
                else "playing"
            )
            state = tick.label.partition("\n")[2] if tick else ""
            robots[name] = RobotSample(
                slot.team,
                (tick.role if tick else None) or "-",
                state or "-",
                status,
                (truth.robots[name].x, truth.robots[name].y),
                slot.stats.distance_walked_m,
            )
        self.timeline.sample(t, game, truth.ball_xy, robots)

    # ---- the loop ---------------------------------------------------------------------------------

    def labels(self) -> dict[str, str]:
        out = {}
        for name, slot in self.slots.items():
            if not slot.active:
                out[name] = "removed"
            elif slot.penalized:
                out[name] = "penalized"
            else:
                out[name] = slot.last_tick.label if slot.last_tick else ""
        return out

    def beliefs(self) -> dict[str, list[float | None]]:
        """Each robot's world-model estimates in the world frame, for the broadcast's overlay:
        [ball x, ball y, ball confidence, pose x, pose y, pose yaw], None where it has none."""
        out: dict[str, list[float | None]] = {}
        for name, slot in self.slots.items():
            tick = slot.last_tick
            if tick is None or not slot.active:
                continue
            ball, pose = tick.belief_ball_world, tick.belief_pose_world
            ball_part: list[float | None] = (
                [round(float(ball[0]), 3), round(float(ball[1]), 3), round(float(tick.belief_ball_confidence), 2)]
                if ball is not None
                else [None, None, None]
            )
            pose_part: list[float | None] = (
                [round(float(pose[0]), 3), round(float(pose[1]), 3), round(float(pose[2]), 3)]
                if pose is not None
                else [None, None, None]
            )
            out[name] = ball_part + pose_part
        return out

    def scoreboard(self, t: float) -> Scoreboard:
        """What the broadcast's score bug shows at `t`."""
        view = self.referee.view(t)
        first = self.referee.teams[0]
        (home, home_goals), (away, away_goals) = view.score  # the referee's two teams, in order
        return Scoreboard(
            teams=(home, away),
            score=(home_goals, away_goals),
            phase=view.phase.value,
            set_play=view.set_play.value if view.set_play.value != "NONE" else "",
            half=view.half,
            clock_s=view.seconds_remaining,
            sim_t=t,
            first_attacks="+x" if self.referee.attacking_sign(first) > 0 else "-x",
        )

    def header(self, t: float) -> str:
        return self.scoreboard(t).text()

    def run(self, result_path: str | None = None) -> dict:
        self.result_path = result_path
        cfg = self.config
        dt = self.model.opt.timestep
        steps_per_control = max(1, round(1.0 / (cfg.control_hz * dt)))
        control_dt = steps_per_control * dt
        next_record = 0.0
        next_checkpoint = cfg.checkpoint_every_s
        total_ticks = int(math.ceil(cfg.seconds / control_dt))
        previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            signal.signal(signal.SIGINT, lambda *_: self.request_stop("interrupted (SIGINT)"))
            signal.signal(signal.SIGTERM, lambda *_: self.request_stop("terminated (SIGTERM)"))
        except ValueError:  # not the main thread: no signal handling
            pass
        timer = self.timer
        if self.recorder is not None:
            with timer.stage("logging"):
                self.recorder.log_field(self.model, self.data)
        try:
            for tick_index in range(total_ticks):
                if self._stop or self.referee.phase == GamePhase.FINISHED:
                    break
                if self.stop_when is not None and self.stop_when(self):
                    break
                t = self.data.time
                self._control_tick(t, control_dt)
                self.checkpoint.save(self.data)
                with timer.stage("physics"):
                    for _ in range(steps_per_control):
                        mujoco.mj_step(self.model, self.data)
                if self.data.time < self.checkpoint.time:  # MuJoCo reset the whole model
                    self._recover_from_reset(t)
                t = self.data.time
                if self.match_log is not None and self.match_log.due(t):
                    with timer.stage("match log"):
                        self.match_log.add(t, self.data.qpos, self.scoreboard(t), self.labels(), self.beliefs())
                if self.recorder is not None and t >= next_record:
                    with timer.stage("logging"):
                        self._record(t)
                    next_record += 1.0 / cfg.record_hz
                if t >= next_checkpoint and result_path:
                    with timer.stage("results"):
                        write_json_atomic(result_path, self.result(partial=True))
                    next_checkpoint += cfg.checkpoint_every_s
                if cfg.progress and tick_index % 20 == 0:
                    _progress(t, cfg.seconds, self.header(t))
        finally:
            for s, handler in previous.items():
                try:
                    signal.signal(s, handler)
                except (ValueError, TypeError):
                    pass
            if cfg.progress:
                sys.stderr.write("\n")
        result = self.result(partial=self._interrupted is not None)
        if result_path:
            write_json_atomic(result_path, result)
        return result

    def _recover_from_reset(self, t: float) -> None:
        self.checkpoint.restore(self.data)
        worst = max(
            (s for s in self.slots.values() if s.active),
            key=lambda s: float(np.max(np.abs(np.nan_to_num(self.data.qvel[s.slices.qvel], nan=1e9)))),
            default=None,
        )
        if worst is not None:
            self._fault(worst, t, "physics instability: MuJoCo reset undone, robot reset on its feet")
            self._reset_robot(worst)

    def _record(self, t: float) -> None:
        rec = self.recorder
        rec.log_truth(t, self.model, self.data, self.labels())
        for name, slot in self.slots.items():
            tick = slot.last_tick
            if tick is None:
                continue
            rec.log_belief(t, name, tick.belief_ball_world, tick.belief_pose_world, tick.belief_ball_confidence)
            rec.log_commands(t, name, tick.gait, tick.kick)
            text = render_text(tick.hsm_result) if tick.hsm_result is not None else ""
            rec.log_hsm(t, name, text, slot.unrecorded_transitions)
            slot.unrecorded_transitions = []

    # ---- results ----------------------------------------------------------------------------------

    def result(self, partial: bool) -> dict:
        sim = float(self.data.time)
        wall = time.perf_counter() - self.wall_start
        minutes = sim / 60.0
        robots = {name: slot.stats.as_dict(minutes) for name, slot in self.slots.items()}
        for name, slot in self.slots.items():
            events = slot.agent.perceiver.localization_events() if slot.agent is not None else None
            if events is not None:
                robots[name]["localization"] = events
        teams = {
            team: {
                "longest_double_attacker_s": round(m.longest_double_attacker_s, 3),
                **team_summary(
                    [s.stats for s in self.slots.values() if s.team == team], self.team_contacts[team], minutes
                ),
            }
            for team, m in self.role_monitors.items()
        }
        return {
            "score": dict(self.referee.score),
            "goals": list(self.goals),
            "shot_events": list(self.play.shot_events),
            "halves": self.half_log.as_list(list(self.goals), dict(self.play.shots), sim),
            "play": play_figures(
                self.play, dict(self.referee.score), list(robots.values()), teams, self.fallen_penalties
            ),
            "robots": robots,
            "teams": teams,
            "events": list(self.events),
            "timeline": self.timeline.as_dict(),
            "final_phase": self.referee.phase.value,
            "sim_seconds": round(sim, 3),
            "wall_seconds": round(wall, 3),
            "real_time_factor": round(sim / wall, 3) if wall > 0 else None,
            "seed": self.config.seed,
            "partial": partial,
            "interrupted": self._interrupted,
            **self.extra_result,
        }


def _progress(t: float, total: float, header: str) -> None:
    if not sys.stderr.isatty():
        return
    width = 30
    done = int(width * min(1.0, t / total))
    sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {t:5.1f}/{total:.0f}s  {header[:60]}")
    sys.stderr.flush()
