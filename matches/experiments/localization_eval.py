"""How well robots know where they are in real matches: KidSize starts, play, and kidnapping.

Each seed plays one default-vs-default camera match with touch-line entry (`MatchSetup.entry`):
the robots stand on the touch line of their own half, their localization starts from the team's
entry points (not told which is theirs) and they walk to their kick-off positions at READY. A
hook samples every robot's world-model pose against the simulator's trunk pose (truth is used
only to score) and, once per match, kidnaps one field player: it is lifted `kidnap_distance_m`
away, turned `kidnap_turn_deg`, and set down standing, its filter told nothing. Its IMU's
orientation turns with it (`OnRobotSensors.carried`): a real gyro measures a carry's turn, and a
teleport in one step has no rate for the simulated one to measure.

Figures (the JSON keys of `hsm-soccer perception-eval --localization-matches N`):
- `localized_before_set_share`: robots whose pose error was under `localized_m` and
  `localized_deg` from some moment of READY until SET (`localized_before_set_median_s`: that
  moment's median, from the start of READY; `set_at_s`: when each match's READY ended);
- `pose_error_median_m`, `pose_error_p95_m`: over PLAYING samples of robots on the field (not
  penalized; a kidnapped robot's only until its kidnap, which is scored apart);
- `wrong_half_share`: the share of those samples whose estimate is nearer the point mirror of the
  truth (the symmetric field's other solution) than the truth, and more than 0.5 m off;
- `kidnap_recovered_share`: kidnaps after which the error came under `recovered_m` within
  `recover_within_s` and stayed there `recovered_hold_s`;
- `mirror_recovered_share` (with `mirror`): the same for a field player of the other team whose filter is turned
  to the point mirror of its pose at the kidnap's moment (the robot is not moved): the symmetric
  field's other solution, which posts and lines cannot tell from the true one; only what the team
  sees of the ball can (perception/mirror_check.py).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from matches.referee.game_state import GamePhase
from robot_models.sensor_models import SensorNoise

SAMPLE_EVERY_S = 0.2
#: m, deg: a sample this far off and nearer the mirrored truth counts as the wrong half.
WRONG_HALF_MIN_ERROR_M = 0.5


@dataclass(frozen=True)
class LocalizationEvalConfig:
    play_seconds: float = 60.0  # PLAYING sampled per match after the entry
    noise: bool = True  # the robots' own sensors (robot_models/sensor_models.py)
    #: Also turn a robot's filter to the mirror image (mirror_recovered_share). Off by default: the
    #: mirrored robot plays toward its own goal until it finds itself, and the others' figures
    #: with it were worse (docs/perception.md).
    mirror: bool = False
    localized_m: float = 0.2
    localized_deg: float = 10.0
    kidnap_after_s: float = 15.0  # of PLAYING
    kidnap_distance_m: float = 2.0
    kidnap_turn_deg: float = 90.0
    recover_within_s: float = 20.0
    recovered_m: float = 0.3
    recovered_hold_s: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.play_seconds) and self.play_seconds > self.kidnap_after_s + self.recover_within_s):
            raise ValueError(
                f"play_seconds must be more than kidnap_after_s + recover_within_s "
                f"({self.kidnap_after_s + self.recover_within_s:g} s), got {self.play_seconds}"
            )


@dataclass
class _Kidnap:
    robot: str
    t: float
    recovered_at: float | None = None
    under_since: float | None = None
    errors: list[float] = field(default_factory=list)


@dataclass
class MatchLocalization:
    """What one match's hook collected."""

    seed: int
    set_t: float | None = None
    #: robot -> the time from which its error stayed under the thresholds (None: over at SET)
    localized_at: dict[str, float | None] = field(default_factory=dict)
    play_errors: list[float] = field(default_factory=list)
    wrong_half: int = 0
    kidnaps: list[_Kidnap] = field(default_factory=list)
    mirrors: list[_Kidnap] = field(default_factory=list)
    #: (t, robot, phase, error m, heading error deg) of every sample, for looking into a run
    trace: list[tuple[float, str, str, float, float]] = field(default_factory=list)


def _errors(est: tuple[float, float, float], truth) -> tuple[float, float, float]:
    """Position error, heading error (deg) and the error against the mirrored truth."""
    err = math.hypot(est[0] - truth.x, est[1] - truth.y)
    head = abs(math.degrees(math.remainder(est[2] - truth.yaw, 2 * math.pi)))
    mirrored = math.hypot(est[0] + truth.x, est[1] + truth.y)
    return err, head, mirrored


def _field_players_standing(runner: Any) -> list[str]:
    """The robots a kidnap or a mirror may pick: not the goalie, on the field and on their feet."""
    return [n for n, s in runner.slots.items() if s.number != 1 and s.active and not s.penalized and not s.fallen]


class _Hook:
    """The match's stop_when hook: samples, kidnaps, never stops the match early."""

    def __init__(self, seed: int, config: LocalizationEvalConfig):
        self.config = config
        self.out = MatchLocalization(seed)
        self.rng = np.random.default_rng([seed, 4242])
        self.next_sample = 0.0
        self.play_start: float | None = None
        self.kidnapped = False
        self._under_since: dict[str, float | None] = {}

    def __call__(self, runner: Any) -> bool:
        t = float(runner.data.time)
        if t < self.next_sample:
            return False
        self.next_sample = t + SAMPLE_EVERY_S
        phase = runner.referee.phase
        truth = runner._truth()
        cfg = self.config
        for name, slot in runner.slots.items():
            pose = slot.last_tick.belief_pose_world if slot.last_tick is not None else None
            if pose is None:
                continue
            err, head, _ = _errors(pose, truth.robots[name])
            self.out.trace.append((round(t, 2), name, phase.value, round(err, 3), round(head, 1)))
            if phase == GamePhase.READY:
                ok = err < cfg.localized_m and head < cfg.localized_deg
                since = self._under_since.get(name)
                self._under_since[name] = (since if since is not None else t) if ok else None
        if phase in (GamePhase.SET, GamePhase.PLAYING) and self.out.set_t is None:
            self.out.set_t = t
            self.out.localized_at = {n: self._under_since.get(n) for n in runner.slots}
        if phase != GamePhase.PLAYING:
            return False
        if self.play_start is None:
            self.play_start = t
        if not self.kidnapped and t - self.play_start >= cfg.kidnap_after_s:
            self.kidnapped = self._kidnap(runner, t, truth)
            if self.kidnapped and cfg.mirror:
                self._mirror(runner, t)
        moved = self.out.kidnaps + self.out.mirrors
        recent = {k.robot: k for k in moved if t - k.t <= cfg.recover_within_s}
        kidnapped = {k.robot for k in moved}
        for name, slot in runner.slots.items():
            pose = slot.last_tick.belief_pose_world if slot.last_tick is not None else None
            if pose is None or slot.penalized or not slot.active:
                continue
            err, _, mirrored = _errors(pose, truth.robots[name])
            if name in recent:
                self._follow_kidnap(recent[name], t, err)
            if name in kidnapped:  # play figures are the others' (and its own before the kidnap)
                continue
            self.out.play_errors.append(err)
            if mirrored < err and err > WRONG_HALF_MIN_ERROR_M:
                self.out.wrong_half += 1
        return False

    def _follow_kidnap(self, k: _Kidnap, t: float, err: float) -> None:
        k.errors.append(err)
        if k.recovered_at is not None:
            return
        if err < self.config.recovered_m:
            k.under_since = t if k.under_since is None else k.under_since
            if t - k.under_since >= self.config.recovered_hold_s:
                k.recovered_at = k.under_since
        else:
            k.under_since = None

    def _kidnap(self, runner: Any, t: float, truth: Any) -> bool:
        """Lift a field player (not the goalie, not penalized or down) and set it down elsewhere."""
        cfg = self.config
        field_spec = runner.world.config.field
        names = _field_players_standing(runner)
        if not names:
            return False
        name = names[int(self.rng.integers(len(names)))]
        slot = runner.slots[name]
        here = truth.robots[name]
        turn = math.radians(cfg.kidnap_turn_deg) * (1 if self.rng.random() < 0.5 else -1)
        others = [(p.x, p.y) for n, p in truth.robots.items() if n != name]
        for a in self.rng.permutation(16) * (2 * math.pi / 16):
            x, y = here.x + cfg.kidnap_distance_m * math.cos(a), here.y + cfg.kidnap_distance_m * math.sin(a)
            inside = abs(x) < field_spec.half_length - 0.3 and abs(y) < field_spec.half_width - 0.3
            if inside and all(math.hypot(x - ox, y - oy) > 0.6 for ox, oy in others):
                break
        else:
            return False
        runner.place_robot(slot, x, y, here.yaw + turn)
        if slot.agent is not None:
            # The legs are set down standing; the filter is told nothing (the robot's own gyro
            # feels the turn: OnRobotSensors sees the move by hand).
            slot.agent.reset_after_placement()
        runner.after_placements()
        self.out.kidnaps.append(_Kidnap(name, t))
        return True

    def _mirror(self, runner: Any, t: float) -> None:
        """Turn the filter of a field player of the other team than the kidnapped one's to the
        point mirror of its pose: the robot stays where it is, its belief is the other solution."""
        team = self.out.kidnaps[-1].robot.split("_")[0]
        names = [n for n in _field_players_standing(runner) if not n.startswith(team)]
        if not names:
            return
        name = names[int(self.rng.integers(len(names)))]
        runner.slots[name].agent.perceiver.perception.world.localization.mirror()
        self.out.mirrors.append(_Kidnap(name, t))


def localization_match(seed: int, config: LocalizationEvalConfig = LocalizationEvalConfig()) -> MatchLocalization:
    """One camera match with touch-line entry and one kidnap; the hook's samples."""
    from matches.play.match import MatchSetup, run_match
    from matches.play.team_file import TeamFile

    team = replace(TeamFile(), sensors=SensorNoise(enabled=config.noise))
    base = MatchSetup(entry="touchline", perception="camera", rerun=False, match_log=False, home=team, away=team)
    seconds = base.entry_ready_seconds + base.set_seconds + config.play_seconds
    setup = replace(base, seconds=seconds, seed=seed)
    hook = _Hook(seed, config)
    run_match(setup, stop_when=hook)
    return hook.out


def summarize(matches: list[MatchLocalization], config: LocalizationEvalConfig) -> dict:
    localized = [v for m in matches for v in m.localized_at.values()]
    at = [v for m in matches for v in m.localized_at.values() if v is not None]  # READY starts at 0
    errors = np.array([e for m in matches for e in m.play_errors])
    kidnaps = [k for m in matches for k in m.kidnaps]
    mirrors = [k for m in matches for k in m.mirrors]

    def recovered(moved: list[_Kidnap]) -> list[_Kidnap]:
        return [k for k in moved if k.recovered_at is not None and k.recovered_at - k.t <= config.recover_within_s]

    def recovery_s(moved: list[_Kidnap]) -> list[float | None]:
        return [None if k.recovered_at is None else round(k.recovered_at - k.t, 2) for k in moved]

    return {
        "matches": len(matches),
        "seeds": [m.seed for m in matches],
        "config": asdict(config),
        "robots_at_set": len(localized),
        "localized_before_set_share": (sum(v is not None for v in localized) / len(localized)) if localized else None,
        "localized_before_set_median_s": float(np.median(at)) if at else None,
        "set_at_s": [m.set_t for m in matches],
        "play_samples": int(errors.size),
        "pose_error_median_m": float(np.median(errors)) if errors.size else None,
        "pose_error_p95_m": float(np.percentile(errors, 95)) if errors.size else None,
        "wrong_half_share": (sum(m.wrong_half for m in matches) / errors.size) if errors.size else None,
        "kidnaps": len(kidnaps),
        "kidnap_recovered_share": (len(recovered(kidnaps)) / len(kidnaps)) if kidnaps else None,
        "kidnap_recovery_s": recovery_s(kidnaps),
        "mirrors": len(mirrors),
        "mirror_recovered_share": (len(recovered(mirrors)) / len(mirrors)) if mirrors else None,
        "mirror_recovery_s": recovery_s(mirrors),
    }


def localization_matches(
    seeds: list[int], config: LocalizationEvalConfig = LocalizationEvalConfig(), workers: int = 1
) -> dict:
    """`localization_match` for every seed (in `workers` processes) and the figures over all."""
    if workers <= 1:
        results = [localization_match(s, config) for s in seeds]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        # spawn, not fork: the caller may hold EGL contexts (perception-eval renders first), which a
        # forked child inherits in a broken state
        spawn = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=spawn) as pool:
            results = list(pool.map(localization_match, seeds, [config] * len(seeds)))
    return summarize(results, config)
