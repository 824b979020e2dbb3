"""`hsm-soccer match`: a 3v3 match that writes result.json, and optionally match.mp4 and match.rrd."""

from __future__ import annotations

import argparse
import os
import sys

from matches.recording.camera_policy import CAMERA_POLICIES, DEFAULT_CAMERA_POLICY


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("match", help="run a match; writes DIR/result.json, match.mp4, match.rrd")
    p.add_argument(
        "--seconds",
        type=float,
        default=None,
        help="simulated seconds of a one-half match, READY and SET included (default 60)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--out",
        required=True,
        help="output folder (a finished match already there is kept: the command refuses unless --overwrite)",
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="replace a finished match already in --out (its result.json, video, recording, report)",
    )
    p.add_argument(
        "--perception",
        default="camera",
        choices=["camera", "oracle", "noisy-oracle"],
        help="camera: robots act on their head cameras; oracle modes read simulator truth",
    )
    p.add_argument(
        "--video",
        action="store_true",
        help="write an H.264 broadcast video (match.mp4), rendered from the match log by a process "
        "of its own while the match plays",
    )
    p.add_argument("--video-fps", type=int, default=25, help="the video's frames per second (default 25)")
    p.add_argument(
        "--video-camera",
        default="follow",
        help="follow (default: closer, with the ball), wide (the whole field), robot:NAME or head:NAME",
    )
    p.add_argument("--no-rerun", action="store_true", help="do not write the rerun recording (match.rrd)")
    p.add_argument(
        "--no-log",
        action="store_true",
        help="do not write the match log (match.mlog), which `hsm-soccer replay` renders videos from "
        "(with --video it is written all the same: the video is rendered from it)",
    )
    p.add_argument(
        "--rerun-cameras",
        default=DEFAULT_CAMERA_POLICY,
        choices=list(CAMERA_POLICIES),
        help="head-camera images in match.rrd: low (default) 2 per robot per second, which keeps a "
        "full 2 x 10 min match's recording under 150 MB; full: every frame (15 Hz, ~5x larger); "
        "none: no images",
    )
    p.add_argument("--no-report", action="store_true", help="do not write the HTML report (report.html)")
    p.add_argument(
        "--no-highlights",
        action="store_true",
        help="do not cut a clip of each goal from the log (DIR/highlights/goal_N.mp4)",
    )
    p.add_argument(
        "--live",
        nargs="?",
        const="auto",
        default=None,
        metavar="native|web",
        help="watch the match as it plays: rerun's viewer where a display exists, else (or with "
        "'web') rerun's web viewer on a local port, whose address is printed",
    )
    p.add_argument("--live-port", type=int, default=9090, help="the web viewer's port with --live web (default 9090)")
    p.add_argument(
        "--live-grpc-port", type=int, default=9876, help="the port the live recording streams from (default 9876)"
    )
    p.add_argument("--home", help="home team TOML file (default: the default team, 3 robots)")
    p.add_argument("--away", help="away team TOML file")
    p.add_argument(
        "--halves",
        type=int,
        default=1,
        choices=[1, 2],
        help="2: the rules' game, two halves of --half-seconds with a break; teams change ends",
    )
    p.add_argument(
        "--half-seconds",
        type=float,
        default=None,
        help=f"seconds of PLAYING per half, the clock stopped outside PLAYING (default {RULES_HALF_SECONDS:g} "
        "with --halves 2); the match runs until FINISHED. Not with --seconds",
    )
    p.add_argument(
        "--half-time-seconds",
        type=float,
        default=None,
        help="the half-time break with --halves 2 (default 5; the rules: 300)",
    )
    p.add_argument(
        "--entry",
        choices=["formation", "touchline"],
        default="formation",
        help="how robots start: at their kick-off positions, pose known (default), or KidSize: on the touch "
        "line of their own half, walking in at READY, localization from the team's entry points",
    )
    p.add_argument("--message-rate", type=float, default=4.0, help="team messages per robot per second")
    p.add_argument("--message-latency", type=float, default=0.1, help="team message latency, seconds")
    p.add_argument("--message-loss", type=float, default=0.05, help="probability a team message is lost")
    p.set_defaults(func=run)


#: A KidSize half: 10 minutes of PLAYING.
RULES_HALF_SECONDS = 600.0
DEFAULT_SECONDS = 60.0


def match_length(
    halves: int, seconds: float | None, half_seconds: float | None, half_time_seconds: float | None
) -> dict:
    """MatchSetup's length fields from the flags. `--seconds` is a one-half match's whole
    simulated time (as it always was); `--half-seconds` is PLAYING per half. One or the other."""
    if seconds is not None and half_seconds is not None:
        raise ValueError(
            "give --seconds (a one-half match's simulated time) or --half-seconds (PLAYING per half), not both"
        )
    if halves == 1 and half_time_seconds is not None:
        raise ValueError("--half-time-seconds needs --halves 2")
    if halves == 2 and seconds is not None:
        raise ValueError(
            "--seconds is a one-half match's simulated time; with --halves 2 give --half-seconds "
            f"(PLAYING per half, default {RULES_HALF_SECONDS:g})"
        )
    if halves == 2 and half_seconds is None:
        half_seconds = RULES_HALF_SECONDS
    out: dict = {"seconds": DEFAULT_SECONDS if seconds is None else seconds, "half_seconds": half_seconds}
    if half_time_seconds is not None:
        out["half_time_seconds"] = half_time_seconds
    return out


def run(args: argparse.Namespace) -> int:
    from matches.play.match import MatchSetup, run_match
    from matches.robot.messages import MessageConfig
    from matches.recording.output_dir import match_bytes, prepare_match_dir
    from matches.recording.live import LiveConfig
    from matches.play.team_file import load_team_file

    length = match_length(args.halves, args.seconds, args.half_seconds, args.half_time_seconds)
    setup = MatchSetup(
        **length,
        seed=args.seed,
        out_dir=args.out,
        perception=args.perception,
        video=args.video,
        video_fps=args.video_fps,
        video_camera=args.video_camera,
        highlights=not args.no_highlights,
        rerun=not args.no_rerun,
        match_log=not args.no_log,
        rerun_cameras=args.rerun_cameras,
        home=load_team_file(args.home),
        away=load_team_file(args.away),
        halves=args.halves,
        entry=args.entry,
        progress=sys.stderr.isatty(),
        messages=MessageConfig(rate_hz=args.message_rate, latency_s=args.message_latency, loss=args.message_loss),
        live=None
        if args.live is None
        else LiveConfig(args.live, web_port=args.live_port, grpc_port=args.live_grpc_port),
    )
    # Before any simulation: a bad --out is one clear error, and what it replaces is said.
    prepare_match_dir(
        args.out,
        overwrite=args.overwrite,
        need_bytes=match_bytes(
            setup.planned_seconds(),
            rerun=setup.rerun,
            video=args.video,
            perception=args.perception,
            cameras=args.rerun_cameras,
            match_log=setup.match_log,
        ),
        log=lambda line: print(line, file=sys.stderr),
    )
    result = run_match(setup)
    if not args.no_report:  # also after Ctrl-C: the partial result gets its report
        from matches.report import write_report

        write_report(args.out)
    score = result["score"]
    print(
        f"home {score.get('home', 0)} : {score.get('away', 0)} away   "
        f"{result['sim_seconds']:.1f} s simulated in {result['wall_seconds']:.1f} s "
        f"({result['real_time_factor']}x real time){'  [interrupted]' if result['partial'] else ''}"
    )
    for name in ("result.json", "report.html", "match.mp4", "match.rrd"):
        path = os.path.join(args.out, name)
        if os.path.exists(path):
            print(f"  {path}")
    return 130 if result["interrupted"] else 0
