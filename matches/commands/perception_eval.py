"""`hsm-soccer perception-eval --frames N --seed S [--json FILE] [--localization SECONDS]`.

Renders N random scenes from a robot's head camera, runs the detectors and scores them against
ground truth (see matches/experiments/perception_eval.py); with --localization, also walks a robot along a
scripted path with camera perception and reports its pose error.
"""

from __future__ import annotations

import argparse
import json
import math


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("perception-eval", help="score the ball/goal detectors (and localization) on random scenes")
    p.add_argument("--frames", type=int, default=200, help="random scenes to render (default 200)")
    p.add_argument("--seed", type=int, default=0, help="random seed: same seed, same scenes and scores")
    p.add_argument("--json", help="write the results to this JSON file")
    p.add_argument("--width", type=int, default=320, help="camera width in pixels (default 320)")
    p.add_argument("--height", type=int, default=240, help="camera height in pixels (default 240)")
    p.add_argument(
        "--localization",
        type=float,
        default=0.0,
        metavar="SECONDS",
        help="also run the localization check for this many simulated seconds (e.g. 60)",
    )
    p.add_argument(
        "--localization-matches",
        type=int,
        default=0,
        metavar="N",
        help="also play N camera matches (seeds --seed..) with touch-line entry and a kidnap each, and report "
        "localization in them (matches/experiments/localization_eval.py)",
    )
    p.add_argument("--play-seconds", type=float, default=60.0, help="PLAYING per localization match (default 60)")
    p.add_argument(
        "--noise", choices=["on", "off"], default="on", help="the robots' own sensors in those matches (default on)"
    )
    p.add_argument(
        "--mirror",
        choices=["on", "off"],
        default="off",
        help="also turn one robot's filter to the mirror image of its pose in those matches, and report "
        "whether it finds itself (mirror_recovered_share; default off: it disturbs the play figures)",
    )
    p.add_argument("--workers", type=int, default=1, help="processes for the localization matches (default 1)")
    p.add_argument("--dump", help="folder for annotated PNGs of every scene (for looking at failures)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.experiments.perception_eval import evaluate, localization_check
    from matches.play.results import write_text_atomic
    from perception.camera import CameraConfig

    if args.frames <= 0:
        raise ValueError(f"--frames must be positive, got {args.frames}")
    if args.localization_matches < 0 or args.workers < 1:
        raise ValueError("--localization-matches must be 0 or more and --workers at least 1")
    match_config = None
    if args.localization_matches:
        from matches.experiments.localization_eval import LocalizationEvalConfig

        match_config = LocalizationEvalConfig(
            play_seconds=args.play_seconds, noise=args.noise == "on", mirror=args.mirror == "on"
        )
    if args.localization < 0 or not math.isfinite(args.localization):
        raise ValueError(f"--localization must be a non-negative number of seconds, got {args.localization}")
    config = CameraConfig(width=args.width, height=args.height)
    results = evaluate(args.frames, args.seed, config=config, dump_dir=args.dump)
    if args.localization > 0:
        results["localization"] = localization_check(args.localization, args.seed)
    if match_config is not None:
        from matches.experiments.localization_eval import localization_matches

        seeds = list(range(args.seed, args.seed + args.localization_matches))
        results["localization_matches"] = localization_matches(seeds, match_config, workers=args.workers)
    text = json.dumps(results, indent=2, sort_keys=True)
    print(text)
    if args.json:
        write_text_atomic(args.json, text + "\n")
    return 0
