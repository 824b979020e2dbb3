"""Finds a robot's kick tuning (gait.kicks.KickTuning) with the kick drill: a cross-entropy
search, the way the built-in robot's side kick was found (docs/gait.md).

What is searched: the CoM's lean forward while on one foot and where the ball lies (the region
moved forward), first on a grid, then with the script's time scale and the shot's speed by a
cross-entropy search from the grid's best; the score is how far forward the forward kicks send
the ball, less two metres for each fall. The best tuning is then tried on
every kick type, and a kick that tipped the robot over in any seed is left out of the robot's
set (`KickTuning.kicks`): behaviours choose among the kicks a robot has.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from gait.kicks import KICK_TYPES, KickTuning

from . import DrillRobot, run_drill

#: (name, start offset from the derived tuning, spread, low, high)
PARAMETERS = (
    ("time_scale", 0.0, 0.12, 0.7, 2.0),
    ("lean_x", 0.0, 0.012, -0.03, 0.05),
    ("ball_x", 0.0, 0.01, -0.02, 0.04),
    ("shot_speed", 0.0, 0.15, 0.4, 1.3),
)
SEARCH_KICKS = ("forward_left", "forward_right")
#: m: the grid the lean and the ball's place are first tried on
GRID_M = tuple(round(0.003 * i, 3) for i in range(-2, 9))
FALL_COST_M = 2.0


@dataclass(frozen=True)
class KickSearchResult:
    tuning: KickTuning
    score: float
    #: per kick type: median ball travel (m), falls, largest direction error (deg), over the seeds
    kicks: dict[str, dict[str, Any]]
    rounds: list[dict[str, Any]]

    def toml(self) -> str:
        """The `[robot.kick]` table that gives a robot this tuning."""
        t = self.tuning
        names = ", ".join(f'"{n}"' for n in t.kicks or ())
        return (
            "[robot.kick]\n"
            f"time_scale = {t.time_scale:.4f}\nlean_x = {t.lean_x:.4f}\nball_x = {t.ball_x:.4f}\n"
            f"shot_speed = {t.shot_speed:.4f}\nkicks = [{names}]\n"
        )


def _with(robot: DrillRobot, tuning: KickTuning) -> DrillRobot:
    return replace(robot, config=replace(robot.config, kick=tuning))


def _try(robot: DrillRobot, tuning: KickTuning, kick: str, seeds: range) -> list[dict[str, Any]]:
    return [run_drill("kick", s, {"kick": kick}, robot=_with(robot, tuning)) for s in seeds]


def _score(robot: DrillRobot, tuning: KickTuning, seeds: range) -> float:
    outs = [o for k in SEARCH_KICKS for o in _try(robot, tuning, k, seeds)]
    return float(np.mean([o["ball_forward_m"] - FALL_COST_M * o["fell"] for o in outs]))


def search_kick_tuning(
    robot: DrillRobot,
    *,
    rounds: int = 8,
    candidates: int = 12,
    seeds: int = 2,
    check_seeds: int = 4,
    seed: int = 0,
    grid: tuple[float, ...] = GRID_M,
) -> KickSearchResult:
    """The best tuning found for `robot` (its config's kick tuning is where the search starts)."""
    start = replace(robot.config.kick, kicks=None)
    names = [p[0] for p in PARAMETERS]
    spread = np.array([p[1] for p in PARAMETERS])
    lo, hi = np.array([p[2] for p in PARAMETERS]), np.array([p[3] for p in PARAMETERS])
    rng = np.random.default_rng(seed)
    # The CoM's lean and the ball's place first, on a grid: a robot stays up only in a narrow
    # band of them (the second humanoid: a lean of 11-13 mm; 16 mm tips it over its toe), which a
    # cross-entropy search started where every candidate falls does not find.
    best = (-math.inf, start)
    for lean in grid:
        for ball in grid:
            tuning = replace(start, lean_x=lean, ball_x=ball)
            score = _score(robot, tuning, range(1))
            if score > best[0]:
                best = (score, tuning)
    log: list[dict[str, Any]] = [{"grid_best": round(best[0], 4), "lean_x": best[1].lean_x, "ball_x": best[1].ball_x}]
    best = (_score(robot, best[1], range(seeds)), best[1])
    mu, sd = np.array([getattr(best[1], n) for n in names]), spread.copy()
    for r in range(rounds):
        cands = np.clip(mu + sd * rng.standard_normal((candidates, len(mu))), lo, hi)
        tunings = [
            replace(start, time_scale=float(t), lean_x=float(x), ball_x=float(b), shot_speed=float(v))
            for t, x, b, v in cands
        ]
        scores = [_score(robot, t, range(seeds)) for t in tunings]
        order = np.argsort(scores)[::-1]
        elite = cands[order[: max(2, candidates // 4)]]
        mu, sd = elite.mean(axis=0), np.maximum(elite.std(axis=0), 0.2 * spread)
        if scores[order[0]] > best[0]:
            best = (scores[order[0]], tunings[order[0]])
        log.append({"round": r, "best": round(float(scores[order[0]]), 4), "mean": dict(zip(names, np.round(mu, 4)))})
    tuning = best[1]
    report: dict[str, dict[str, Any]] = {}
    for name in KICK_TYPES:
        outs = _try(robot, tuning, name, range(check_seeds))
        report[name] = {
            "median_m": round(float(np.median([o["ball_distance_m"] for o in outs])), 4),
            "falls": sum(bool(o["fell"]) for o in outs),
            "max_direction_error_deg": round(max(abs(o["ball_direction_error_deg"]) for o in outs), 2),
        }
    kept = tuple(n for n, r in report.items() if r["falls"] == 0 and r["median_m"] > 0.2)
    if not kept:
        raise ValueError(
            "no kick type stays up with the best tuning found "
            f"(score {best[0]:.2f}); try more --rounds, or give the robot's servo and mass as they are"
        )
    return KickSearchResult(replace(tuning, kicks=kept), round(best[0], 4), report, log)
