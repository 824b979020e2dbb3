"""`hsm-soccer replay`: a match's video rendered from its log (match.mlog), without re-simulating.

A frame is a function of the logged positions and overlay text and of the options, nothing else:
the model comes from the log, each output frame shows the latest logged frame at or before its
time, and the moving cameras aim at a window mean of the logged positions (so a replay of a
stretch cut out with --from/--to shows the same frames as the whole match's replay there, and the
camera glides over a restart's jump instead of cutting). The same options give the same bytes.

Cameras (`ReplayOptions.camera`):

- ``wide``: the fixed broadcast camera, the whole field from the side (the match video's view);
- ``follow``: the broadcast view, closer, travelling along the touch line with the ball;
- ``robot:NAME``: the same, travelling with that robot;
- ``head:NAME``: that robot's head camera (what its perception saw).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from matches.recording.match_log import LOG_NAME, LogFrames, MatchLog, MatchLogError, open_match_log

WIDE, FOLLOW = "wide", "follow"


@dataclass(frozen=True)
class ReplayOptions:
    fps: int = 25
    camera: str = WIDE
    #: Simulated seconds of the match (the clock in the header's "sim"); None: the log's start/end.
    t_from: float | None = None
    t_to: float | None = None
    width: int = 960
    height: int = 540
    #: The moving cameras aim at the mean of the target's positions over +- this many seconds.
    smoothing_s: float = 1.5
    #: How far the moving cameras stand from the point they look at, metres (the wide one: 9 m).
    follow_distance_m: float = 5.5
    #: Draw each robot's beliefs (its ball estimate, a ring, and its own pose, a short arrow on the
    #: turf) in its team's colour, beside the truth.
    beliefs: bool = False
    #: How far below the horizon the moving cameras look (the wide one: 27.7 deg), towards +y.
    follow_tilt_deg: float = 34.0

    def __post_init__(self) -> None:
        if not (1 <= self.fps <= 60):
            raise ValueError(f"--fps must be between 1 and 60, got {self.fps}")
        kind, _, name = self.camera.partition(":")
        if kind in (WIDE, FOLLOW) and not name:
            pass
        elif kind in ("robot", "head") and name:
            pass
        else:
            raise ValueError(f"--camera {self.camera!r} is not a camera: give wide, follow, robot:NAME or head:NAME")
        if self.t_from is not None and self.t_to is not None and self.t_to <= self.t_from:
            raise ValueError(f"--to ({self.t_to}) must be after --from ({self.t_from})")
        if self.width % 2 or self.height % 2 or self.width < 64 or self.height < 64:
            raise ValueError(f"the video size must be even and at least 64x64, got {self.width}x{self.height}")


def _every_frame(start: float, end: float, fps: int) -> np.ndarray:
    """start, start + 1/fps, ... up to `end` inclusive (to a microsecond); empty if `end` is before `start`."""
    count = int(np.floor((end - start) * fps + 1e-6)) + 1
    return start + np.arange(max(count, 0)) / fps


def frame_times(log: MatchLog, options: ReplayOptions) -> np.ndarray:
    """The simulated times the video's frames show: every 1/fps from --from to --to inclusive,
    clipped to what the log holds."""
    start = log.start if options.t_from is None else max(options.t_from, log.start)
    end = log.end if options.t_to is None else min(options.t_to, log.end)
    if end < start:
        raise MatchLogError(
            f"the log holds {log.start:.1f}-{log.end:.1f} s of the match: --from/--to "
            f"({options.t_from}, {options.t_to}) select nothing in it"
        )
    return _every_frame(start, end, options.fps)


def _free_xy(model: mujoco.MjModel, frames: LogFrames, body: str) -> np.ndarray:
    """A free body's (x, y) in every logged frame."""
    body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    if body_id < 0:
        raise ValueError(f"the match has no {body!r}")
    joint = model.body_jntadr[body_id]
    if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
        raise ValueError(f"{body!r} is not a free body, a camera cannot follow it")
    adr = model.jnt_qposadr[joint]
    return frames.qpos[:, adr : adr + 2]


class _Target:
    """Where a moving camera looks, and how much it must show: per logged frame a point and a
    spread (m), window-meaned over +-`smoothing_s` so the camera glides.

    Following a robot: its position, no spread. Following play: the ball and the two robots
    nearest it (60/40), the spread their distance from that point, so they stay in frame."""

    def __init__(
        self, model: mujoco.MjModel, frames: LogFrames, body: str, smoothing_s: float, others: Sequence[str] = ()
    ):
        self.times, self.smoothing_s = frames.times, smoothing_s
        xy = _free_xy(model, frames, body)
        if not others or len(xy) == 0:
            self.point, self.spread = xy, np.zeros(len(xy))
            return
        robots = np.stack([_free_xy(model, frames, other) for other in others], axis=1)  # (n, robots, 2)
        gaps = np.linalg.norm(robots - xy[:, None, :], axis=2)
        nearest = np.take_along_axis(robots, np.argsort(gaps, axis=1)[:, :2, None], axis=1)
        self.point = 0.6 * xy + 0.4 * nearest.mean(axis=1)
        self.spread = np.max(
            np.linalg.norm(np.concatenate([xy[:, None], nearest], axis=1) - self.point[:, None], axis=2), axis=1
        )

    def at(self, t: float) -> tuple[np.ndarray, float]:
        lo, hi = np.searchsorted(self.times, [t - self.smoothing_s, t + self.smoothing_s + 1e-9])
        if hi <= lo:
            k = min(lo, len(self.point) - 1)
            return self.point[k], float(self.spread[k])
        return self.point[lo:hi].mean(axis=0), float(self.spread[lo:hi].mean())


class ReplayCamera:
    """Points the rendering camera for each frame; `cam_id` is the model camera it renders through."""

    def __init__(self, model: mujoco.MjModel, frames: LogFrames, options: ReplayOptions):
        kind, _, name = options.camera.partition(":")
        self.model, self.options = model, options
        self.target: _Target | None = None
        if kind == "head":
            self.cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, f"{name}/head_camera")
            if self.cam_id < 0:
                raise ValueError(
                    f"--camera {options.camera!r}: no robot {name!r} in this match "
                    f"(robots: {', '.join(_robots(model))})"
                )
            return
        self.cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "broadcast")
        if kind == "robot":
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{name}/trunk") < 0:
                raise ValueError(
                    f"--camera {options.camera!r}: no robot {name!r} in this match "
                    f"(robots: {', '.join(_robots(model))})"
                )
            self.target = _Target(model, frames, f"{name}/trunk", options.smoothing_s)
        elif kind == FOLLOW:
            trunks = [f"{robot}/trunk" for robot in _robots(model)]
            self.target = _Target(model, frames, "ball", options.smoothing_s, others=trunks)
        if self.target is not None:  # a camera that looks across the field at `follow_tilt_deg` down
            tilt = np.radians(options.follow_tilt_deg)
            self.forward = np.array([0.0, np.cos(tilt), -np.sin(tilt)])
            half_turn = (np.pi / 2 - tilt) / 2  # about x, from MuJoCo's camera looking straight down
            model.cam_quat[self.cam_id] = [np.cos(half_turn), np.sin(half_turn), 0.0, 0.0]
        ground = model.geom("turf") if _has_geom(model, "turf") else None
        half = ground.size[:2] if ground is not None else np.array([5.5, 4.0])
        self.limits = np.maximum(half - [2.0, 1.5], 0.0)

    def aim(self, t: float) -> None:
        """Moves the camera for the frame at `t` (before mj_camlight)."""
        if self.target is None:
            return
        look, spread = self.target.at(t)
        look = np.clip(look, -self.limits, self.limits)
        point = np.array([look[0], 0.5 * look[1], 0.0])
        distance = float(
            np.clip(
                self.options.follow_distance_m + 1.2 * max(spread - 1.0, 0.0),
                self.options.follow_distance_m,
                2 * self.options.follow_distance_m,
            )
        )
        self.model.cam_pos[self.cam_id] = point - distance * self.forward


def _has_geom(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0


def _robots(model: mujoco.MjModel) -> list[str]:
    names = (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) or "" for i in range(model.nbody))
    return [n.split("/")[0] for n in names if n.endswith("/trunk")]


class _Renderer:
    """Renders logged frames at given times into one H.264 file, batch after batch."""

    def __init__(self, model: mujoco.MjModel, options: ReplayOptions, path: str):
        from matches.recording.broadcast import BroadcastView
        from matches.recording.video import VideoWriter

        self.model, self.options = model, options
        self.data = mujoco.MjData(model)
        empty = LogFrames(np.zeros(1), np.zeros((1, model.nq)), [], [], [])
        camera = ReplayCamera(model, empty, options)  # checks the camera's name before anything is written
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, camera.cam_id)
        self.view = BroadcastView(model, options.width, options.height, camera=name, threaded=True)
        self.writer = VideoWriter(path, options.width, options.height, fps=options.fps)

    @property
    def frames(self) -> int:
        return self.writer.frames

    def render(self, frames: LogFrames, times: np.ndarray, progress=None) -> None:
        """The frames at `times`: each the latest logged frame at or before its time; `frames`
        must hold every logged frame within the moving camera's window of them."""
        camera = ReplayCamera(self.model, frames, self.options)
        shown = np.maximum(np.searchsorted(frames.times, times + 1e-9, side="right") - 1, 0)
        pending = []
        for k, (t, index) in enumerate(zip(times, shown)):
            self.data.qpos[:] = frames.qpos[index]
            camera.aim(float(t))
            mujoco.mj_kinematics(self.model, self.data)
            mujoco.mj_camlight(self.model, self.data)
            beliefs = frames.beliefs[index] if self.options.beliefs else None
            pending.append(self.view.request(self.data, frames.boards[index], frames.labels[index], beliefs))
            if len(pending) >= 3:  # the render thread draws while this one prepares the next
                self.writer.write(self.view.finish(pending.pop(0)))
            if progress is not None and k % 250 == 0:
                progress(k, len(times))
        for frame in pending:
            self.writer.write(self.view.finish(frame))

    def close(self) -> None:
        try:
            self.view.close()
        finally:
            self.writer.close()


def _window(log: MatchLog, times: np.ndarray, options: ReplayOptions) -> LogFrames:
    margin = options.smoothing_s + 1.0
    return log.frames(float(times[0]) - margin, float(times[-1]) + margin)


def replay(folder: str, out_path: str, options: ReplayOptions = ReplayOptions(), progress=None) -> dict:
    """Renders `folder`'s match log to `out_path` (H.264 MP4); returns what was written."""
    log = open_match_log(folder)
    times = frame_times(log, options)
    model = log.model()
    # Rendered to a temporary name and renamed when complete: an interrupted replay leaves no
    # half video under the name asked for (and an earlier one there stays until the new one is whole).
    partial = f"{out_path}.part"
    renderer = _Renderer(model, options, partial)
    complete = False
    try:
        renderer.render(_window(log, times, options), times, progress)
        complete = True
    finally:
        renderer.close()
        if complete:
            os.replace(partial, out_path)
        elif os.path.exists(partial):
            os.unlink(partial)
    return {
        "path": out_path,
        "frames": renderer.frames,
        "fps": options.fps,
        "camera": options.camera,
        "from_s": float(times[0]),
        "to_s": float(times[-1]),
        "truncated_log": log.truncated,
    }


def follow(
    folder: str,
    out_path: str,
    options: ReplayOptions = ReplayOptions(),
    parent_pid: int | None = None,
    poll_s: float = 0.5,
    batch_s: float = 4.0,
) -> dict:
    """Renders the log of a match that is being played, as it grows, into `out_path` (a
    fragmented MP4, playable at any moment): the frames `replay` gives for the whole match.
    Ends when the match closes its log, or when `parent_pid` (the match) is gone and the log
    no longer grows (a killed match: the video ends with its log). `parent_pid` must be this
    process's parent."""
    import time

    path = os.path.join(folder, LOG_NAME)
    log = None
    renderer = None
    next_t = None  # the time of the next video frame
    quiet = 0
    try:
        while True:
            grew = 0
            if log is None and os.path.isfile(path):
                try:
                    log = MatchLog(path)
                    grew = 1
                except MatchLogError:
                    log = None  # its world is not written yet
            elif log is not None:
                grew = log.refresh()
            if log is not None and log.chunks:
                if renderer is None:
                    renderer = _Renderer(log.model(), options, out_path)
                    next_t = log.start
                assert next_t is not None  # set with the renderer
                # What the moving camera's window needs is in, unless the log is complete.
                horizon = log.end if log.complete else log.end - options.smoothing_s - 1.0 / log.rate_hz
                times = _every_frame(next_t, horizon, options.fps)
                if len(times) and (log.complete or (horizon - next_t) >= batch_s):
                    renderer.render(_window(log, times, options), times)
                    next_t = float(times[-1]) + 1.0 / options.fps
                    continue
            if log is not None and log.complete:
                break
            parent_gone = parent_pid is not None and os.getppid() != parent_pid  # re-parented: the match died
            quiet = 0 if grew else quiet + 1
            if parent_gone and quiet >= 3:
                if log is not None and log.chunks and renderer is not None:
                    assert next_t is not None  # set with the renderer
                    times = _every_frame(next_t, log.end, options.fps)
                    if len(times) and times[0] <= log.end:
                        renderer.render(_window(log, times, options), times)
                break
            time.sleep(poll_s)
    finally:
        if renderer is not None:
            renderer.close()
    return {
        "path": out_path,
        "frames": renderer.frames if renderer else 0,
        "fps": options.fps,
        "camera": options.camera,
        "complete_log": bool(log and log.complete),
    }


def default_video_name(options: ReplayOptions) -> str:
    """replay.mp4, or replay_<camera>_<from>-<to>.mp4 for anything but the whole match's wide view."""
    parts = []
    if options.camera != WIDE:
        parts.append(options.camera.replace(":", "-"))
    if options.t_from is not None or options.t_to is not None:
        parts.append(f"{options.t_from or 0:g}-" + ("end" if options.t_to is None else f"{options.t_to:g}"))
    return "_".join(["replay", *parts]) + ".mp4"


def check_video_path(path: str) -> None:
    """A --out that cannot be written is one clear error before any rendering."""
    from matches.recording.output_dir import prepare_file

    if not path.endswith(".mp4"):
        raise ValueError(f"--out {path!r}: the replay is an MP4 video, give a name ending in .mp4")
    prepare_file(path, flag="--out")
