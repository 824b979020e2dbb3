"""Finds a robot's get-up tuning (gait.getup.GetupTuning) for one side: a cross-entropy search
over the script's timing, the depth of its fold and its throw, on the getup drill's set-up.

The score of a try is 10 less a tenth of the seconds it took, for a robot that ends standing
(upright within 20 deg, trunk at least 75 % of its standing height); for one that does not, the
most upright it got (trunk height times the cosine of its tilt, against the standing height),
so that a search among tries that all fail still climbs. The built-in robot's script is where
it starts; the second humanoid's front get-up is found in the first round (docs/robot.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from robot_models.bench import CONTROL_DT, RobotBench

from gait.getup import GetupTuning
from gait.manager import MotionMode

from . import DrillRobot
from .runner import DrillRunner

#: (spread, low, high) per GetupTuning field
SPREAD = {
    "time_scale": (0.1, 0.6, 1.8),
    "rise_scale": (0.2, 0.4, 2.5),
    "fold_hip_pitch": (0.15, -0.6, 0.6),
    "fold_knee": (0.15, -0.6, 0.6),
    "fold_ankle_pitch": (0.15, -0.6, 0.6),
    "fold_shoulder_pitch": (0.3, -1.0, 1.0),
    "fold_hip_roll": (0.1, -0.4, 0.4),
    "throw_shoulder_pitch": (0.3, -1.0, 1.0),
    "throw_hip_pitch": (0.15, -0.6, 0.6),
}
NAMES = tuple(f.name for f in fields(GetupTuning))
TIMEOUT_S = 12.0


@dataclass(frozen=True)
class GetupSearchResult:
    side: str
    tuning: GetupTuning
    score: float
    successes: int  # of `check_seeds` tries with the tuning found
    tries: int
    median_duration_s: float | None
    rounds: list[dict[str, Any]]

    def toml(self) -> str:
        """The `[robot.getup_<side>]` table that gives a robot this tuning."""
        rows = "".join(f"{n} = {getattr(self.tuning, n):.4f}\n" for n in NAMES)
        return f"[robot.getup_{self.side}]\n{rows}"


def try_getup(robot: DrillRobot, side: str, tuning: GetupTuning, seed: int) -> tuple[float, float | None]:
    """(score, seconds to stand or None) of one get-up from lying on `side`."""
    config = robot.config.with_getup(side, tuning)
    bench = RobotBench(-2.0 + 0.01 * seed, 0.0, 0.05 * seed, description=robot.model)
    runner = DrillRunner(bench, config, robot.model)
    runner.settle(0.5)
    bench.lay_down(side)
    runner.track.down = True
    standing = robot.model.standing_sole_height()
    t0, most_upright = bench.time, 0.0
    for _ in range(int(round(TIMEOUT_S / CONTROL_DT))):
        runner.tick()
        pose = runner.pose()
        most_upright = max(most_upright, pose.z * math.cos(pose.tilt) / standing)
        state = runner.manager.state
        if state.getups > 0 and state.mode is MotionMode.STANDING:
            took = bench.time - t0
            runner.run(1.0)  # it must stay up
            pose = runner.pose()
            if pose.tilt < math.radians(20) and pose.z > 0.75 * standing:
                return 10.0 - 0.1 * took, took
            break
    return most_upright, None


def search_getup_tuning(
    robot: DrillRobot, side: str, *, rounds: int = 8, candidates: int = 14, check_seeds: int = 6, seed: int = 0
) -> GetupSearchResult:
    if side not in ("front", "back"):
        raise ValueError(f"side must be 'front' or 'back', got {side!r}")
    start = robot.config.getup(side)
    spread = np.array([SPREAD[n][0] for n in NAMES])
    lo, hi = np.array([SPREAD[n][1] for n in NAMES]), np.array([SPREAD[n][2] for n in NAMES])
    mu, sd = np.array([getattr(start, n) for n in NAMES]), spread.copy()
    rng = np.random.default_rng(seed)
    best = (try_getup(robot, side, start, 0)[0], start)
    log: list[dict[str, Any]] = []
    for r in range(rounds):
        cands = np.clip(mu + sd * rng.standard_normal((candidates, len(NAMES))), lo, hi)
        tunings = [GetupTuning(**dict(zip(NAMES, map(float, c)))) for c in cands]
        scores = [try_getup(robot, side, t, 0)[0] for t in tunings]
        order = np.argsort(scores)[::-1]
        elite = cands[order[: max(2, candidates // 4)]]
        mu, sd = elite.mean(axis=0), np.maximum(elite.std(axis=0), 0.3 * spread)
        if scores[order[0]] > best[0]:
            best = (scores[order[0]], tunings[order[0]])
        stood = sum(s > 5.0 for s in scores)
        log.append({"round": r, "best": round(float(scores[order[0]]), 4), "stood": stood})
    tries = [try_getup(robot, side, best[1], s) for s in range(check_seeds)]
    took = [t for _, t in tries if t is not None]
    return GetupSearchResult(
        side=side,
        tuning=best[1],
        score=round(float(best[0]), 4),
        successes=len(took),
        tries=check_seeds,
        median_duration_s=round(float(np.median(took)), 3) if took else None,
        rounds=log,
    )
