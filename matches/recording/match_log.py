"""The match log (DIR/match.mlog): what a video needs, written as the match runs, so that any match
can be rendered after the fact (`hsm-soccer replay`), also one played without `--video`.

Why this shape: a video frame is a function of the simulator's positions (qpos: with the model,
`mj_kinematics` gives every body, geom and camera pose) and of the overlay text (the header with
score, clock and game state: matches.recording.broadcast.Scoreboard; each robot's label with its role and
state). So the log keeps, at
`rate_hz` (25 Hz, a video's rate), the whole model's qpos (to 10 um / 10 urad, QPOS_UNIT) and
those strings, and once the compiled world itself (MJB, so that a replay needs neither the team
files nor the code version that built the world). Frames are grouped into chunks of
`chunk_seconds`, each compressed on its own (zlib, after `_pack_qpos`) and appended as one record
with its length and CRC.

File: the 8-byte MAGIC, then records `tag (1 byte) | payload length (u32) | crc32 (u32) | payload`:

- `M`: zlib'd JSON (format version, rate, nq, robots in label order, MuJoCo version, the match's config);
- `W`: the compiled world, zlib'd MJB;
- `E`: the end (empty): the match closed its log; a log without it is still being written, or
  its match was killed;
- `C`: a chunk: `t_first, t_last (f64), frames (u32)` then zlib'd
  `text length (u32) | JSON {"boards": [Scoreboard.to_json(), ...], "labels": [[per robot], ...],
  "beliefs": [{robot: [ball x, y, confidence, pose x, y, yaw]}, ...]} |
  times f64[n] | qpos (_pack_qpos, 4 n nq bytes)`.

Records are only ever appended, each with one write and a flush, so a match killed at any point
leaves a log that reads up to its last whole chunk (a torn last record fails its length or CRC
check and is left out: `MatchLog.truncated`); a Ctrl-C loses nothing (the runner closes the log).
"""

from __future__ import annotations

import json
import os
import struct
import zlib
from dataclasses import dataclass

import mujoco
import numpy as np

from matches.recording.broadcast import Scoreboard

LOG_NAME = "match.mlog"
MAGIC = b"HSMLOG\x00\x01"
FORMAT_VERSION = 1
_RECORD = struct.Struct("<cII")  # tag, payload length, crc32 of the payload
_CHUNK = struct.Struct("<ddI")  # t_first, t_last, frames
_TEXT_LEN = struct.Struct("<I")
_ZLIB_LEVEL = 6


class MatchLogError(ValueError):
    """A log that cannot be read; the message is one line: what is wrong and what to do."""


@dataclass(frozen=True)
class LogConfig:
    #: Frames per simulated second: a video's rate, so a 25 fps replay shows every logged frame.
    rate_hz: float = 25.0
    #: Simulated seconds per chunk: what a hard kill can lose at most, and the unit a replay seeks by.
    chunk_seconds: float = 2.0

    def __post_init__(self) -> None:
        if not (0 < self.rate_hz <= 100):
            raise ValueError(f"the match log's rate must be in (0, 100] Hz, got {self.rate_hz}")
        if not (0 < self.chunk_seconds <= 60):
            raise ValueError(f"the match log's chunk must be in (0, 60] s, got {self.chunk_seconds}")


#: qpos is kept in units of this (metres, radians, quaternion components): 10 um and 10 urad are
#: far below a pixel, and integers compress where float32's noisy low bytes do not.
QPOS_UNIT = 1e-5
_QPOS_LIMIT = 1e3  # |qpos| beyond this (a blown-up robot) is clipped: any step then fits 32 bits


def _pack_qpos(rows: np.ndarray) -> bytes:
    """qpos rows (n, nq) as integers of QPOS_UNIT, each row minus the one before (the first as it
    is), zigzagged (small negatives become small positives), per coordinate over time, then as
    byte planes (every value's low byte, then every second byte, ...): what zlib compresses best
    of the ways tried (3.4 kB per simulated second against 9.8 kB for float32 planes)."""
    q = np.clip(np.nan_to_num(np.asarray(rows, dtype=np.float64)), -_QPOS_LIMIT, _QPOS_LIMIT)
    ints = np.round(q / QPOS_UNIT).astype(np.int64)
    delta = np.diff(ints, axis=0, prepend=np.zeros((1, ints.shape[1]), np.int64))
    zigzag = ((delta << 1) ^ (delta >> 63)).astype("<u4")
    return np.ascontiguousarray(zigzag.T).view(np.uint8).reshape(-1, 4).T.tobytes()


def _unpack_qpos(raw: bytes, rows: int, cols: int) -> np.ndarray:
    planes = np.frombuffer(raw, dtype=np.uint8).reshape(4, rows * cols)
    zigzag = np.ascontiguousarray(planes.T).view("<u4").reshape(cols, rows).T.astype(np.int64)
    delta = (zigzag >> 1) ^ -(zigzag & 1)
    return np.cumsum(delta, axis=0) * QPOS_UNIT


def _record(tag: bytes, payload: bytes) -> bytes:
    return _RECORD.pack(tag, len(payload), zlib.crc32(payload)) + payload


class MatchLogWriter:
    """Appends frames to a match log; `due(t)` says when the next frame is wanted."""

    def __init__(
        self,
        path: str,
        model: mujoco.MjModel,
        robots: list[str],
        meta: dict | None = None,
        config: LogConfig = LogConfig(),
    ):
        self.path, self.config, self.robots = path, config, list(robots)
        self.nq = model.nq
        self.frames = 0
        self._next = 0.0
        self._times: list[float] = []
        self._qpos: list[np.ndarray] = []
        self._boards: list[dict] = []
        self._labels: list[list[str]] = []
        self._beliefs: list[dict] = []
        buffer = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
        mujoco.mj_saveModel(model, None, buffer)
        head = {
            "format": FORMAT_VERSION,
            "rate_hz": config.rate_hz,
            "chunk_seconds": config.chunk_seconds,
            "nq": self.nq,
            "robots": self.robots,
            "mujoco": mujoco.__version__,
            **(meta or {}),
        }
        self._file = open(path, "wb")
        self._write(
            MAGIC
            + _record(b"M", zlib.compress(json.dumps(head).encode(), _ZLIB_LEVEL))
            + _record(b"W", zlib.compress(buffer.tobytes(), _ZLIB_LEVEL))
        )

    def _write(self, blob: bytes) -> None:
        self._file.write(blob)
        self._file.flush()  # in the OS's hands: a killed process loses nothing written so far

    def due(self, t: float) -> bool:
        return t >= self._next

    def add(
        self,
        t: float,
        qpos: np.ndarray,
        board: Scoreboard,
        labels: dict[str, str],
        beliefs: dict[str, list] | None = None,
    ) -> None:
        """One frame: the positions at `t` and the overlay of that moment (score bug, labels and
        each robot's beliefs: MatchRunner.beliefs)."""
        self._times.append(float(t))
        self._qpos.append(np.array(qpos, dtype=np.float64))
        self._boards.append(board.to_json())
        self._labels.append([labels.get(robot, "") for robot in self.robots])
        self._beliefs.append(beliefs or {})
        self.frames += 1
        self._next += 1.0 / self.config.rate_hz
        if self._next <= t:  # fell behind (a reset clock): the next frame is the next tick
            self._next = t + 1.0 / self.config.rate_hz
        if self._times[-1] - self._times[0] >= self.config.chunk_seconds - 0.5 / self.config.rate_hz:
            self.flush()

    def flush(self) -> None:
        """Writes the frames held so far as one chunk."""
        if not self._times:
            return
        text = json.dumps(
            {"boards": self._boards, "labels": self._labels, "beliefs": self._beliefs}, separators=(",", ":")
        ).encode()
        body = (
            _TEXT_LEN.pack(len(text))
            + text
            + np.asarray(self._times, dtype="<f8").tobytes()
            + _pack_qpos(np.stack(self._qpos))
        )
        head = _CHUNK.pack(self._times[0], self._times[-1], len(self._times))
        self._write(_record(b"C", head + zlib.compress(body, _ZLIB_LEVEL)))
        self._times, self._qpos, self._boards, self._labels, self._beliefs = [], [], [], [], []

    def close(self) -> None:
        if self._file.closed:
            return
        try:
            self.flush()
            self._write(_record(b"E", b""))
        finally:
            self._file.close()


@dataclass(frozen=True)
class ChunkRef:
    t_first: float
    t_last: float
    frames: int
    offset: int  # of the chunk's payload in the file
    length: int


@dataclass(frozen=True)
class LogFrames:
    """Consecutive logged frames: times (n,), qpos (n, nq), and the overlay."""

    times: np.ndarray
    qpos: np.ndarray
    boards: list[Scoreboard]
    labels: list[dict[str, str]]
    #: Per frame, each robot's [ball x, y, confidence, pose x, y, yaw] (None where unknown).
    beliefs: list[dict[str, list]]


class MatchLog:
    """A match log opened for reading: its metadata and chunk index (read at once), the world and
    the frames of a time range (decompressed on demand, only the chunks the range touches)."""

    def __init__(self, path: str):
        self.path = path
        self.meta: dict = {}
        self._world: bytes | None = None
        self.chunks: list[ChunkRef] = []
        #: The match closed the log (its `E` record): nothing more will come.
        self.complete = False
        #: Bytes at the end that are not a whole record (a torn write, or one being written now).
        self.truncated = False
        self._offset = 0  # where the next record starts
        self.refresh()
        if not self.meta or self._world is None:
            raise MatchLogError(
                f"the match log {self.path!r} ends before its world was written "
                "(the match was stopped at once); play the match again"
            )
        if self.meta.get("format") != FORMAT_VERSION:
            raise MatchLogError(
                f"the match log {self.path!r} is of format {self.meta.get('format')}, "
                f"this version reads {FORMAT_VERSION}"
            )
        self.robots: list[str] = list(self.meta["robots"])
        self.rate_hz: float = float(self.meta["rate_hz"])
        self.nq: int = int(self.meta["nq"])
        self._drop_torn_tail()

    def refresh(self) -> int:
        """Reads the records appended since the last call (a log being written grows); returns
        how many chunks were added."""
        before = len(self.chunks)
        try:
            with open(self.path, "rb") as fh:
                if self._offset == 0:
                    if fh.read(len(MAGIC)) != MAGIC:
                        raise MatchLogError(f"{self.path!r} is not a match log (or of another format version)")
                    self._offset = len(MAGIC)
                self._scan(fh)
        except OSError as exc:
            raise MatchLogError(f"cannot read the match log {self.path!r}: {exc.strerror or exc}") from None
        return len(self.chunks) - before

    def _scan(self, fh) -> None:
        size = os.fstat(fh.fileno()).st_size
        fh.seek(self._offset)
        self.truncated = False
        while not self.complete:
            head = fh.read(_RECORD.size)
            if not head:
                break
            offset = fh.tell()
            tag, length, crc = _RECORD.unpack(head) if len(head) == _RECORD.size else (b"", 0, 0)
            if not tag or offset + length > size:
                self.truncated = True
                break
            if tag == b"C":  # only the chunk's header now; its CRC is checked when it is read
                t_first, t_last, frames = _CHUNK.unpack(fh.read(_CHUNK.size))
                self.chunks.append(ChunkRef(t_first, t_last, frames, offset, length))
                fh.seek(offset + length)
            else:
                payload = fh.read(length)
                if zlib.crc32(payload) != crc:
                    self.truncated = True
                    break
                if tag == b"M":
                    self.meta = json.loads(zlib.decompress(payload))
                elif tag == b"W":
                    self._world = zlib.decompress(payload)
                elif tag == b"E":
                    self.complete = True
            self._offset = offset + length

    def _drop_torn_tail(self) -> None:
        """A kill can tear only the last record: if its CRC fails, it is left out."""
        if not self.chunks:
            return
        last = self.chunks[-1]
        try:
            self._payload(last)
        except MatchLogError:
            self.chunks.pop()
            self.truncated = True

    @property
    def start(self) -> float:
        return self.chunks[0].t_first if self.chunks else 0.0

    @property
    def end(self) -> float:
        return self.chunks[-1].t_last if self.chunks else 0.0

    @property
    def frames_total(self) -> int:
        return sum(c.frames for c in self.chunks)

    def model(self) -> mujoco.MjModel:
        """The match's compiled world."""
        try:
            return mujoco.MjModel.from_binary_path("world.mjb", {"world.mjb": self._world})
        except Exception as exc:  # another MuJoCo version's MJB, most likely
            raise MatchLogError(
                f"cannot load the world saved in {self.path!r} (MuJoCo "
                f"{self.meta.get('mujoco')}; this is {mujoco.__version__}): {exc}"
            ) from None

    def _payload(self, chunk: ChunkRef) -> bytes:
        with open(self.path, "rb") as fh:
            fh.seek(chunk.offset - _RECORD.size)
            _, length, crc = _RECORD.unpack(fh.read(_RECORD.size))
            payload = fh.read(length)
        if len(payload) < length or zlib.crc32(payload) != crc:
            raise MatchLogError(f"the match log {self.path!r} has a damaged chunk at {chunk.t_first:.1f} s")
        return payload

    def _chunk(self, chunk: ChunkRef) -> LogFrames:
        body = zlib.decompress(self._payload(chunk)[_CHUNK.size :])
        (text_len,) = _TEXT_LEN.unpack_from(body)
        at = _TEXT_LEN.size
        text = json.loads(body[at : at + text_len])
        at += text_len
        n = chunk.frames
        times = np.frombuffer(body, dtype="<f8", count=n, offset=at)
        at += 8 * n
        qpos = _unpack_qpos(body[at : at + 4 * n * self.nq], n, self.nq)
        labels = [dict(zip(self.robots, row)) for row in text["labels"]]
        return LogFrames(
            times.copy(),
            qpos,
            [Scoreboard.from_json(b) for b in text["boards"]],
            labels,
            text.get("beliefs") or [{}] * n,
        )

    def frames(self, t_from: float, t_to: float) -> LogFrames:
        """Every logged frame of the chunks that hold [t_from, t_to], one chunk's margin each side."""
        picked = [
            c for c in self.chunks if c.t_last >= t_from - 1.0 / self.rate_hz and c.t_first <= t_to + 1.0 / self.rate_hz
        ]
        parts = [self._chunk(c) for c in picked]
        if not parts:
            return LogFrames(np.zeros(0), np.zeros((0, self.nq)), [], [], [])
        return LogFrames(
            np.concatenate([p.times for p in parts]),
            np.concatenate([p.qpos for p in parts]),
            [b for p in parts for b in p.boards],
            [lab for p in parts for lab in p.labels],
            [b for p in parts for b in p.beliefs],
        )


def open_match_log(folder: str) -> MatchLog:
    """The log of the match in `folder`; MatchLogError (one line) if there is none or it is unusable."""
    if not os.path.isdir(folder):
        raise MatchLogError(f"{folder!r} is not a folder: give the --out folder of a match")
    path = os.path.join(folder, LOG_NAME)
    if not os.path.isfile(path):
        raise MatchLogError(
            f"{folder!r} has no match log ({LOG_NAME}): matches played with --no-log or "
            "before the log existed cannot be replayed; play the match again"
        )
    log = MatchLog(path)
    if not log.chunks:
        raise MatchLogError(
            f"the match log {path!r} holds no frames (the match stopped in its first "
            f"{log.meta.get('chunk_seconds', 2)} s)"
        )
    return log
