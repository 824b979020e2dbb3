"""`hsm-soccer bench`: the same 3v3 scene run several ways, each in its own process.

- physics: the 3v3 world with every robot holding its standing pose on its servos, no
  controllers, no referee: MuJoCo alone, the limit a match can approach;
- oracle: a match whose robots read simulator truth (no cameras), no video, no recording;
- camera: a match on head cameras (6 robots, 15 Hz each), no video, no recording;
- camera+outputs: the camera match with the broadcast video (match.mp4) and rerun (match.rrd).

Each configuration runs in a fresh child process, so its peak memory (getrusage's ru_maxrss of
that child) is its own and one configuration's caches cannot speed up another. The matches run
with a matches.play.profiler.StageTimer, which reports where the wall time went.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time

CONFIGS = ("physics", "oracle", "camera", "camera+outputs")


def _physics_only(seconds: float) -> dict:
    import mujoco
    import numpy as np

    from gait import JOINTS
    from matches.play.match import MatchSetup, _world
    from matches.play.profiler import StageTimer
    from robot_models.robot_io import RobotIO

    world = _world(MatchSetup())
    data = world.make_data()
    for team in world.config.teams:
        pose = team.description.standing_pose()
        targets = np.array([pose[j] for j in JOINTS])
        for r in team.robots:
            RobotIO(world.model, f"{team.name}_{r.number}/").write(data, targets)
    timer = StageTimer()
    steps = int(round(seconds / world.model.opt.timestep))
    t0 = time.perf_counter()
    with timer.stage("physics"):
        for _ in range(steps):
            mujoco.mj_step(world.model, data)
    wall = time.perf_counter() - t0
    return {"sim_seconds": round(float(data.time), 3), "wall_seconds": round(wall, 3), "stages": timer.report()}


def _match(name: str, seconds: float, seed: int) -> dict:
    from matches.play.match import MatchSetup, run_match
    from matches.play.profiler import StageTimer

    outputs = name == "camera+outputs"
    perception = "oracle" if name == "oracle" else "camera"
    timer = StageTimer()
    with tempfile.TemporaryDirectory(prefix="hsm-bench-") as out:
        setup = MatchSetup(
            seconds=seconds,
            seed=seed,
            perception=perception,
            video=outputs,
            rerun=outputs,
            out_dir=out if outputs else None,
        )
        result = run_match(setup, timer=timer)
        sizes = {f: os.path.getsize(os.path.join(out, f)) for f in os.listdir(out)} if outputs else {}
    return {
        "sim_seconds": result["sim_seconds"],
        "wall_seconds": result["wall_seconds"],
        "score": result["score"],
        "stages": timer.report(),
        "output_bytes": sizes,
    }


def run_child(name: str, seconds: float, seed: int) -> dict:
    """One configuration, in this process (the child of `run_bench`)."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    t0 = time.perf_counter()
    out = _physics_only(seconds) if name == "physics" else _match(name, seconds, seed)
    wall = out["wall_seconds"]
    out.update(
        config=name,
        real_time_factor=round(out["sim_seconds"] / wall, 3) if wall > 0 else None,
        process_seconds=round(time.perf_counter() - t0, 3),
        peak_rss_mb=round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1),
    )
    return out


def run_bench(seconds: float, seed: int = 1, configs: tuple[str, ...] = CONFIGS, log=lambda line: None) -> dict:
    """Runs each configuration in a child process; returns the report (see `format_report`)."""
    for name in configs:
        if name not in CONFIGS:
            raise ValueError(f"unknown bench configuration {name!r}; known: {', '.join(CONFIGS)}")
    rows = {}
    for name in configs:
        log(f"running {name} ({seconds:g} s simulated) ...")
        proc = subprocess.run(
            [sys.executable, "-m", "matches.experiments.bench", name, repr(float(seconds)), str(seed)],
            capture_output=True,
            text=True,
        )
        lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
        if proc.returncode != 0 or not lines:
            raise RuntimeError(f"bench configuration {name} failed (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
        rows[name] = json.loads(lines[-1])
    base = rows.get("physics", {}).get("wall_seconds")
    for row in rows.values():
        row["wall_vs_physics"] = round(row["wall_seconds"] / base, 2) if base else None
    report = {"seconds": seconds, "seed": seed, "cpus": os.cpu_count(), "configs": rows}
    if "camera" in rows and "camera+outputs" in rows:
        report["outputs_overhead"] = round(
            rows["camera+outputs"]["wall_seconds"] / rows["camera"]["wall_seconds"] - 1.0, 3
        )
    return report


def format_report(report: dict) -> str:
    rows = report["configs"]
    lines = [
        f"{report['seconds']:g} s simulated per configuration, seed {report['seed']}, "
        f"{report['cpus']} CPUs; each configuration in its own process",
        f"{'configuration':16s} {'wall s':>8s} {'x real time':>12s} {'x physics':>10s} {'peak MB':>8s}",
    ]
    for name, r in rows.items():
        lines.append(
            f"{name:16s} {r['wall_seconds']:8.2f} {r['real_time_factor']:12.2f} "
            f"{(r['wall_vs_physics'] or 0):10.2f} {r['peak_rss_mb']:8.0f}"
        )
    if "outputs_overhead" in report:
        lines.append(f"video + rerun add {100 * report['outputs_overhead']:.0f} % to the camera match")
    stages: list[str] = []
    for r in rows.values():
        stages += [s for s in r["stages"] if s not in stages]
    lines.append("")
    lines.append("where the wall time goes (seconds, % of the configuration's wall time):")
    lines.append(f"{'stage':24s}" + "".join(f"{name:>22s}" for name in rows))
    for s in stages + ["(not instrumented)"]:
        cells = []
        for r in rows.values():
            if s == "(not instrumented)":
                sec = r["wall_seconds"] - sum(v["seconds"] for v in r["stages"].values())
            else:
                sec = r["stages"].get(s, {}).get("seconds")
            cells.append(f"{'-':>22s}" if sec is None else f"{sec:13.2f} {100 * sec / r['wall_seconds']:6.1f} %")
        lines.append(f"{s:24s}" + "".join(cells))
    lines.append(
        "perception.render: the match thread's share (scene building, waiting for a frame); the "
        "rasterising runs on the render thread, on the other core"
    )
    return "\n".join(lines)


if __name__ == "__main__":  # the child: python -m matches.experiments.bench CONFIG SECONDS SEED
    print(json.dumps(run_child(sys.argv[1], float(sys.argv[2]), int(sys.argv[3]))))
