"""The match video, rendered from the match log in a process of its own while the match plays.

`match --video` starts it (`VideoWorker`), so the broadcast's rendering and encoding do not take
the match thread's time: the worker follows DIR/match.mlog as it grows (`replay.follow`) and
writes DIR/match.mp4, the frames `hsm-soccer replay DIR` gives. The match closes its log at the
end and waits for the worker to finish the last seconds.

    python -m matches.recording.video_worker DIR OUT.mp4 --fps 25 --camera follow --parent PID
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys


class VideoWorker:
    """The worker process of one match; `finish` waits for its video."""

    def __init__(self, folder: str, out_path: str, fps: int, camera: str):
        from matches.recording.replay import ReplayOptions

        ReplayOptions(fps=fps, camera=camera)  # bad options: an error here, before the match starts
        self.out_path = out_path
        self.process = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "matches.recording.video_worker",
                folder,
                out_path,
                "--fps",
                str(fps),
                "--camera",
                camera,
                "--parent",
                str(os.getpid()),
            ],
            env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")},
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
        )

    def finish(self, timeout_s: float = 1800.0) -> str | None:
        """Waits for the video (the log must be closed first); returns a problem, or None."""
        try:
            code = self.process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            return f"the video worker did not finish within {timeout_s:.0f} s and was stopped"
        except KeyboardInterrupt:  # a second Ctrl-C: stop waiting; the video holds what was rendered
            self.process.terminate()
            return "the video worker was interrupted: match.mp4 ends early"
        return None if code == 0 else f"the video worker failed (exit {code}): match.mp4 may end early"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m matches.recording.video_worker")
    parser.add_argument("folder")
    parser.add_argument("out")
    parser.add_argument("--fps", type=int, default=25)
    parser.add_argument("--camera", default="follow")
    parser.add_argument("--parent", type=int, default=None)
    args = parser.parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    from matches.recording.replay import ReplayOptions, follow

    # The match handles Ctrl-C (it closes its log, then waits for this process): ignore it here.
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        follow(args.folder, args.out, ReplayOptions(fps=args.fps, camera=args.camera), parent_pid=args.parent)
    except Exception as exc:  # one line for the match's console, not a traceback
        print(f"hsm-soccer match: video worker: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
