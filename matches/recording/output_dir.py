"""Getting an output folder (--out) ready before a command spends minutes simulating into it.

Why: a match writes as it plays (result.json checkpoints, a streamed video and recording), so a bad
--out found then loses the run, half an hour in for a full match, and a rerun into a folder that
holds a finished match would replace it without a word. `hsm-soccer match`, `tournament`,
`ablation` (and `drill --json`) therefore check their path here first. A problem is an
OutputDirError, a ValueError, which `matches.cli.main` prints as one line with a non-zero exit;
whatever will be replaced is said on the log before it is.

A folder's result.json is read by `read_result`, the one place that decides whether it holds a
finished match (the match command's refusal and the tournament's resume both ask it).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any
from collections.abc import Callable, Iterator

#: What `hsm-soccer match` writes into its folder: one match's outputs, replaced together.
MATCH_OUTPUTS = ("result.json", "match.mp4", "match.rrd", "match.mlog", "report.html")
#: ... and the folder of its goal clips (matches/recording/highlights.py).
HIGHLIGHTS_DIR = "highlights"

_MB = 1_000_000

#: Bytes per simulated second of each output, measured (seed 1): result.json ~1.8 kB/s (14 kB for
#: 8 s); match.mp4 ~32 kB/s (258 kB for 8 s, 960x540); match.rrd by its head-camera policy
#: (`--rerun-cameras`, matches/recording/camera_policy.py), the README's 30 s camera match:
#: low (the default, 2 Hz) 2.80 MB, 93 kB/s; full (15 Hz) 14.5 MB, 483 kB/s; none 1.23 MB,
#: 41 kB/s (oracle perception, which logs no images: 1.19 MB). Before the policy and the chunk
#: batching of issue 19 it was 21.4 MB (0.71 MB/s).
RESULT_BYTES_PER_S = 2_000
VIDEO_BYTES_PER_S = 50_000
RERUN_BYTES_PER_S = {"none": 45_000, "low": 100_000, "full": 500_000}
#: match.mlog (matches/recording/match_log.py): qpos and overlay text at 25 Hz, ~6 kB/s.
MATCH_LOG_BYTES_PER_S = 10_000
#: Per match on top: the HTML report and the files' slack.
MATCH_BYTES = 200_000
#: Never count on filling a disk to its last byte.
FREE_MARGIN_BYTES = 16 * _MB


class OutputDirError(ValueError):
    """An output path that cannot be used; the message is one line: the problem and the fix."""


def match_bytes(
    seconds: float,
    rerun: bool = False,
    video: bool = False,
    perception: str = "camera",
    cameras: str = "low",
    match_log: bool = True,
) -> int:
    """About how many bytes one match of `seconds` writes (a rough upper figure, see the rates).
    `cameras` is the recording's head-camera policy (`--rerun-cameras`); the oracle modes log no
    camera images whatever it says."""
    rate = RESULT_BYTES_PER_S + (VIDEO_BYTES_PER_S if video else 0) + (MATCH_LOG_BYTES_PER_S if match_log else 0)
    if rerun:
        rate += RERUN_BYTES_PER_S[cameras if perception == "camera" else "none"]
    return int(MATCH_BYTES + seconds * rate)


def _nearest_existing(path: str) -> str:
    """`path` or the nearest of its parents that exists (something always does: '/' or '.')."""
    current = os.path.abspath(path)
    while not os.path.lexists(current):
        parent = os.path.dirname(current)
        if parent == current:
            break
        current = parent
    return current


@contextmanager
def _os_errors_as(what: str, no_permission: str, otherwise: str) -> Iterator[None]:
    """Turns an OSError inside the block into one OutputDirError line: what failed, why, the fix."""
    try:
        yield
    except PermissionError:
        raise OutputDirError(f"{what}: {no_permission}; choose a folder you can write to") from None
    except OSError as exc:
        raise OutputDirError(f"{what}: {exc.strerror or exc}; {otherwise}") from None


def prepare_dir(path: str, need_bytes: int = 0, flag: str = "--out") -> None:
    """Makes sure `path` is a folder this process can write `need_bytes` into (creating it if
    needed); raises OutputDirError naming the problem and the fix otherwise."""
    if os.path.lexists(path) and not os.path.isdir(path):
        raise OutputDirError(f"{flag} {path!r} is a file, not a folder: give a new folder or an existing one")
    if not os.path.isdir(path):
        existing = _nearest_existing(path)
        if not os.path.isdir(existing):
            raise OutputDirError(
                f"cannot create {flag} {path!r}: {existing!r} is a file, not a folder; "
                "choose a path whose parents are folders"
            )
        with _os_errors_as(
            f"cannot create {flag} {path!r}", f"no permission to write in {existing!r}", "choose another folder"
        ):
            os.makedirs(path, exist_ok=True)
    # The folder exists; can this process write in it (permissions, a read-only disk)?
    with _os_errors_as(f"cannot write in {flag} {path!r}", "no permission", "free some space or choose another folder"):
        fd, probe = tempfile.mkstemp(dir=path, prefix=".write-check-")
        os.close(fd)
        os.unlink(probe)
    need = need_bytes + FREE_MARGIN_BYTES if need_bytes > 0 else 0
    free = shutil.disk_usage(path).free
    if free < need:
        raise OutputDirError(
            f"not enough space for {flag} {path!r}: {free / _MB:.0f} MB free, about "
            f"{need / _MB:.0f} MB needed; free some space, choose a folder on another disk, "
            "or write less (shorter --seconds, no video or recording)"
        )


def prepare_file(path: str, flag: str = "--json") -> None:
    """Makes sure a single output file can be written at `path` (its folder created if needed)."""
    if os.path.isdir(path):
        raise OutputDirError(f"{flag} {path!r} is a folder, not a file: give a file name")
    existing = _nearest_existing(os.path.dirname(os.path.abspath(path)))
    if not os.path.isdir(existing):
        raise OutputDirError(
            f"cannot write {flag} {path!r}: {existing!r} is a file, not a folder; "
            "choose a path whose parents are folders"
        )
    prepare_dir(os.path.dirname(os.path.abspath(path)), flag=f"{flag} {path!r}: its folder")


@dataclass(frozen=True)
class ResultFile:
    """What a folder's result.json holds.

    state: "missing"; "finished" (a JSON object with "partial": false); "partial" (one with
    "partial": true: a checkpoint of a match that did not finish); "unreadable" (it does not
    parse, is not an object, or says neither). `problem` says why for the last three.
    """

    state: str
    result: dict[str, Any] | None = None
    problem: str = ""


def read_result(folder: str) -> ResultFile:
    path = os.path.join(folder, "result.json")
    if not os.path.lexists(path):
        return ResultFile("missing")
    try:
        with open(path, encoding="utf-8") as fh:
            result = json.load(fh)
    except (OSError, ValueError) as exc:  # truncated, corrupt, not UTF-8, a folder, unreadable
        return ResultFile("unreadable", problem=f"cannot be read ({type(exc).__name__}: {exc})")
    if not isinstance(result, dict):
        return ResultFile("unreadable", problem=f"is not a JSON object (a {type(result).__name__})")
    if result.get("partial") is False:
        return ResultFile("finished", result, "holds a finished match")
    if result.get("partial") is True:
        return ResultFile("partial", result, "is partial (the match did not finish)")
    return ResultFile("unreadable", result, 'has no "partial": true/false (not a match\'s result)')


def prepare_match_dir(
    path: str, overwrite: bool = False, need_bytes: int = 0, log: Callable[[str], None] = lambda line: None
) -> None:
    """`prepare_dir` for one match's folder, then: a finished match there is kept (OutputDirError)
    unless `overwrite`; an earlier match's outputs (finished, partial or unreadable) are removed,
    and `log` says so, so that no stale video or report stays beside the new result."""
    found = read_result(path) if os.path.isdir(path) else ResultFile("missing")
    if found.state == "finished" and not overwrite:
        raise OutputDirError(
            f"--out {path!r} already holds a finished match (result.json), which is kept: "
            "choose another --out, or add --overwrite to replace it"
        )
    present = [name for name in MATCH_OUTPUTS if os.path.isfile(os.path.join(path, name))]
    if os.path.isdir(os.path.join(path, HIGHLIGHTS_DIR)):
        present.append(HIGHLIGHTS_DIR)
    freed = sum(os.path.getsize(os.path.join(path, name)) for name in present if name != HIGHLIGHTS_DIR)
    prepare_dir(path, max(0, need_bytes - freed))
    if not present:
        return
    what = {"finished": "the finished match", "partial": "the partial match"}.get(
        found.state, "an earlier match's outputs"
    )
    log(f"replacing {what} in {path} ({', '.join(present)})")
    for name in present:
        if name == HIGHLIGHTS_DIR:
            shutil.rmtree(os.path.join(path, name))
        else:
            os.remove(os.path.join(path, name))
