"""Benchmark: what `--video` adds to a match's wall time, measured back to back.

    python tests/benchmarks/bench_video_overhead.py [--seconds 60] [--perception camera] [--repeats 2]
        [--seed 1] [--json FILE]

Plays the same match (`hsm-soccer match`, its own process each time, rerun recording and report
off, the match log on as by default) without and with `--video`, alternating, `--repeats` times
each, and prints each run's wall time, the medians and their ratio, and the video's frame count
and rate. The video is rendered by the match's worker process from the log; the figure says
what that costs the match on this machine. Prints numbers; not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def _run(out: str, args: list[str]) -> float:
    exe = shutil.which("hsm-soccer") or sys.exit("hsm-soccer is not on PATH: activate the project's venv first")
    shutil.rmtree(out, ignore_errors=True)
    start = time.perf_counter()
    subprocess.run(
        [exe, "match", "--out", out, "--no-rerun", "--no-report", *args],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return time.perf_counter() - start


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--perception", default="camera")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--json", default=None)
    args = p.parse_args()
    from matches.recording.video import probe_video

    match = ["--seconds", str(args.seconds), "--perception", args.perception, "--seed", str(args.seed)]
    runs: dict[str, list[float]] = {"without": [], "with": []}
    video = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            for name, extra in (("without", []), ("with", ["--video"])):
                out = os.path.join(tmp, name)
                wall = _run(out, match + extra)
                runs[name].append(round(wall, 2))
                print(f"  {name:7s} --video  run {k + 1}: {wall:6.1f} s", flush=True)
                if extra:
                    video = probe_video(os.path.join(out, "match.mp4"))
    medians = {name: statistics.median(walls) for name, walls in runs.items()}
    ratio = medians["with"] / medians["without"]
    report = {
        "seconds": args.seconds,
        "perception": args.perception,
        "seed": args.seed,
        "runs_s": runs,
        "median_s": medians,
        "video_overhead": round(ratio - 1.0, 4),
        "video_frames": video.get("frames"),
        "video_fps": round(video.get("frames", 0) / args.seconds, 2),
    }
    print(
        f"--video adds {100 * (ratio - 1):.1f} % (median {medians['with']:.1f} s against {medians['without']:.1f} s); "
        f"{report['video_frames']} frames, {report['video_fps']} per simulated second"
    )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
