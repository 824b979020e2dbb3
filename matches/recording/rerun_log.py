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
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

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


class MatchRecorder:
    """Writes one match to an .rrd file. All methods take simulated time `t` in seconds."""

    def __init__(self, path: str, robots: list[str], recording_id: str = "match"):
        self.path = path
        self.robots = robots
        self.rec = rr.RecordingStream("hsm-soccer", recording_id=recording_id)
        self.rec.save(path, default_blueprint=_blueprint(robots))
        self._geoms: dict[str, list[int]] = {}

    def _at(self, t: float) -> None:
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
        self.rec.log("field/goals", rr.Boxes3D(centers=centers, half_sizes=half_sizes,
                                               colors=[(230, 230, 230)]), static=True)
        self.rec.log("field/turf", rr.Boxes3D(centers=[[0, 0, -0.01]], half_sizes=[[5.5, 4.0, 0.005]],
                                              colors=[(40, 120, 45)]), static=True)
        for robot in self.robots:
            prefix = robot + "/"
            self._geoms[robot] = [
                g for g in range(model.ngeom)
                if model.geom(g).name.startswith(prefix) and model.geom_contype[g] != 0
            ]

    # ---- per frame -----------------------------------------------------------------------------

    def log_truth(self, t: float, model: mujoco.MjModel, data: mujoco.MjData, labels: dict[str, str]) -> None:
        """The true ball and every robot's collision geoms, with a label (role and state)."""
        self._at(t)
        ball = model.body("ball").id
        self.rec.log("field/ball", rr.Points3D([data.xpos[ball]], radii=0.0725, colors=[(255, 115, 0)]))
        for robot, geoms in self._geoms.items():
            team = robot.split("_")[0]
            boxes_c, boxes_h, boxes_q, caps_t, caps_q, caps_l, caps_r = [], [], [], [], [], [], []
            for g in geoms:
                pos, R = data.geom_xpos[g], data.geom_xmat[g]
                quat = np.zeros(4)
                mujoco.mju_mat2Quat(quat, R)
                xyzw = [quat[1], quat[2], quat[3], quat[0]]
                size = model.geom_size[g]
                if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
                    # rerun's capsule runs along +z from its origin; MuJoCo's is centred.
                    axis = R.reshape(3, 3)[:, 2]
                    caps_t.append(pos - axis * size[1])
                    caps_q.append(xyzw)
                    caps_l.append(2 * size[1])
                    caps_r.append(size[0])
                else:
                    boxes_c.append(pos)
                    boxes_h.append(size if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX else [size[0]] * 3)
                    boxes_q.append(xyzw)
            trunk = data.xpos[model.body(f"{robot}/trunk").id]
            self.rec.log(f"field/robots/{robot}/boxes", rr.Boxes3D(
                centers=boxes_c, half_sizes=boxes_h, quaternions=boxes_q, colors=[_rgb(team)],
                fill_mode="solid"))
            self.rec.log(f"field/robots/{robot}/limbs", rr.Capsules3D(
                lengths=caps_l, radii=caps_r, translations=caps_t, quaternions=caps_q, colors=[(60, 60, 65)]))
            self.rec.log(f"field/robots/{robot}/label", rr.Points3D(
                [trunk + [0, 0, 0.3]], labels=[f"{robot}: {labels.get(robot, '')}"], radii=0.01,
                colors=[_rgb(team)], show_labels=True))

    def log_belief(self, t: float, robot: str, ball_field: tuple[float, float] | None,
                   pose_field: tuple[float, float, float] | None, ball_confidence: float = 1.0) -> None:
        """A robot's world-model estimates, in the world frame (the runner un-mirrors away robots)."""
        self._at(t)
        team = robot.split("_")[0]
        if ball_field is not None:
            self.rec.log(f"field/beliefs/{robot}/ball", rr.Points3D(
                [[ball_field[0], ball_field[1], 0.0725]], radii=0.03,
                colors=[(*_rgb(team), int(80 + 175 * max(0.0, min(1.0, ball_confidence))))]))
        else:
            self.rec.log(f"field/beliefs/{robot}/ball", rr.Clear(recursive=False))
        if pose_field is not None:
            x, y, yaw = pose_field
            self.rec.log(f"field/beliefs/{robot}/pose", rr.Arrows3D(
                origins=[[x, y, 0.02]], vectors=[[0.3 * math.cos(yaw), 0.3 * math.sin(yaw), 0]],
                colors=[_rgb(team)]))

    def log_camera(self, t: float, robot: str, image: np.ndarray,
                   ball_circle: tuple[float, float, float] | None = None,
                   posts: list[tuple[float, float]] | None = None) -> None:
        self._at(t)
        self.rec.log(f"robots/{robot}/camera", rr.Image(image).compress(jpeg_quality=75))
        if ball_circle is not None:
            u, v, r = ball_circle
            self.rec.log(f"robots/{robot}/camera/detections/ball", rr.Ellipses2D(
                centers=[[u, v]], half_sizes=[[r, r]], colors=[(255, 255, 0)]))
        else:
            self.rec.log(f"robots/{robot}/camera/detections/ball", rr.Clear(recursive=False))
        if posts:
            self.rec.log(f"robots/{robot}/camera/detections/posts", rr.Points2D(
                posts, radii=4, colors=[(0, 255, 255)]))
        else:
            self.rec.log(f"robots/{robot}/camera/detections/posts", rr.Clear(recursive=False))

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
