"""`hsm-soccer view DIR`: opens a finished (or partial) match's rerun recording, DIR/match.rrd."""

from __future__ import annotations

import argparse
import os
import socket
import subprocess
import time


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
    quiet = subprocess.DEVNULL if web else None
    viewer = subprocess.Popen(command, stdout=quiet, stderr=quiet)
    try:
        if web:  # the address only once both servers answer: a browser sent there earlier is refused
            for port in (args.port, args.grpc_port):
                if not _wait_until_listening(port, viewer, VIEWER_START_S):
                    viewer.terminate()
                    raise ValueError(
                        f"rerun's web viewer did not start serving on port {port} within {VIEWER_START_S} s"
                    )
            print(f"  open {config.web_url}   (Ctrl-C stops the viewer)", flush=True)
        return viewer.wait()
    except KeyboardInterrupt:
        viewer.wait(timeout=10)
        return 0


#: s to wait for rerun's viewer to serve (it starts in about a second; a loaded CI box is slower).
VIEWER_START_S = 60.0


def _wait_until_listening(port: int, process: subprocess.Popen, timeout_s: float) -> bool:
    """Whether 127.0.0.1:`port` accepts a connection before `timeout_s` passes or `process` ends."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and process.poll() is None:
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            probe.settimeout(0.5)
            if probe.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.1)
    return False
