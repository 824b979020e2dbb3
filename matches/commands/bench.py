"""`hsm-soccer bench`: physics only, an oracle match and a camera match (and one with video and
rerun), each in its own process: wall time, real-time factor, ratio to physics-only, peak memory
and where the time goes."""

from __future__ import annotations

import argparse
import sys


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="time physics-only, oracle and camera 3v3 matches; where the time goes")
    p.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per configuration (default 20)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", help="also write the report as JSON to this file")
    p.add_argument(
        "--configs", default=None, help="comma-separated subset of physics,oracle,camera,camera+outputs (default: all)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.experiments.bench import CONFIGS, format_report, run_bench
    from matches.play.results import write_json_atomic

    if not args.seconds > 0:
        raise ValueError(f"--seconds must be positive, got {args.seconds}")
    configs = tuple(c.strip() for c in args.configs.split(",")) if args.configs else CONFIGS
    report = run_bench(args.seconds, args.seed, configs, log=lambda line: print(line, file=sys.stderr))
    print(format_report(report))
    if args.json:
        write_json_atomic(args.json, report)
    return 0
