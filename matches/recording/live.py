"""Watching a match while it plays (`match --live`) and a finished one (`hsm-soccer view DIR`).

Live: the match's rerun recording goes to a second sink, a gRPC server in the match's own process
(rerun's `GrpcServerSink`), beside the file, so match.rrd on disk is written as without --live.
A viewer connects to that server: rerun's own viewer (`native`, where a display exists) or rerun's
web viewer served on a local port (`web`, printed), which any browser on the machine opens. The
server keeps the recent part of the stream (`SERVER_MEMORY`) for a viewer that connects late.

Both stop with the match's process: what was seen stays in the viewer, and match.rrd has it all.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import urllib.parse
from dataclasses import dataclass

NATIVE, WEB, AUTO = "native", "web", "auto"
MODES = (AUTO, NATIVE, WEB)
#: What the gRPC server holds for viewers that connect late; beyond it the oldest data is dropped.
SERVER_MEMORY = "512MiB"
LOCALHOST = "127.0.0.1"


@dataclass(frozen=True)
class LiveConfig:
    """`mode`: native, web or auto (native where a display exists, else web)."""

    mode: str = AUTO
    #: The web viewer's HTTP port (`web`); the recording's gRPC server listens on `grpc_port`.
    web_port: int = 9090
    grpc_port: int = 9876

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"--live {self.mode!r}: give native, web, or nothing (native where a display exists)")
        for flag, port in (("--live-port", self.web_port), ("--live-grpc-port", self.grpc_port)):
            if not (1024 <= port <= 65535):
                raise ValueError(f"{flag} {port}: give a port between 1024 and 65535")
        if self.web_port == self.grpc_port:
            raise ValueError(f"--live-port and --live-grpc-port are both {self.web_port}: give two ports")

    def resolved(self) -> str:
        """native or web: `auto` is native where a display and rerun's viewer exist."""
        if self.mode != AUTO:
            return self.mode
        return NATIVE if has_display() and rerun_executable() else WEB

    @property
    def grpc_url(self) -> str:
        return f"rerun+http://{LOCALHOST}:{self.grpc_port}/proxy"

    @property
    def web_url(self) -> str:
        """The address to open: the web viewer, told where the recording streams from."""
        return f"http://{LOCALHOST}:{self.web_port}/?url={urllib.parse.quote(self.grpc_url, safe='')}"


def has_display() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def rerun_executable() -> str | None:
    """rerun's viewer, installed with rerun-sdk next to this Python (the venv's bin/)."""
    beside = os.path.join(os.path.dirname(sys.executable), "rerun")
    return beside if os.path.isfile(beside) else shutil.which("rerun")


def check_port_free(port: int, flag: str) -> None:
    """A port another program holds is one clear error before the match starts."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        try:
            probe.bind((LOCALHOST, port))
        except OSError:
            raise ValueError(
                f"{flag} {port}: the port is in use (another live match or viewer?); give a free one with {flag}"
            ) from None


class LiveStream:
    """The live sink of one match and its viewer; `sink` goes to the recording's `set_sinks`."""

    def __init__(self, config: LiveConfig):
        import rerun as rr

        self.config = config
        self.mode = config.resolved()
        check_port_free(config.grpc_port, "--live-grpc-port")
        if self.mode == WEB:
            check_port_free(config.web_port, "--live-port")
        self.sink = rr.GrpcServerSink(bind_ip=LOCALHOST, port=config.grpc_port, server_memory_limit=SERVER_MEMORY)
        self._viewer: subprocess.Popen | None = None

    def start_viewer(self, say=print) -> None:
        """After the sink is in place: serves the web viewer, or starts rerun's own."""
        import rerun as rr

        if self.mode == WEB:
            rr.serve_web_viewer(web_port=self.config.web_port, open_browser=False, connect_to=self.config.grpc_url)
            say(f"live: open {self.config.web_url}")
            return
        executable = rerun_executable()
        if executable is None:
            raise ValueError("--live native: rerun's viewer is not installed (pip install -e .); use --live web")
        self._viewer = subprocess.Popen(
            [executable, self.config.grpc_url],
            start_new_session=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        say(f"live: rerun's viewer started, streaming from {self.config.grpc_url}")


def view_command(path: str, web: bool, web_port: int = 9090, grpc_port: int = 9876) -> list[str]:
    """The rerun command that shows a recording file: its own viewer, or its web viewer on a port."""
    executable = rerun_executable()
    if executable is None:
        raise ValueError("rerun's viewer is not installed with this Python (pip install -e .)")
    if web:
        return [
            executable,
            "--web-viewer",
            "--web-viewer-port",
            str(web_port),
            "--port",
            str(grpc_port),
            "--bind",
            LOCALHOST,
            path,
        ]
    return [executable, path]
