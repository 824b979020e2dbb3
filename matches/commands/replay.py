"""`hsm-soccer replay DIR`: a video of a played match, rendered from its log (DIR/match.mlog)."""

from __future__ import annotations

import argparse
import os
import sys


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay",
        help="render a video of a played match from its log (DIR/match.mlog), "
        "without re-simulating: any match, also one played without --video",
    )
    p.add_argument(
        "dir",
        metavar="DIR",
        help="the --out folder of `hsm-soccer match` (or one match's folder of a tournament or ablation)",
    )
    p.add_argument("--fps", type=int, default=25, help="frames per second of the video (default 25)")
    p.add_argument(
        "--camera",
        default="wide",
        help="wide (the whole field from the side, default), follow (closer, with the ball), "
        "robot:NAME (closer, with that robot, e.g. robot:home_1) or head:NAME (its head camera)",
    )
    p.add_argument(
        "--beliefs",
        action="store_true",
        help="draw each robot's beliefs over the picture: its ball estimate (a ring) and its own pose "
        "(an arrow on the turf), in its team's colour",
    )
    p.add_argument(
        "--from",
        dest="t_from",
        type=float,
        default=None,
        metavar="S",
        help="first simulated second to show (the 'sim' clock of the video's header)",
    )
    p.add_argument("--to", dest="t_to", type=float, default=None, metavar="S", help="last simulated second to show")
    p.add_argument(
        "--out",
        default=None,
        metavar="FILE.mp4",
        help="the video to write (default DIR/replay.mp4, or a name that says the camera and range)",
    )
    p.add_argument(
        "--highlights",
        action="store_true",
        help="instead of one video: a clip of each goal and shot (DIR/highlights/goal_N.mp4, "
        "shot_N.mp4, from --before s before it to --after s after)",
    )
    p.add_argument("--before", type=float, default=6.0, help="highlight seconds before a goal (default 6)")
    p.add_argument("--after", type=float, default=3.0, help="highlight seconds after a goal (default 3)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.recording.match_log import MatchLogError, open_match_log
    from matches.recording.replay import ReplayOptions, check_video_path, default_video_name, replay

    options = ReplayOptions(fps=args.fps, camera=args.camera, t_from=args.t_from, t_to=args.t_to, beliefs=args.beliefs)
    try:
        open_match_log(args.dir)  # before anything is written: a folder without a usable log is one line
        if args.highlights:
            from matches.recording.highlights import write_highlights

            clips = write_highlights(args.dir, options, before_s=args.before, after_s=args.after)
            for clip in clips:
                print(f"  {clip['path']}  ({clip['frames']} frames, {clip['kind']} at {clip['t']:.1f} s)")
            if not clips:
                print(f"  no goals or shots in {args.dir}: no highlights written")
            return 0
        out = args.out or os.path.join(args.dir, default_video_name(options))
        check_video_path(out)
        written = replay(args.dir, out, options, progress=_progress if sys.stderr.isatty() else None)
    except MatchLogError as exc:
        print(f"hsm-soccer replay: error: {exc}", file=sys.stderr)
        return 2
    note = " (the log ends early: the match was stopped)" if written["truncated_log"] else ""
    print(
        f"  {written['path']}  ({written['frames']} frames at {written['fps']} fps, "
        f"{written['from_s']:.1f}-{written['to_s']:.1f} s, camera {written['camera']}){note}"
    )
    return 0


def _progress(done: int, total: int) -> None:
    print(f"\r  frame {done}/{total}", end="", file=sys.stderr, flush=True)
    if done + 250 >= total:
        print(file=sys.stderr)
