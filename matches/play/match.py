"""Assembles and runs one match: world, agents, referee, video and recording, result.json.

    result = run_match(MatchSetup(seconds=60, seed=1, out_dir="out/match"))

Everything a match needs is in `MatchSetup`; the CLI (`hsm-soccer match`) only parses into it.
A drill is a match with fewer robots and a scripted start (see matches/drills/soccer.py).
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field, replace
from typing import Any
from collections.abc import Callable

import numpy as np

from behaviors.soccer import build_soccer_robot
from gait import MotionManager, reset_placo_random
from matches.robot.agent import Brain, Perceiver, RobotAgent
from matches.arena import RobotPlacement, TeamSetup, World, WorldConfig, build_world, kickoff_formation, touchline_entry
from matches.robot.messages import MessageConfig
from robot_models.sensor_models import SENSOR_STREAM, OnRobotSensors
from matches.robot.perceiver import BlindPerceiver, SoccerPerceiver, StandStillBrain, field_dims, kick_regions
from matches.play.profiler import NO_TIMER
from matches.recording.camera_policy import DEFAULT_CAMERA_POLICY, camera_policy
from matches.recording.live import LiveConfig
from matches.referee import RefereeConfig
from robot_models.robot_io import RobotIO
from matches.play.runner import MatchRunner, RunnerConfig
from matches.play.team_file import TeamFile

PERCEPTION_MODES = ("camera", "oracle", "noisy-oracle")


#: A match with `half_seconds` runs until FINISHED; the simulated time is capped at the planned
#: phases plus this many extra kick-offs (READY + SET after a goal) per half, so a hung match ends.
EXTRA_KICKOFFS_PER_HALF = 20
ENTRY_MODES = ("formation", "touchline")
#: s: an entry READY ends once every robot has stood still on the field this long.
ENTRY_STILL_SECONDS = 2.0


@dataclass(frozen=True)
class MatchSetup:
    #: Simulated seconds of a match whose halves share it evenly (READY and SET included), as
    #: `--seconds` for one half. Not used when `half_seconds` is given.
    seconds: float = 60.0
    seed: int = 0
    out_dir: str | None = None
    perception: str = "camera"
    video: bool = False
    #: The video (match.mp4, rendered from the match log): frames per second and camera
    #: (matches/recording/replay.py: follow, wide, robot:NAME, head:NAME).
    video_fps: int = 25
    video_camera: str = "follow"
    #: After a match with goals, a clip of each from the log (DIR/highlights/goal_N.mp4), linked
    #: from the match's report and from tournament and ablation reports.
    highlights: bool = True
    rerun: bool = True
    #: DIR/match.mlog, what `hsm-soccer replay` renders a video from (matches/recording/match_log.py):
    #: on by default, it costs ~0.3 MB per simulated minute and ~1 % of a match's time.
    match_log: bool = True
    #: Stream the rerun recording to a viewer while the match plays (matches/recording/live.py);
    #: None: not live. The recording on disk is the same either way.
    live: LiveConfig | None = None
    #: Which head-camera images match.rrd keeps (matches/recording/camera_policy.py): "none",
    #: "low" (the default, 2 Hz per robot: a full match's recording stays <= 150 MB) or "full".
    rerun_cameras: str = DEFAULT_CAMERA_POLICY
    home: TeamFile = field(default_factory=TeamFile)
    away: TeamFile = field(default_factory=TeamFile)
    ready_seconds: float = 5.0  # the rules allow up to 45 s; short matches use less
    #: How the robots start (ENTRY_MODES): "formation", standing at their kick-off positions with
    #: their localization told the pose; "touchline" (KidSize), on the touch line of their own
    #: half (matches/arena/world.py, touchline_entry), walking in at each half's first READY
    #: (up to `entry_ready_seconds`, ended once all stand still on the field), their localization
    #: started from the team's entry points, not told which is theirs.
    entry: str = "formation"
    entry_ready_seconds: float = 45.0
    set_seconds: float = 1.0
    halves: int = 1
    #: Seconds of PLAYING per half (the clock runs only in PLAYING; the rules: 600). None: the
    #: halves share `seconds`. Given: the match runs until FINISHED (see `sim_seconds`).
    half_seconds: float | None = None
    #: The break between two halves (the rules: 5 minutes; short matches use less).
    half_time_seconds: float = 5.0
    messages: MessageConfig = field(default_factory=MessageConfig)
    progress: bool = False
    #: For drills and tests: replace the default formation (team name -> placements).
    placements: dict[str, tuple[RobotPlacement, ...]] | None = None
    ball_xy: tuple[float, float] = (0.0, 0.0)
    fixed_roles: dict[str, str] | None = None  # robot -> role (drills)
    referee: RefereeConfig | None = None
    #: Head cameras render on a background thread (the second core), one GL context for all.
    render_thread: bool = True
    #: How often each robot's brain (HSM + fusion) decides; the gait runs at the control rate (100 Hz)
    #: on the latest commands. 50 Hz is faster than any sensor a decision uses changes meaningfully
    #: (cameras 15 Hz, team messages a few Hz) and halves the behaviour layer's cost.
    behavior_hz: float = 50.0
    #: Each robot of the default formation starts up to this far (m, per axis) and this much
    #: turned (deg) off its slot, drawn from the seed: the only thing that makes matches with
    #: oracle perception (no sensor noise) differ from seed to seed. Explicit `placements` are
    #: kept exact. 0 and 0: every seed starts from the same formation.
    start_jitter_m: float = 0.05
    start_jitter_deg: float = 5.0

    def __post_init__(self) -> None:
        if self.video:
            from matches.recording.replay import ReplayOptions

            ReplayOptions(fps=self.video_fps, camera=self.video_camera)  # their errors name the flags
        if self.perception not in PERCEPTION_MODES:
            raise ValueError(
                f"unknown perception mode {self.perception!r}; choose one of {', '.join(PERCEPTION_MODES)}"
            )
        if not (math.isfinite(self.seconds) and self.seconds > 0):
            raise ValueError(f"--seconds must be positive, got {self.seconds}")
        if self.half_seconds is not None and not (math.isfinite(self.half_seconds) and self.half_seconds > 0):
            raise ValueError(f"--half-seconds must be positive, got {self.half_seconds}")
        if not (math.isfinite(self.half_time_seconds) and self.half_time_seconds >= 0):
            raise ValueError(f"--half-time-seconds must be 0 or more, got {self.half_time_seconds}")
        camera_policy(self.rerun_cameras)  # an unknown name: ValueError naming the choices
        control_hz = RunnerConfig().control_hz
        if not (math.isfinite(self.behavior_hz) and 0 < self.behavior_hz <= control_hz):
            raise ValueError(f"behavior_hz must be in (0, {control_hz:g}] (the control rate), got {self.behavior_hz}")
        if self.entry not in ENTRY_MODES:
            raise ValueError(f"unknown entry {self.entry!r}; choose one of {', '.join(ENTRY_MODES)}")
        if self.entry == "touchline" and not (
            math.isfinite(self.entry_ready_seconds) and self.ready_seconds <= self.entry_ready_seconds <= 45
        ):
            raise ValueError(
                f"entry_ready_seconds must be between ready_seconds ({self.ready_seconds:g}) and the rules' 45 s, "
                f"got {self.entry_ready_seconds}"
            )
        if not (math.isfinite(self.start_jitter_m) and 0 <= self.start_jitter_m <= 0.3):
            raise ValueError(
                f"start_jitter_m must be in [0, 0.3] m (robots must stay in their slots), got {self.start_jitter_m}"
            )
        if not (math.isfinite(self.start_jitter_deg) and 0 <= self.start_jitter_deg <= 45):
            raise ValueError(f"start_jitter_deg must be in [0, 45], got {self.start_jitter_deg}")

    def _breaks_seconds(self) -> float:
        return (self.halves - 1) * self.half_time_seconds

    def referee_config(self) -> RefereeConfig:
        if self.referee is not None:
            return self.referee
        play = self.half_seconds
        if play is None:
            play = max(
                1.0, (self.seconds - self._breaks_seconds()) / self.halves - self.ready_seconds - self.set_seconds
            )
        touchline = self.entry == "touchline"
        return RefereeConfig(
            half_seconds=play,
            halves=self.halves,
            ready_seconds=self.ready_seconds,
            set_seconds=self.set_seconds,
            half_time_seconds=self.half_time_seconds,
            entry_ready_seconds=self.entry_ready_seconds if touchline else 0.0,
            entry_ready_still_seconds=ENTRY_STILL_SECONDS if touchline else 0.0,
        )

    def _entry_extra_seconds(self) -> float:
        """How much longer a half's first READY may be than `ready_seconds`."""
        return max(0.0, self.entry_ready_seconds - self.ready_seconds) if self.entry == "touchline" else 0.0

    def planned_seconds(self) -> float:
        """Simulated seconds of the match without stoppages: `seconds`, or with `half_seconds` each
        half's READY, SET and PLAYING plus the breaks."""
        if self.half_seconds is None:
            return self.seconds
        per_half = self.ready_seconds + self._entry_extra_seconds() + self.set_seconds + self.half_seconds
        return self.halves * per_half + self._breaks_seconds()

    def sim_seconds(self) -> float:
        """The runner's limit on simulated time: `seconds`, or with `half_seconds` the planned time
        plus `EXTRA_KICKOFFS_PER_HALF` kick-offs per half (the clock stops after each goal)."""
        if self.half_seconds is None:
            return self.seconds
        extra = self.halves * EXTRA_KICKOFFS_PER_HALF * (self.ready_seconds + self.set_seconds)
        return self.planned_seconds() + extra

    def describe(self) -> dict:
        return {
            "seconds": self.sim_seconds(),
            "seed": self.seed,
            "perception": self.perception,
            "video": self.video,
            "match_log": self.match_log,
            "rerun": self.rerun,
            "rerun_cameras": self.rerun_cameras,
            "halves": self.halves,
            "ready_seconds": self.ready_seconds,
            "entry": self.entry,
            "entry_ready_seconds": self.entry_ready_seconds if self.entry == "touchline" else None,
            "half_seconds": self.referee_config().half_seconds,
            "half_time_seconds": self.half_time_seconds,
            "home": self.home.describe(),
            "away": self.away.describe(),
            "messages": vars(self.messages),
            "behavior_hz": self.behavior_hz,
            "start_jitter_m": self.start_jitter_m,
            "start_jitter_deg": self.start_jitter_deg,
        }


def _jittered(slots: tuple[RobotPlacement, ...], setup: MatchSetup, team: str) -> tuple[RobotPlacement, ...]:
    """The formation moved by the seed's start jitter (uniform per axis; its own random stream,
    so nothing else that draws from the seed shifts)."""
    if setup.start_jitter_m == 0 and setup.start_jitter_deg == 0:
        return slots
    rng = np.random.default_rng([setup.seed, 0 if team == "home" else 1, 7919])
    jm, jr = setup.start_jitter_m, math.radians(setup.start_jitter_deg)
    return tuple(
        replace(
            p,
            x=p.x + float(rng.uniform(-jm, jm)),
            y=p.y + float(rng.uniform(-jm, jm)),
            yaw=p.yaw + float(rng.uniform(-jr, jr)),
        )
        for p in slots
    )


def _world(setup: MatchSetup) -> World:
    teams = []
    for name, team in (("home", setup.home), ("away", setup.away)):
        if setup.placements is not None:
            robots = setup.placements.get(name)
            if not robots:
                continue
        else:
            # A team that cannot walk in is set down at its kick-off positions, as the rules' manual
            # placement does for robots not in place at SET: a standing team stands in its own half.
            walks_in = setup.entry == "touchline" and team.brain != "stand"
            start = touchline_entry if walks_in else kickoff_formation
            robots = _jittered(start(name, team.robots), setup, name)
        teams.append(TeamSetup(name, tuple(robots), description=team.robot.robot()))
    return build_world(WorldConfig(teams=tuple(teams), ball_xy=setup.ball_xy))


def make_agents(world: World, setup: MatchSetup, rig: Any = None) -> dict[str, RobotAgent]:
    """One agent per robot. `rig` (perception.camera_rig.CameraRig) renders every head camera
    through one GL context; None: each camera makes its own renderer when it first fires."""
    from perception.field_model import FieldLandmarks
    from perception.robot_perception import RobotPerception
    from perception.world_model import WorldModelConfig

    agents = {}
    landmarks = FieldLandmarks(world.config.field, world.config.ball)
    for k, team in enumerate(world.config.teams):
        team_file = setup.home if team.name == "home" else setup.away
        side = 1.0 if team.name == "home" else -1.0
        for r in team.robots:
            name = f"{team.name}_{r.number}"
            io = RobotIO(world.model, name + "/")
            motion = MotionManager(team.description, team_file.robot.manager_config())
            camera = team_file.robot.camera_config()
            size = (camera.width, camera.height)
            brain: Brain
            perceiver: Perceiver
            if team_file.brain == "stand":
                brain, perceiver = StandStillBrain(), BlindPerceiver()
            else:
                role = (setup.fixed_roles or {}).get(name)
                brain = build_soccer_robot(team_file.behavior, role=role)
                rng = np.random.default_rng([setup.seed, k, r.number])
                perception = RobotPerception(
                    world.model,
                    name,
                    landmarks,
                    initial_pose=(r.x, r.y, r.yaw),
                    world=WorldModelConfig(mode=setup.perception),
                    description=team.description,
                    rng=rng,
                    camera=camera,
                    # The rig renders at its own resolution; a camera of another makes its own renderer.
                    rig=rig if rig is None or (rig.config.width, rig.config.height) == size else None,
                )
                if setup.entry == "touchline" and setup.placements is None:
                    entry = touchline_entry(team.name, len(team.robots), world.config.field)
                    perception.relocalize_among([(p.x, p.y, p.yaw) for p in entry])
                perceiver = SoccerPerceiver(
                    perception,
                    side,
                    field_dims(world.config.field, world.config.ball),
                    kicks=kick_regions(motion.kicks.values()),
                )
            agents[name] = RobotAgent(
                name,
                team.name,
                r.number,
                io,
                motion,
                brain,
                perceiver,
                side,
                behavior_period_s=1.0 / setup.behavior_hz,
                sensors=OnRobotSensors(
                    team_file.sensors, np.random.default_rng([setup.seed, k, r.number, SENSOR_STREAM])
                ),
            )
    return agents


def run_match(
    setup: MatchSetup,
    on_runner: Callable[[MatchRunner], None] | None = None,
    stop_when: Callable[[MatchRunner], bool] | None = None,
    timer: Any = None,
) -> dict:
    """Runs the match; writes result.json (and match.mp4, match.rrd) into setup.out_dir if given.

    `timer` (a matches.play.profiler.StageTimer) collects where the wall time goes; None: not timed.
    """
    reset_placo_random()  # the same seed plays the same match whatever ran before in this process
    live = None
    if setup.live is not None:  # first: a port in use is said before anything is built
        from matches.recording.live import LiveStream

        live = LiveStream(setup.live)
    world = _world(setup)
    rig = None
    if setup.perception == "camera" and any(t.brain != "stand" for t in (setup.home, setup.away)):
        from perception.camera_rig import CameraRig

        rig = CameraRig(world.model, threaded=setup.render_thread)
    agents = make_agents(world, setup, rig)
    robots = [f"{t.name}_{r.number}" for t in world.config.teams for r in t.robots]
    recorder = video = None
    out = setup.out_dir
    if out:
        os.makedirs(out, exist_ok=True)
    if (out and setup.rerun) or live is not None:
        from matches.recording.rerun_log import MatchRecorder

        recorder = MatchRecorder(
            os.path.join(out, "match.rrd") if out and setup.rerun else None,
            robots,
            recording_id=f"match-seed-{setup.seed}",
            cameras=camera_policy(setup.rerun_cameras),
            live=live,
        )
        if live is not None:
            live.start_viewer(say=lambda line: print(line, file=sys.stderr, flush=True))
    config = RunnerConfig(
        seconds=setup.sim_seconds(),
        seed=setup.seed,
        referee=setup.referee_config(),
        messages=setup.messages,
        progress=setup.progress,
    )
    match_log = _open_match_log(out, world, robots, setup) if out and (setup.match_log or setup.video) else None
    if out and setup.video:
        from matches.recording.video_worker import VideoWorker

        # Rendered from the log by a process of its own (the other core), not on the match thread.
        video = VideoWorker(out, os.path.join(out, "match.mp4"), fps=setup.video_fps, camera=setup.video_camera)
    runner = MatchRunner(
        world,
        agents,
        config,
        extra_result={"config": setup.describe()},
        recorder=recorder,
        truth_for_oracle=setup.perception != "camera",
        stop_when=stop_when,
        timer=timer if timer is not None else NO_TIMER,
        match_log=match_log,
    )
    if on_runner is not None:
        on_runner(runner)
    switch = sys.getswitchinterval()
    if rig is not None and rig.threaded:
        # The render thread needs the GIL for a moment between mjr_render and mjr_readPixels; the
        # default 5 ms switch interval would make it wait behind the match thread that long.
        sys.setswitchinterval(min(switch, 0.0005))
    try:
        result = runner.run(os.path.join(out, "result.json") if out else None)
    finally:
        sys.setswitchinterval(switch)
        if match_log is not None:
            match_log.close()
        if video is not None:  # after the log is closed: the worker renders its last seconds
            problem = video.finish()
            if problem:
                print(f"hsm-soccer match: {problem}", file=sys.stderr)
        if recorder is not None:
            recorder.close()
        for agent in agents.values():
            agent.perceiver.close()
        if rig is not None:
            rig.close()
    if out and match_log is not None and setup.highlights and (result.get("goals") or result.get("shot_events")):
        _write_highlights(out, setup)
    return result


def _write_highlights(out: str, setup: MatchSetup) -> None:
    """A clip of each goal from the log (DIR/highlights/); a failure is said, never the match's."""
    from matches.recording.highlights import write_highlights
    from matches.recording.replay import ReplayOptions

    try:
        write_highlights(out, ReplayOptions(camera=setup.video_camera))
    except Exception as exc:  # the match is played and written; its clips are extras
        print(f"hsm-soccer match: highlights not written: {type(exc).__name__}: {exc}", file=sys.stderr)


def _open_match_log(out: str, world: World, robots: list[str], setup: MatchSetup) -> Any:
    """DIR/match.mlog, started with the world and the match's config (for `hsm-soccer replay`)."""
    from matches.recording.match_log import LOG_NAME, MatchLogWriter

    return MatchLogWriter(
        os.path.join(out, LOG_NAME), world.model, robots, meta={"seed": setup.seed, "config": setup.describe()}
    )
