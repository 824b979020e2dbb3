"""Benchmark of the motion layer over seeds (issue 3 targets). Prints numbers; asserts nothing.

    .venv/bin/python tests/benchmarks/bench_gait.py [--seeds 10] [--jobs 2] [--only walk,kick,...]

Runs the drills the issue's "must reach" list names and prints, per item, the measured figure
next to the target. Uses at most `--jobs` processes (other engineers share the machine).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics as st
import sys
from multiprocessing import Pool

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", ".."))

PUSH_LADDER = [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0]


def _run(job):
    from matches.drills import run_drill

    name, seed, params = job
    return name, seed, params, run_drill(name, seed, params)


def _jobs(section: str, seeds: int):
    s = range(seeds)
    if section == "walk":
        return [("walk", i, {"vx": 0.2, "duration": 30.0, "timing": True}) for i in s]
    if section == "turn":
        return [("turn", i, {"wz": 1.0, "duration": 20.0}) for i in s]
    if section == "sidestep":
        return [("sidestep", i, {"vy": 0.1, "duration": 20.0}) for i in s]
    if section == "omni":
        return [("omni", i, {"duration": 60.0, "timing": True}) for i in s]
    if section == "kick":
        return [("kick", i, {"kick": k}) for i in s for k in ("forward_left", "forward_right")]
    if section == "sidekick":
        return [("kick", i, {"kick": k}) for i in s for k in ("side_left", "side_right")]
    if section == "getup":
        return [("getup", i, {"side": side}) for i in range(2 * seeds) for side in ("front", "back")]
    if section == "push":
        n = max(3, seeds // 2)
        return [
            ("push", i, {"impulse": j, "direction": d, "feedback": fb})
            for d in ("side", "forward")
            for fb in (True, False)
            for j in PUSH_LADDER
            for i in range(n)
        ]
    raise ValueError(section)


def _summary(section: str, results) -> dict:
    outs = [r[3] for r in results]
    falls = sum(o["falls"] for o in outs)
    if section == "walk":
        v = [o["forward_m"] / o["duration_s"] for o in outs]
        cpu = [o["gait_cpu_ms_per_tick"] for o in outs]
        odo = [o["odometry"]["error_m"] / max(1e-6, o["distance_m"]) for o in outs]
        return {
            "target": "forward >= 0.15 m/s over 30 s (0.20 ceiling)",
            "forward_mps_min": min(v),
            "forward_mps_median": st.median(v),
            "runs_fell": sum(o["fell"] for o in outs),
            "gait_cpu_ms_per_tick_mean": st.mean(cpu),
            "odometry_rel_error_median": st.median(odo),
        }
    if section == "turn":
        w = [abs(o["yaw_rate_rps"]) for o in outs]
        return {
            "target": "turn >= 0.6 rad/s",
            "yaw_rate_min": min(w),
            "yaw_rate_median": st.median(w),
            "runs_fell": sum(o["fell"] for o in outs),
        }
    if section == "sidestep":
        v = [o["lateral_speed_mps"] for o in outs]
        return {
            "target": "sidestep >= 0.06 m/s",
            "lateral_mps_min": min(v),
            "lateral_mps_median": st.median(v),
            "runs_fell": sum(o["fell"] for o in outs),
        }
    if section == "omni":
        cpu = [o["gait_cpu_ms_per_tick"] for o in outs]
        return {
            "target": "0 falls in 10 seeds of 60 s",
            "falls": falls,
            "runs_fell": sum(o["fell"] for o in outs),
            "gait_cpu_ms_per_tick_mean": st.mean(cpu),
            "max_tilt_deg": max(o["max_tilt_deg"] for o in outs),
        }
    if section in ("kick", "sidekick"):
        by = {}
        for o in outs:
            by.setdefault(o["kick"], []).append(o)
        out = {
            "target": (
                "forward: median >= 1.0 m, |dir err| <= 10 deg, no fall in >= 19/20"
                if section == "kick"
                else "side: >= 0.5 m sideways"
            )
        }
        for k, os_ in by.items():
            d = [o["ball_distance_m"] for o in os_]
            lat = [abs(o["ball_left_m"]) for o in os_]
            out[k] = {
                "median_m": st.median(d),
                "min_m": min(d),
                "median_sideways_m": st.median(lat),
                "max_abs_dir_err_deg": max(abs(o["ball_direction_error_deg"]) for o in os_),
                "falls": sum(o["fell"] for o in os_),
                "kicks": len(os_),
            }
        all_d = [o["ball_distance_m"] for o in outs]
        out["all"] = {"median_m": st.median(all_d), "no_fall": sum(not o["fell"] for o in outs), "kicks": len(outs)}
        return out
    if section == "getup":
        out = {"target": ">= 19/20 succeed within 8 s, front and back"}
        for side in ("front", "back"):
            os_ = [o for o in outs if o["side"] == side]
            ok = [o for o in os_ if o["success"]]
            out[side] = {
                "success": len(ok),
                "of": len(os_),
                "max_duration_s": max((o["duration_s"] for o in ok), default=None),
            }
        return out
    if section == "push":
        out = {"target": "largest push impulse survived (all seeds), with and without IMU feedback"}
        for d in ("side", "forward"):
            for fb in (True, False):
                best = 0.0
                for j in PUSH_LADDER:
                    rs = [
                        r[3]
                        for r in results
                        if r[2]["direction"] == d and r[2]["feedback"] == fb and r[2]["impulse"] == j
                    ]
                    if rs and not any(o["fell"] for o in rs):
                        best = j
                    else:
                        break
                out[f"{d}_{'feedback' if fb else 'open_loop'}_Ns"] = best
        return out
    return {}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default="walk,turn,sidestep,omni,kick,sidekick,getup,push")
    ap.add_argument("--json", help="write the summary here too")
    args = ap.parse_args(argv)
    summary = {}
    with Pool(args.jobs) as pool:
        for section in args.only.split(","):
            results = pool.map(_run, _jobs(section, args.seeds))
            summary[section] = _summary(section, results)
            print(json.dumps({section: summary[section]}, indent=1, default=float), flush=True)
    if args.json:
        with open(args.json + ".tmp", "w") as fh:
            json.dump(summary, fh, indent=1)
        os.replace(args.json + ".tmp", args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
