"""A rerun recording of a match that opens to a useful layout.

Entity layout (all on the `sim_time` timeline):
- `field/...`            static lines and goals; `field/ball` the true ball
- `field/robots/<r>`     each robot's collision geoms (boxes, capsules, spheres) in team colour
- `field/beliefs/<r>/ball`, `field/beliefs/<r>/pose`  the robot's world-model estimates, beside truth
- `robots/<r>/camera`    the head-camera image, with `robots/<r>/camera/detections` (ball circle, posts)
- `robots/<r>/hsm`       the activation path as a text document; `robots/<r>/transitions` a text log
- `robots/<r>/gait/{vx,vy,wz}`  the fused gait command as time series; `robots/<r>/kick` the voted kick
- `events`               referee events (goals, restarts, penalties, faults)

The blueprint puts the 3D field beside a tab per robot camera, the gait time series and the logs.
The file is streamed as the match runs, so an interrupted match leaves a readable recording.

Size (issue 19: a full 2 x 10 min match in <= 150 MB): head-camera images follow a CameraPolicy
(matches/recording/camera_policy.py; by default 2 Hz per robot, `--rerun-cameras full` every
frame), and rows are batched into chunks of many rows (`FLUSH_EVERY_S`, `BATCHING`): rerun's
default batching wrote one chunk per log call here (records are 5 Hz, its flush tick 0.2 s), and
a chunk's ~1.8 kB of schema and metadata made up ~80 % of the file. A match killed hard (SIGKILL, power loss) loses
the rows not yet flushed, at most the last FLUSH_EVERY_S (10 s) of simulated time; a Ctrl-C or a
finished match flushes all.

No footer (`write_footer=False`): the file sink keeps an index entry of every chunk in memory
until it closes, to write the footer (a manifest for random access), and that index was half of
a long match's memory growth (docs/matches.md, "A full-length match"). Without it the file is
the same stream, readable by the viewer and by `rerun rrd` as it grows; what a killed match
leaves has no footer either way.
"""

from __future__ import annotations

import math
from typing import Any
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from matches.recording.camera_policy import CAMERA_POLICIES, DEFAULT_CAMERA_POLICY, CameraPolicy, CameraSampler

#: Rows are flushed into chunks every FLUSH_EVERY_S of simulated time (the recorder asks), so a
#: chunk holds 50 rows of a 5 Hz entity on any machine, fast or slow. rerun's default (a flush
#: every 0.2 s of wall time) made one chunk per row: 9.8k chunks and 21.4 MB for the README's 30 s
#: camera match (seed 1). The batcher's own tick and size limit are only a backstop (a stalled
#: match still gets written within a minute; a chunk stays under 8 MB).
FLUSH_EVERY_S = 10.0
BATCHING = rr.ChunkBatcherConfig(flush_tick=60.0, flush_num_bytes=8_000_000)

TEAM_RGB = {"home": (25, 75, 240), "away": (205, 25, 190)}


def _rgb(team: str) -> tuple[int, int, int]:
    return TEAM_RGB.get(team, (128, 128, 128))


def _blueprint(robots: list[str]) -> rrb.Blueprint:
    cameras = [rrb.Spatial2DView(origin=f"robots/{r}/camera", name=f"{r} camera") for r in robots]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="field", name="field (truth and beliefs)"),
                rrb.TextLogView(origin="events", name="referee"),
                row_shares=[3, 1],
            ),
            rrb.Vertical(
                rrb.Tabs(*cameras, name="head cameras"),
                rrb.TimeSeriesView(origin="robots", name="fused gait commands"),
                rrb.Tabs(*[rrb.TextDocumentView(origin=f"robots/{r}/hsm", name=f"{r} HSM") for r in robots]),
                row_shares=[2, 2, 2],
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def quats_xyzw(mats: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w, rerun's order) of rotation matrices (n, 9), all at once:
    the per-matrix mju_mat2Quat loop was most of a recording frame's cost."""
    R = mats.reshape(-1, 3, 3)
    d0, d1, d2 = R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]
    w = 0.5 * np.sqrt(np.maximum(0.0, 1.0 + d0 + d1 + d2))
    x = np.copysign(0.5 * np.sqrt(np.maximum(0.0, 1.0 + d0 - d1 - d2)), R[:, 2, 1] - R[:, 1, 2])
    y = np.copysign(0.5 * np.sqrt(np.maximum(0.0, 1.0 - d0 + d1 - d2)), R[:, 0, 2] - R[:, 2, 0])
    z = np.copysign(0.5 * np.sqrt(np.maximum(0.0, 1.0 - d0 - d1 + d2)), R[:, 1, 0] - R[:, 0, 1])
    q = np.stack([x, y, z, w], axis=1)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


@dataclass(frozen=True)
class _RobotGeoms:
    """One robot's collision geoms, split by how rerun draws them (sizes fixed at load)."""

    trunk_body: int
    boxes: np.ndarray  # geom ids drawn as boxes (spheres as cubes)
    box_half_sizes: np.ndarray
    capsules: np.ndarray  # geom ids drawn as capsules
    capsule_half_lengths: np.ndarray
    capsule_radii: np.ndarray


class MatchRecorder:
    """Writes one match to an .rrd file. All methods take simulated time `t` in seconds.

    `cameras` decides which head-camera frames given to `log_camera` are kept (see CameraPolicy);
    `images_logged` counts the kept ones per robot.
    """

    def __init__(
        self,
        path: str | None,
        robots: list[str],
        recording_id: str = "match",
        cameras: CameraPolicy = CAMERA_POLICIES[DEFAULT_CAMERA_POLICY],
        live: Any = None,
    ):
        """`path`: the .rrd file (None: none); `live`: a matches.recording.live.LiveStream, whose
        gRPC server gets the same stream, for a viewer watching the match as it plays."""
        self.path = path
        self.robots = robots
        self.cameras = cameras
        self._camera_sampler = CameraSampler(cameras)
        self.images_logged: dict[str, int] = {r: 0 for r in robots}
        self.rec = rr.RecordingStream("hsm-soccer", recording_id=recording_id, batcher_config=BATCHING)
        sinks = ([rr.FileSink(path, write_footer=False)] if path else []) + ([live.sink] if live is not None else [])
        self.rec.set_sinks(*sinks, default_blueprint=_blueprint(robots))
        self._geoms: dict[str, _RobotGeoms] = {}
        self._next_flush = FLUSH_EVERY_S
        self._ball_radius = 0.0  # the ball's, from the model at the first log_truth

    def _at(self, t: float) -> None:
        if t >= self._next_flush:  # what was logged before t becomes chunks (written, not waited for)
            self.rec.flush(timeout_sec=0.0)
            self._next_flush = t + FLUSH_EVERY_S
        self.rec.set_time("sim_time", duration=float(t))

    # ---- static scene ----------------------------------------------------------------------------

    def log_field(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Lines and goals, once, as static data; and remembers each robot's collision geoms."""
        strips, centers, half_sizes = [], [], []
        for g in range(model.ngeom):
            name = model.geom(g).name
            if name.startswith(("line_", "mark_")):
                c = data.geom_xpos[g]
                R = data.geom_xmat[g].reshape(3, 3)
                half = model.geom_size[g][0]
                strips.append([c - R[:, 0] * half, c + R[:, 0] * half])
            elif name.startswith("goal_"):
                centers.append(data.geom_xpos[g].copy())
                if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                    half_sizes.append(model.geom_size[g].copy())
                else:  # posts and crossbar: boxes around the cylinders
                    r, h = model.geom_size[g][0], model.geom_size[g][1]
                    R = data.geom_xmat[g].reshape(3, 3)
                    half_sizes.append(np.abs(R) @ np.array([r, r, h]))
        self.rec.log("field/lines", rr.LineStrips3D(strips, colors=[(240, 240, 240)], radii=0.02), static=True)
        self.rec.log(
            "field/goals", rr.Boxes3D(centers=centers, half_sizes=half_sizes, colors=[(230, 230, 230)]), static=True
        )
        self.rec.log(
            "field/turf",
            rr.Boxes3D(centers=[[0, 0, -0.01]], half_sizes=[[5.5, 4.0, 0.005]], colors=[(40, 120, 45)]),
            static=True,
        )
        for robot in self.robots:
            prefix = robot + "/"
            ids = [
                g for g in range(model.ngeom) if model.geom(g).name.startswith(prefix) and model.geom_contype[g] != 0
            ]
            caps = np.array([g for g in ids if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE], dtype=int)
            boxes = np.array([g for g in ids if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_CAPSULE], dtype=int)
            half = [
                model.geom_size[g].copy()
                if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
                else np.full(3, model.geom_size[g][0])
                for g in boxes
            ]
            self._geoms[robot] = _RobotGeoms(
                trunk_body=model.body(f"{robot}/trunk").id,
                boxes=boxes,
                box_half_sizes=np.array(half).reshape(-1, 3),
                capsules=caps,
                capsule_half_lengths=model.geom_size[caps, 1].copy(),
                capsule_radii=model.geom_size[caps, 0].copy(),
            )

    # ---- per frame -----------------------------------------------------------------------------

    def log_truth(self, t: float, model: mujoco.MjModel, data: mujoco.MjData, labels: dict[str, str]) -> None:
        """The true ball and every robot's collision geoms, with a label (role and state)."""
        self._at(t)
        ball = model.body("ball").id
        self._ball_radius = float(model.geom_size[model.geom("ball").id][0])
        self.rec.log("field/ball", rr.Points3D([data.xpos[ball]], radii=self._ball_radius, colors=[(255, 115, 0)]))
        for robot, geoms in self._geoms.items():
            team = robot.split("_")[0]
            self.rec.log(
                f"field/robots/{robot}/boxes",
                rr.Boxes3D(
                    centers=data.geom_xpos[geoms.boxes],
                    half_sizes=geoms.box_half_sizes,
                    quaternions=quats_xyzw(data.geom_xmat[geoms.boxes]),
                    colors=[_rgb(team)],
                    fill_mode="solid",
                ),
            )
            mats = data.geom_xmat[geoms.capsules]
            # rerun's capsule runs along +z from its origin; MuJoCo's is centred on its position.
            starts = data.geom_xpos[geoms.capsules] - mats[:, 2::3] * geoms.capsule_half_lengths[:, None]
            self.rec.log(
                f"field/robots/{robot}/limbs",
                rr.Capsules3D(
                    lengths=2 * geoms.capsule_half_lengths,
                    radii=geoms.capsule_radii,
                    translations=starts,
                    quaternions=quats_xyzw(mats),
                    colors=[(60, 60, 65)],
                ),
            )
            trunk = data.xpos[geoms.trunk_body]
            self.rec.log(
                f"field/robots/{robot}/label",
                rr.Points3D(
                    [trunk + [0, 0, 0.3]],
                    labels=[f"{robot}: {labels.get(robot, '')}"],
                    radii=0.01,
                    colors=[_rgb(team)],
                    show_labels=True,
                ),
            )

    def log_belief(
        self,
        t: float,
        robot: str,
        ball_field: tuple[float, float] | None,
        pose_field: tuple[float, float, float] | None,
        ball_confidence: float = 1.0,
    ) -> None:
        """A robot's world-model estimates, in the world frame (the runner un-mirrors away robots)."""
        self._at(t)
        team = robot.split("_")[0]
        if ball_field is not None:
            self.rec.log(
                f"field/beliefs/{robot}/ball",
                rr.Points3D(
                    [[ball_field[0], ball_field[1], self._ball_radius]],
                    radii=0.03,
                    colors=[(*_rgb(team), int(80 + 175 * max(0.0, min(1.0, ball_confidence))))],
                ),
            )
        else:
            self.rec.log(f"field/beliefs/{robot}/ball", rr.Clear(recursive=False))
        if pose_field is not None:
            x, y, yaw = pose_field
            self.rec.log(
                f"field/beliefs/{robot}/pose",
                rr.Arrows3D(
                    origins=[[x, y, 0.02]], vectors=[[0.3 * math.cos(yaw), 0.3 * math.sin(yaw), 0]], colors=[_rgb(team)]
                ),
            )

    def log_camera(
        self,
        t: float,
        robot: str,
        image: np.ndarray,
        ball_circle: tuple[float, float, float] | None = None,
        posts: list[tuple[float, float]] | None = None,
    ) -> bool:
        """A head-camera frame taken at `t` and what was detected in it, if the camera policy keeps
        it (the runner offers every frame); returns whether it was logged."""
        if not self._camera_sampler.take(robot, t):
            return False
        self._at(t)
        # OpenCV's JPEG encoder is about twice as fast as rerun's compress() for the same quality.
        ok, jpeg = cv2.imencode(
            ".jpg", cv2.cvtColor(image, cv2.COLOR_RGB2BGR), (cv2.IMWRITE_JPEG_QUALITY, self.cameras.jpeg_quality)
        )
        if ok:
            self.rec.log(f"robots/{robot}/camera", rr.EncodedImage(contents=jpeg.tobytes(), media_type="image/jpeg"))
            self.images_logged[robot] = self.images_logged.get(robot, 0) + 1
        if ball_circle is not None:
            u, v, r = ball_circle
            self.rec.log(
                f"robots/{robot}/camera/detections/ball",
                rr.Ellipses2D(centers=[[u, v]], half_sizes=[[r, r]], colors=[(255, 255, 0)]),
            )
        else:
            self.rec.log(f"robots/{robot}/camera/detections/ball", rr.Clear(recursive=False))
        if posts:
            self.rec.log(f"robots/{robot}/camera/detections/posts", rr.Points2D(posts, radii=4, colors=[(0, 255, 255)]))
        else:
            self.rec.log(f"robots/{robot}/camera/detections/posts", rr.Clear(recursive=False))
        return True

    def log_hsm(self, t: float, robot: str, path_text: str, transitions: list[str]) -> None:
        self._at(t)
        self.rec.log(f"robots/{robot}/hsm", rr.TextDocument(path_text))
        for line in transitions:
            self.rec.log(f"robots/{robot}/transitions", rr.TextLog(line))

    def log_commands(self, t: float, robot: str, gait: tuple[float, float, float], kick: str | None) -> None:
        self._at(t)
        for name, value in zip(("vx", "vy", "wz"), gait):
            self.rec.log(f"robots/{robot}/gait/{name}", rr.Scalars(float(value)))
        if kick:
            self.rec.log(f"robots/{robot}/kick", rr.TextLog(kick))

    def log_event(self, t: float, text: str, level: str = "INFO") -> None:
        self._at(t)
        self.rec.log("events", rr.TextLog(text, level=level))

    def close(self) -> None:
        self.rec.flush()
        self.rec.disconnect()
