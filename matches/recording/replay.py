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
from dataclasses import dataclass

import mujoco
import numpy as np

from matches.recording.match_log import LogFrames, MatchLog, MatchLogError, open_match_log

WIDE, FOLLOW = "wide", "follow"
#: The broadcast camera's viewing direction (matches/arena/field.py: 27.7 deg down, towards +y).
_BROADCAST_FORWARD = np.array([0.0, 0.885, -0.465])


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


def frame_times(log: MatchLog, options: ReplayOptions) -> np.ndarray:
    """The simulated times the video's frames show: every 1/fps from --from to --to inclusive,
    clipped to what the log holds."""
    start = log.start if options.t_from is None else max(options.t_from, log.start)
    end = log.end if options.t_to is None else min(options.t_to, log.end)
    if end < start:
        raise MatchLogError(f"the log holds {log.start:.1f}-{log.end:.1f} s of the match: --from/--to "
                            f"({options.t_from}, {options.t_to}) select nothing in it")
    count = int(np.floor((end - start) * options.fps + 1e-6)) + 1
    return start + np.arange(count) / options.fps


class _Target:
    """Where a moving camera looks: a body's window-mean position over the logged frames."""

    def __init__(self, model: mujoco.MjModel, frames: LogFrames, body: str, smoothing_s: float):
        body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
        if body_id < 0:
            raise ValueError(f"the match has no {body!r}")
        joint = model.body_jntadr[body_id]
        if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError(f"{body!r} is not a free body, a camera cannot follow it")
        adr = model.jnt_qposadr[joint]
        self.times = frames.times
        self.xy = frames.qpos[:, adr:adr + 2]
        self.smoothing_s = smoothing_s

    def at(self, t: float) -> np.ndarray:
        lo, hi = np.searchsorted(self.times, [t - self.smoothing_s, t + self.smoothing_s + 1e-9])
        if hi <= lo:
            return self.xy[min(lo, len(self.xy) - 1)]
        return self.xy[lo:hi].mean(axis=0)


class ReplayCamera:
    """Points the rendering camera for each frame; `cam_id` is the model camera it renders through."""

    def __init__(self, model: mujoco.MjModel, frames: LogFrames, options: ReplayOptions):
        kind, _, name = options.camera.partition(":")
        self.model, self.options = model, options
        self.target: _Target | None = None
        if kind == "head":
            self.cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, f"{name}/head_camera")
            if self.cam_id < 0:
                raise ValueError(f"--camera {options.camera!r}: no robot {name!r} in this match "
                                 f"(robots: {', '.join(_robots(model))})")
            return
        self.cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "broadcast")
        if kind == "robot":
            if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{name}/trunk") < 0:
                raise ValueError(f"--camera {options.camera!r}: no robot {name!r} in this match "
                                 f"(robots: {', '.join(_robots(model))})")
            self.target = _Target(model, frames, f"{name}/trunk", options.smoothing_s)
        elif kind == FOLLOW:
            self.target = _Target(model, frames, "ball", options.smoothing_s)
        ground = model.geom("turf") if _has_geom(model, "turf") else None
        half = ground.size[:2] if ground is not None else np.array([5.5, 4.0])
        self.limits = np.maximum(half - [2.0, 1.5], 0.0)

    def aim(self, t: float) -> None:
        """Moves the camera for the frame at `t` (before mj_camlight)."""
        if self.target is None:
            return
        look = np.clip(self.target.at(t), -self.limits, self.limits)
        point = np.array([look[0], 0.5 * look[1], 0.0])
        self.model.cam_pos[self.cam_id] = point - self.options.follow_distance_m * _BROADCAST_FORWARD


def _has_geom(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0


def _robots(model: mujoco.MjModel) -> list[str]:
    names = (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) or "" for i in range(model.nbody))
    return [n.split("/")[0] for n in names if n.endswith("/trunk")]


def replay(folder: str, out_path: str, options: ReplayOptions = ReplayOptions(),
           progress=None) -> dict:
    """Renders `folder`'s match log to `out_path` (H.264 MP4); returns what was written."""
    from matches.broadcast import BroadcastView
    from matches.recording.video import VideoWriter

    log = open_match_log(folder)
    times = frame_times(log, options)
    model = log.model()
    margin = options.smoothing_s + 1.0
    frames = log.frames(float(times[0]) - margin, float(times[-1]) + margin)
    camera = ReplayCamera(model, frames, options)
    data = mujoco.MjData(model)
    camera_name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_CAMERA, camera.cam_id)
    view = BroadcastView(model, options.width, options.height, camera=camera_name, threaded=True)
    # Rendered to a temporary name and renamed when complete: an interrupted replay leaves no
    # half video under the name asked for (and an earlier one there stays until the new one is whole).
    partial = f"{out_path}.part"
    writer = VideoWriter(partial, options.width, options.height, fps=options.fps)
    pending = []
    complete = False
    try:
        shown = np.searchsorted(frames.times, times + 1e-9, side="right") - 1
        for k, (t, index) in enumerate(zip(times, np.maximum(shown, 0))):
            data.qpos[:] = frames.qpos[index]
            camera.aim(float(t))
            mujoco.mj_kinematics(model, data)
            mujoco.mj_camlight(model, data)
            pending.append(view.request(data, frames.headers[index], frames.labels[index]))
            if len(pending) >= 3:  # the render thread draws while this one prepares the next
                writer.write(view.finish(pending.pop(0)))
            if progress is not None and k % 250 == 0:
                progress(k, len(times))
        for frame in pending:
            writer.write(view.finish(frame))
        complete = True
    finally:
        view.close()
        writer.close()
        if complete:
            os.replace(partial, out_path)
        elif os.path.exists(partial):
            os.unlink(partial)
    return {"path": out_path, "frames": writer.frames, "fps": options.fps, "camera": options.camera,
            "from_s": float(times[0]), "to_s": float(times[-1]), "truncated_log": log.truncated}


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
    from matches.output_dir import prepare_file

    if not path.endswith(".mp4"):
        raise ValueError(f"--out {path!r}: the replay is an MP4 video, give a name ending in .mp4")
    prepare_file(path, flag="--out")
