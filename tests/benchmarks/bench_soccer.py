"""Soccer benchmark (issue 6): drills over seeds and a 3v3 match, camera perception. Prints figures.

    MUJOCO_GL=egl .venv/bin/python tests/benchmarks/bench_soccer.py [--seeds 10] [--workers 2]
        [--perception camera] [--match-seconds 120] [--only score|finish|avoid|match]

Figures: drill score (scored within 90 s, time to goal, falls), drill finish (scored against a
goalie within 120 s from the centre, time to goal, falls of both robots), drill avoid (reached the ball,
robot contacts), and for a 3v3 match the longest stretch with two attackers on a team, role changes
per robot per minute and state flip-flops (A -> B -> A within 1 s) per behavior.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor

os.environ.setdefault("MUJOCO_GL", "egl")


def _drill(args: tuple[str, int, str]) -> dict:
    from matches.drills import run_drill

    name, seed, perception = args
    return run_drill(name, seed, {"perception": perception})


def _match(seconds: float, seed: int, perception: str) -> dict:
    from matches.play.match import MatchSetup, run_match

    return run_match(MatchSetup(seconds=seconds, seed=seed, perception=perception, rerun=False))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--perception", default="camera")
    ap.add_argument("--match-seconds", type=float, default=120.0)
    ap.add_argument("--only", choices=["score", "finish", "avoid", "match"])
    args = ap.parse_args()
    report: dict = {"perception": args.perception, "seeds": args.seeds}
    seeds = range(1, args.seeds + 1)
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for name in ("score", "finish", "avoid"):
            if args.only and args.only != name:
                continue
            runs = list(pool.map(_drill, [(name, s, args.perception) for s in seeds]))
            if name in ("score", "finish"):
                times = [r["time_to_goal_s"] for r in runs if r["scored"]]
                report[name] = {
                    "scored": sum(r["scored"] for r in runs),
                    "of": len(runs),
                    "time_to_goal_s_median": statistics.median(times) if times else None,
                    "falls_total": sum(r["falls"] for r in runs),
                    "per_seed": [(r["seed"], r["scored"], r["time_to_goal_s"], r["falls"]) for r in runs],
                }
            else:
                ok = [r for r in runs if r["reached_ball"] and r["contacts"] == 0]
                report["avoid"] = {
                    "reached_without_contact": len(ok),
                    "of": len(runs),
                    "per_seed": [(r["seed"], r["reached_ball"], r["time_to_ball_s"], r["contacts"]) for r in runs],
                }
    if not args.only or args.only == "match":
        result = _match(args.match_seconds, 1, args.perception)
        flips: dict[str, int] = {}
        for robot in result["robots"].values():
            for behavior, n in robot["flip_flops"].items():
                flips[behavior] = flips.get(behavior, 0) + n
        report["match"] = {
            "seconds": result["sim_seconds"],
            "score": result["score"],
            "longest_double_attacker_s": {t: v["longest_double_attacker_s"] for t, v in result["teams"].items()},
            "role_changes_per_minute": {n: r["role_changes_per_minute"] for n, r in result["robots"].items()},
            "flip_flops_per_behavior": dict(sorted(flips.items())),
            "falls": {n: r["falls"] for n, r in result["robots"].items()},
            "real_time_factor": result["real_time_factor"],
        }
    report["wall_seconds"] = round(time.perf_counter() - start, 1)
    json.dump(report, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
