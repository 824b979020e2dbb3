"""`hsm-soccer view DIR`: opens a finished (or partial) match's rerun recording, DIR/match.rrd."""

from __future__ import annotations

import argparse
import os
import subprocess


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "view",
        help="open a match's rerun recording (DIR/match.rrd) in rerun's viewer, "
        "or in its web viewer on a local port (--web, or where no display exists)",
    )
    p.add_argument("dir", metavar="DIR", help="the --out folder of `hsm-soccer match`, or an .rrd file")
    p.add_argument("--web", action="store_true", help="serve rerun's web viewer on --port and print its address")
    p.add_argument("--port", type=int, default=9090, help="the web viewer's port (default 9090)")
    p.add_argument("--grpc-port", type=int, default=9876, help="the port the web viewer reads the recording from")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.recording.live import LiveConfig, check_port_free, has_display, view_command

    path = args.dir if args.dir.endswith(".rrd") else os.path.join(args.dir, "match.rrd")
    if not os.path.isfile(path):
        raise ValueError(
            f"{path!r} does not exist: give the --out folder of a match played with its recording "
            "(not --no-rerun), or an .rrd file"
        )
    web = args.web or not has_display()
    config = LiveConfig("web", web_port=args.port, grpc_port=args.grpc_port)  # checks the ports' range
    if web:
        check_port_free(args.port, "--port")
        check_port_free(args.grpc_port, "--grpc-port")
    command = view_command(path, web=web, web_port=args.port, grpc_port=args.grpc_port)
    if web:
        print(f"  open {config.web_url}   (Ctrl-C stops the viewer)", flush=True)
    try:
        return subprocess.call(
            command, stdout=subprocess.DEVNULL if web else None, stderr=subprocess.DEVNULL if web else None
        )
    except KeyboardInterrupt:
        return 0
