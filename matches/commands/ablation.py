"""`hsm-soccer ablation`: each ablation variant against the default team; DIR/ablation.json and .md."""

from __future__ import annotations

import argparse
import sys


def register(sub: argparse._SubParsersAction) -> None:
    from matches.experiments.ablation import DEFAULT_SECONDS

    p = sub.add_parser(
        "ablation", help="the paper's design vs. its ablations (docs/ablation.md); DIR/ablation.json, DIR/ablation.md"
    )
    p.add_argument("--matches", type=int, default=20, help="matches per variant (seeds SEED .. SEED+N-1)")
    p.add_argument("--workers", type=int, default=2, help="matches played at once")
    p.add_argument(
        "--seconds",
        type=float,
        default=DEFAULT_SECONDS,
        help=f"simulated seconds per match (default {DEFAULT_SECONDS:g}: 4 x 20 matches in "
        "45 min on 2 workers, measured)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the first match")
    p.add_argument("--perception", default="camera", choices=["camera", "oracle", "noisy-oracle"])
    p.add_argument(
        "--backend",
        default="local",
        choices=["local", "ray"],
        help="local: a process pool on this machine; ray: Ray tasks (pip install 'hsm-soccer[ray]')",
    )
    p.add_argument("--ray-address", default=None, help="a running Ray cluster ('auto' or host:port)")
    p.add_argument(
        "--out", required=True, help="output folder: ablation.json, ablation.md, <variant>/matches/seed_<k>/result.json"
    )
    p.add_argument("--no-report", action="store_true", help="do not write the HTML reports (report.html)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.experiments.ablation import VARIANTS, AblationConfig, run_ablation
    from matches.recording.output_dir import match_bytes, prepare_dir

    config = AblationConfig(
        matches=args.matches,
        workers=args.workers,
        seconds=args.seconds,
        seed=args.seed,
        perception=args.perception,
        backend=args.backend,
        out_dir=args.out,
        ray_address=args.ray_address,
    )
    config.tournament()  # the settings' errors first
    # Before any match: a bad --out is one clear error. Finished matches in it are kept (resumed).
    prepare_dir(args.out, len(VARIANTS) * config.matches * match_bytes(config.seconds))
    doc = run_ablation(config, log=lambda line: print(line, file=sys.stderr))
    for v in doc["variants"]:
        print(
            f"{v['name']:17s} {v['wins']} W {v['draws']} D {v['losses']} L  goals "
            f"{v['goals_for']['mean']} : {v['goals_against']['mean']} per match  "
            f"active {v['active_behaviors_per_tick']['mean']} of {v['total_behaviors']}  "
            f"CPU {v['behavior_cpu_ms_per_tick']['mean']} ms/tick"
            + (f"  ({v['failed']} failed)" if v["failed"] else "")
        )
    print(f"{doc['wall_seconds']:.0f} s\n  {args.out}/ablation.json\n  {args.out}/ablation.md")
    if not args.no_report:
        from matches.report import write_report

        print(f"  {write_report(args.out)}")
    return 1 if any(v["failed"] for v in doc["variants"]) else 0
