"""`hsm-soccer tournament`: N seeded matches between two team files, in parallel; DIR/summary.json."""

from __future__ import annotations

import argparse
import sys


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tournament", help="N seeded matches in parallel (process pool or Ray); DIR/summary.json")
    p.add_argument("--home", help="home team TOML file (default: the default team)")
    p.add_argument("--away", help="away team TOML file (default: the default team)")
    p.add_argument("--matches", type=int, default=10, help="number of matches (seeds SEED .. SEED+N-1)")
    p.add_argument("--workers", type=int, default=2, help="matches played at once")
    p.add_argument(
        "--backend",
        default="local",
        choices=["local", "ray"],
        help="local: a process pool on this machine; ray: Ray tasks (pip install 'hsm-soccer[ray]')",
    )
    p.add_argument(
        "--ray-address",
        default=None,
        help="a running Ray cluster ('auto' or host:port); default: a local Ray instance with --workers CPUs",
    )
    p.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per match (default 60)")
    p.add_argument("--perception", default="camera", choices=["camera", "oracle", "noisy-oracle"])
    p.add_argument("--seed", type=int, default=0, help="seed of the first match")
    p.add_argument(
        "--entry",
        choices=["formation", "touchline"],
        default="formation",
        help="how robots start (as hsm-soccer match --entry): at their kick-off positions, or on "
        "their own half's touch line, walking in at READY",
    )
    p.add_argument(
        "--rerun",
        action="store_true",
        help="write each match's rerun recording (head-camera images as match's default, --rerun-cameras low)",
    )
    p.add_argument("--video", action="store_true", help="write each match's broadcast video")
    p.add_argument("--no-report", action="store_true", help="do not write the HTML reports (report.html)")
    p.add_argument("--out", required=True, help="output folder: summary.json, matches/seed_<k>/result.json")
    p.set_defaults(func=run)


def play_lines(play: dict) -> list[str]:
    """The summary's play figures, one a line: mean [95 % CI] per 10 minutes of PLAYING."""
    from matches.play.play_figures import SUMMARY_FIGURES

    lines = [
        f"play, per 10 min of PLAYING (mean [95 % CI] over matches); "
        f"{play['goalless_matches']['count']} of {play['goalless_matches']['of']} matches 0:0"
    ]
    for key, label in SUMMARY_FIGURES.items():
        stat = play.get(key) or {}
        ci = stat.get("ci95")
        lines.append(f"  {label}: {stat.get('mean')}" + (f" [{ci[0]}, {ci[1]}]" if ci else ""))
    return lines


def run(args: argparse.Namespace) -> int:
    from matches.recording.output_dir import match_bytes, prepare_dir
    from matches.experiments.tournament import TournamentConfig, run_tournament

    config = TournamentConfig(
        home=args.home,
        away=args.away,
        matches=args.matches,
        workers=args.workers,
        backend=args.backend,
        seconds=args.seconds,
        perception=args.perception,
        seed=args.seed,
        out_dir=args.out,
        rerun=args.rerun,
        video=args.video,
        ray_address=args.ray_address,
        entry=args.entry,
    )
    # Before any match: a bad --out is one clear error. Finished matches in it are kept (resumed).
    prepare_dir(
        args.out,
        config.matches
        * match_bytes(config.seconds, rerun=config.rerun, video=config.video, perception=config.perception),
    )
    s = run_tournament(config, log=lambda line: print(line, file=sys.stderr))
    gd = s["goal_difference"]
    print(
        f"{s['matches_finished']}/{s['matches_requested']} matches in {s['wall_seconds']:.1f} s: "
        f"home {s['wins']} W {s['draws']} D {s['losses']} L (win rate {s['win_rate']}, 95 % CI "
        f"{s['win_rate_ci95']}); goals {s['goals']['home']}:{s['goals']['away']}, goal difference "
        f"{gd['mean']} per match (95 % CI {gd['ci95']}); mean {s['real_time_factor_mean']}x real time"
    )
    for line in play_lines(s["play"]):
        print("  " + line)
    if s["failed"]:
        print(f"failed after a retry: seeds {[f['seed'] for f in s['failed']]} (see matches/seed_<k>/error.json)")
    print(f"  {args.out}/summary.json")
    if not args.no_report:
        from matches.report import write_report

        print(f"  {write_report(args.out)}")
    return 1 if s["failed"] else 0
