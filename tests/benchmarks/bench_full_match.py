"""Benchmark: one full-length match from the CLI, its memory over time, wall time and output sizes.

    python tests/benchmarks/bench_full_match.py --out DIR [--json FILE] -- [match options]

Everything after ``--`` goes to ``hsm-soccer match`` unchanged, for example
``-- --halves 2 --half-seconds 600 --perception camera --video --seed 0``. The match runs as its
own process, so the figures are what a user's run costs. Every ``--poll`` seconds the script reads
the process's resident memory (/proc) and how far the match has got (the ``sim_seconds`` of the
result.json the runner checkpoints every 5 simulated seconds). It prints, and writes with --json:
peak RSS, RSS at simulated minutes 2, 10 and 20, growth after minute 2 (of the match process while
the match plays; apart, of its children, the video worker, until they end), the match process's
peak after play (the report and the highlight clips are made once the last second is played; a
one-off, not growth), wall time, real-time factor, the sizes of result.json, match.mp4 and
match.rrd, and the robot faults the match logged (a physics reset is one). Prints numbers; not a
test. Linux only (it reads /proc).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

MINUTE_MARKS = (2, 10, 20)
OUTPUT_FILES = ("result.json", "match.mp4", "match.rrd", "match.mlog", "report.html")


@dataclass
class Sample:
    wall_s: float
    sim_s: float
    rss_mb: float  # the match process
    worker_rss_mb: float = 0.0  # its child processes (the video worker), summed


@dataclass
class Figures:
    command: list[str]
    returncode: int
    wall_s: float
    sim_s: float
    real_time_factor: float | None
    peak_rss_mb: float
    rss_at_minute_mb: dict[str, float | None]
    #: from minute 2 to the end of play: the highest RSS over the first, less one
    growth_after_minute_2: float | None
    #: the match process once its last second was played (report, highlight clips, closing files)
    after_play_peak_rss_mb: float | None
    worker_peak_rss_mb: float
    worker_rss_at_minute_mb: dict[str, float | None]
    worker_growth_after_minute_2: float | None
    file_mb: dict[str, float | None]
    score: dict[str, int] = field(default_factory=dict)
    halves: int | None = None
    faults: list[str] = field(default_factory=list)
    samples: list[Sample] = field(default_factory=list)


def _status_kb(pid: int, key: str) -> float | None:
    """A VmRSS/VmHWM figure of a live process in kB, or None once it has gone."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return float(line.split()[1])
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return None


def _children(pid: int) -> list[int]:
    """The process's direct children (the video worker), from /proc."""
    found = []
    try:
        for task in Path(f"/proc/{pid}/task").iterdir():
            found += [int(c) for c in (task / "children").read_text().split()]
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        pass
    return found


def _sim_seconds(result_path: Path) -> float | None:
    try:
        return float(json.loads(result_path.read_text())["sim_seconds"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _rss_at(samples: list[Sample], sim_s: float) -> float | None:
    """The first sample taken at or after `sim_s` simulated seconds."""
    return next((s.rss_mb for s in samples if s.sim_s >= sim_s), None)


def measure(out_dir: Path, match_args: list[str], poll_s: float) -> Figures:
    exe = shutil.which("hsm-soccer") or sys.exit("hsm-soccer is not on PATH: activate the project's venv first")
    cmd = [exe, "match", "--out", str(out_dir), *match_args]
    result_path = out_dir / "result.json"
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    samples: list[Sample] = []
    peak_kb = worker_peak_kb = 0.0
    last_sim = 0.0
    while proc.poll() is None:
        rss = _status_kb(proc.pid, "VmRSS")
        peak_kb = max(peak_kb, _status_kb(proc.pid, "VmHWM") or 0.0)
        children = _children(proc.pid)
        worker_kb = sum(_status_kb(c, "VmRSS") or 0.0 for c in children)
        worker_peak_kb = max(worker_peak_kb, sum(_status_kb(c, "VmHWM") or 0.0 for c in children))
        sim = _sim_seconds(result_path)
        if sim is not None:
            last_sim = sim
        if rss is not None:
            samples.append(
                Sample(
                    round(time.perf_counter() - start, 1), last_sim, round(rss / 1024, 1), round(worker_kb / 1024, 1)
                )
            )
        time.sleep(poll_s)
    wall = time.perf_counter() - start
    tail = proc.stdout.read() if proc.stdout else ""
    result = json.loads(result_path.read_text()) if result_path.exists() else {}
    sim = float(result.get("sim_seconds", last_sim))
    at = {str(m): _rss_at(samples, 60.0 * m) for m in MINUTE_MARKS}
    # The last checkpoint is written as play ends: samples at that simulated second are after play.
    playing = [s.rss_mb for s in samples if 120.0 <= s.sim_s < sim]
    after_play = [s.rss_mb for s in samples if s.sim_s >= sim]
    growth = (max(playing) - playing[0]) / playing[0] if playing else None
    worker_after_2 = [s.worker_rss_mb for s in samples if s.sim_s >= 120.0 and s.worker_rss_mb > 0]
    worker_growth = ((max(worker_after_2) - worker_after_2[0]) / worker_after_2[0]) if worker_after_2 else None
    faults = [f"{name}: {f}" for name, robot in result.get("robots", {}).items() for f in robot.get("faults", [])]
    sizes = {
        name: round((out_dir / name).stat().st_size / 1e6, 2) if (out_dir / name).exists() else None
        for name in OUTPUT_FILES
    }
    if proc.returncode != 0:
        print(tail[-2000:], file=sys.stderr)
    return Figures(
        command=cmd,
        returncode=proc.returncode,
        wall_s=round(wall, 1),
        sim_s=sim,
        real_time_factor=round(sim / wall, 3) if wall > 0 else None,
        peak_rss_mb=round(peak_kb / 1024, 1),
        rss_at_minute_mb=at,
        worker_peak_rss_mb=round(worker_peak_kb / 1024, 1),
        worker_rss_at_minute_mb={
            str(m): next((s.worker_rss_mb for s in samples if s.sim_s >= 60.0 * m), None) for m in MINUTE_MARKS
        },
        worker_growth_after_minute_2=round(worker_growth, 4) if worker_growth is not None else None,
        growth_after_minute_2=round(growth, 4) if growth is not None else None,
        after_play_peak_rss_mb=max(after_play) if after_play else None,
        file_mb=sizes,
        score=result.get("score", {}),
        halves=len(result.get("halves", []) or []) or None,
        faults=faults,
        samples=samples,
    )


def main() -> int:
    argv = sys.argv[1:]
    match_args = argv[argv.index("--") + 1 :] if "--" in argv else []
    own = argv[: argv.index("--")] if "--" in argv else argv
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, type=Path, help="the match's output folder (must not hold a finished match)")
    p.add_argument("--json", type=Path, help="also write the figures (with every sample) here")
    p.add_argument("--poll", type=float, default=2.0, help="seconds between memory samples")
    args = p.parse_args(own)
    if not Path("/proc/self/status").exists():
        p.error("this benchmark reads /proc: run it on Linux")
    fig = measure(args.out, match_args, args.poll)
    summary = {k: v for k, v in asdict(fig).items() if k != "samples"}
    print(json.dumps(summary, indent=2))
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(asdict(fig), indent=2))
        os.replace(tmp, args.json)
    return fig.returncode


if __name__ == "__main__":
    sys.exit(main())
