"""Scores perception against ground truth in random scenes of the real arena.

perception/ may not import matches/, so the scene side lives here: it builds a world with one
observing robot and five distractor robots, poses everything kinematically (free-joint qpos, then
mj_forward; no physics), renders the observer's real head camera and runs perception on it with the
camera pose the robot computes from its own encoders and IMU. The simulator's poses are used only
to score.

Ground truth for "how much of the ball is visible": a segmentation render (geom ids per pixel)
counts the ball's visible pixels; the ball's full image disc is rasterised analytically (the pixels
whose ray passes within the ball's angular radius of its centre), over a grid wider than the image,
so both occlusion and the image border count as hidden. A post counts as seen (for post recall)
when it is within 5 m and points on it at 5, 15 and 30 cm height all project into the image and
the segmentation shows the post there: its foot, from which it is ranged, is in view.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import cast

import cv2
import mujoco
import numpy as np

from perception.camera import CameraConfig, HeadCamera
from perception.field_model import FieldLandmarks
from perception.kinematics import HeadKinematics
from perception.pipeline import STAGES as DETECT_STAGES
from perception.pipeline import FramePerception
from robot_models import joint_names
from robot_models.proprioception import SensorReader

from matches.arena import FieldSpec, RobotPlacement, TeamSetup, WorldConfig, build_world

OBSERVER = "home_1"
DISTRACTORS = ("home_2", "home_3", "away_1", "away_2", "away_3")
#: Heights (m) on a post that must all be visible for it to count as seen by the scoring.
POST_VISIBLE_HEIGHTS = (0.05, 0.15, 0.30)
#: The segmentation image's object-type code for geoms, as a plain int. Compared against the
#: pybind11 enum itself, numpy falls back to one Python comparison per pixel (50 ms a frame), and
#: that churn of 76,800 objects left the next frame's detection 40 % slower in the timings.
_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)


def eval_world_config(field: FieldSpec = FieldSpec()) -> WorldConfig:
    home = tuple(RobotPlacement(i, -3.0 + i, 2.0) for i in (1, 2, 3))
    away = tuple(RobotPlacement(i, 3.0 - i, -2.0) for i in (1, 2, 3))
    return WorldConfig(teams=(TeamSetup("home", home), TeamSetup("away", away)), field=field)


def yaw_quat(yaw: float, roll: float = 0.0, pitch: float = 0.0) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_euler2Quat(q, np.array([roll, pitch, yaw]), "xyz")
    qy = np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    qt = np.zeros(4)
    mujoco.mju_euler2Quat(qt, np.array([roll, pitch, 0.0]), "xyz")
    mujoco.mju_mulQuat(q, qy, qt)
    return q


class Stage:
    """Kinematic posing of the eval world's robots and ball."""

    def __init__(self, field: FieldSpec = FieldSpec()):
        self.world = build_world(eval_world_config(field))
        self.model = self.world.model
        self.data = self.world.make_data()
        self.field = field
        self.ball_radius = self.world.config.ball.radius
        m = self.model
        self._root = {p: m.jnt_qposadr[m.joint(f"{p}/root").id] for p in (OBSERVER, *DISTRACTORS)}
        self._ball = m.jnt_qposadr[m.joint("ball_root").id]
        self._joint_adr = {n: m.jnt_qposadr[m.joint(f"{OBSERVER}/{n}").id] for n in joint_names()}
        self._qpos0 = self.data.qpos.copy()

    def set_robot(
        self, prefix: str, x: float, y: float, yaw: float, roll: float = 0.0, pitch: float = 0.0, z: float | None = None
    ) -> None:
        a = self._root[prefix]
        self.data.qpos[a : a + 3] = (x, y, self._qpos0[a + 2] if z is None else z)
        self.data.qpos[a + 3 : a + 7] = yaw_quat(yaw, roll, pitch)

    def set_joints(self, values: dict[str, float]) -> None:
        for n, v in values.items():
            self.data.qpos[self._joint_adr[n]] = v

    def set_ball(self, x: float, y: float) -> None:
        self.data.qpos[self._ball : self._ball + 3] = (x, y, self.ball_radius)
        self.data.qpos[self._ball + 3 : self._ball + 7] = (1, 0, 0, 0)

    def settle_observer_on_ground(self) -> None:
        """Shift the observer vertically so its lower sole touches z = 0 (tilt moves the soles)."""
        mujoco.mj_kinematics(self.model, self.data)
        sole = min(self.data.site(f"{OBSERVER}/{s}_foot").xpos[2] for s in ("left", "right"))
        self.data.qpos[self._root[OBSERVER] + 2] -= sole
        mujoco.mj_forward(self.model, self.data)

    def reset_pose(self) -> None:
        self.data.qpos[:] = self._qpos0
        self.data.qvel[:] = 0

    def observer_truth(self) -> tuple[np.ndarray, float]:
        """(trunk xy, trunk yaw) of the observer: the truth of its robot frame."""
        b = self.data.body(f"{OBSERVER}/trunk")
        r = b.xmat.reshape(3, 3)
        return b.xpos[:2].copy(), math.atan2(r[1, 0], r[0, 0])


def to_robot(points_xy: np.ndarray, origin: np.ndarray, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    d = np.atleast_2d(points_xy) - origin
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=-1)


@dataclass
class SceneTruth:
    ball_robot: np.ndarray  # (x, y) robot frame
    ball_visible_fraction: float
    ball_full_px: float
    ball_uv: tuple[float, float] | None
    ball_r_px: float
    posts: list[dict]


class SceneGenerator:
    """Random but reproducible scenes: robot pose, head angles, ball, distractors, occlusions."""

    def __init__(self, stage: Stage, rng: np.random.Generator):
        self.stage = stage
        self.rng = rng
        self.standing = stage.world.config.teams[0].description.standing_pose()
        self.limits = stage.world.config.teams[0].description.joint_limits()

    def _camera_world(self) -> tuple[np.ndarray, np.ndarray]:
        s = self.stage.data.site(f"{OBSERVER}/camera")
        return s.xpos.copy(), s.xmat.reshape(3, 3).copy()

    def make(self) -> None:
        st, rng, f = self.stage, self.rng, self.stage.field
        st.reset_pose()
        hl, hw = f.half_length, f.half_width
        kind = rng.choice(["ball", "goal", "ball_near_post", "empty"], p=[0.5, 0.25, 0.15, 0.10])
        if kind in ("goal", "ball_near_post"):
            side = rng.choice([-1.0, 1.0])
            dist, ang = rng.uniform(0.8, 5.0), rng.uniform(-1.0, 1.0)
            x = side * (hl - dist * math.cos(ang))
            y = float(np.clip(dist * math.sin(ang), -hw + 0.2, hw - 0.2))
            to_goal = math.atan2(-y, side * hl - x)
            yaw = to_goal + rng.normal(0, 0.25)
            head_yaw = rng.normal(0, 0.25)
            head_pitch = rng.uniform(-0.1, 0.45)
        else:
            x, y = rng.uniform(-hl + 0.3, hl - 0.3), rng.uniform(-hw + 0.3, hw - 0.3)
            yaw = rng.uniform(-math.pi, math.pi)
            head_yaw = rng.uniform(-1.2, 1.2)
            head_pitch = rng.uniform(-0.2, 0.95)
        roll, pitch = rng.normal(0, 0.035, size=2)
        st.set_robot(OBSERVER, x, y, yaw, roll, pitch)
        joints = dict(self.standing)
        for n in joint_names():
            if "shoulder" in n or "elbow" in n:
                joints[n] += rng.normal(0, 0.15)
        joints["head_yaw"], joints["head_pitch"] = head_yaw, float(np.clip(head_pitch, *self.limits["head_pitch"]))
        st.set_joints(joints)
        st.settle_observer_on_ground()
        cam_p, cam_r = self._camera_world()
        ball = self._place_ball(kind, cam_p, cam_r, x, y)
        st.set_ball(*ball)
        self._place_distractors(kind, np.array([x, y]), np.array(ball), cam_r)
        mujoco.mj_forward(st.model, st.data)

    def _place_ball(self, kind, cam_p, cam_r, x, y) -> tuple[float, float]:
        st, rng, f = self.stage, self.rng, self.stage.field
        lim_x, lim_y = f.half_length + f.border - 0.1, f.half_width + f.border - 0.1
        if kind == "empty":  # behind the robot's camera
            back = -cam_r[:2, 0] / max(np.linalg.norm(cam_r[:2, 0]), 1e-6)
            p = np.array([x, y]) + back * rng.uniform(0.5, 3.0)
            return float(np.clip(p[0], -lim_x, lim_x)), float(np.clip(p[1], -lim_y, lim_y))
        if kind == "ball_near_post":
            side = 1.0 if x > 0 else -1.0
            post = np.array(f.goal_post_centres(side)[rng.integers(2)])
            a = rng.uniform(0, 2 * math.pi)
            p = post + (f.post_diameter / 2 + st.ball_radius + rng.uniform(0.0, 0.25)) * np.array(
                [math.cos(a), math.sin(a)]
            )
            return float(p[0]), float(p[1])
        # Aim at a random pixel (a margin outside the image too, for balls cut by the border).
        for _ in range(20):
            u, v = rng.uniform(-0.08, 1.08), rng.uniform(-0.08, 1.08)
            t = math.tan(math.radians(58.0 / 2))
            ray_cam = np.array([1.0, -(2 * u - 1) * t, -(2 * v - 1) * t * 0.75])
            ray = cam_r @ ray_cam
            if ray[2] >= -1e-3:
                continue
            s = (st.ball_radius - cam_p[2]) / ray[2]
            p = cam_p[:2] + s * ray[:2]
            if 0.25 < math.hypot(p[0] - x, p[1] - y) < 6.0 and abs(p[0]) < lim_x and abs(p[1]) < lim_y:
                return float(p[0]), float(p[1])
        return float(np.clip(x + 1.0, -lim_x, lim_x)), float(y)

    def _place_distractors(self, kind, robot_xy, ball_xy, cam_r) -> None:
        st, rng = self.stage, self.rng
        heading = math.atan2(cam_r[1, 0], cam_r[0, 0])
        placed = [robot_xy, ball_xy]
        for i, prefix in enumerate(DISTRACTORS):
            for _ in range(30):
                if i == 0 and kind in ("ball", "ball_near_post") and rng.random() < 0.5:
                    # An occluder on the line of sight to the ball.
                    t = rng.uniform(0.35, 0.85)
                    p = robot_xy + t * (ball_xy - robot_xy) + rng.normal(0, 0.08, 2)
                else:
                    b = heading + rng.uniform(-0.7, 0.7)
                    p = robot_xy + rng.uniform(0.5, 5.0) * np.array([math.cos(b), math.sin(b)])
                if all(np.linalg.norm(p - q) > 0.22 for q in placed):
                    break
            placed.append(p)
            st.set_robot(prefix, float(p[0]), float(p[1]), rng.uniform(-math.pi, math.pi))

    # ---- truth ---------------------------------------------------------------------------------

    def truth(self, seg: np.ndarray, cam: HeadCamera) -> SceneTruth:
        st = self.stage
        m, d = st.model, st.data
        intr = cam.intrinsics
        origin, yaw = st.observer_truth()
        ball_w = d.body("ball").xpos.copy()
        ball_robot = to_robot(ball_w[:2], origin, yaw)[0]
        cam_p, cam_r = self._camera_world()
        ball_geom = m.geom("ball").id
        is_geom = seg[..., 1] == _GEOM
        visible = int(np.count_nonzero(is_geom & (seg[..., 0] == ball_geom)))
        rel = cam_r.T @ (ball_w - cam_p)
        full, uv, r_px = 0.0, None, 0.0
        dist = float(np.linalg.norm(rel))
        if rel[0] > st.ball_radius:
            alpha = math.asin(min(1.0, st.ball_radius / dist))
            u0 = intr.cx - intr.fx * rel[1] / rel[0]
            v0 = intr.cy - intr.fy * rel[2] / rel[0]
            r_px = intr.fy * math.tan(alpha) * 1.3 + 3
            us = np.arange(math.floor(u0 - r_px), math.ceil(u0 + r_px)) + 0.5
            vs = np.arange(math.floor(v0 - r_px), math.ceil(v0 + r_px)) + 0.5
            uu, vv = np.meshgrid(us, vs)
            rays = np.stack([np.ones_like(uu), -(uu - intr.cx) / intr.fx, -(vv - intr.cy) / intr.fy], -1)
            rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
            full = float(np.count_nonzero(rays @ (rel / dist) >= math.cos(alpha)))
            uv, r_px = (u0, v0), intr.fy * math.tan(alpha)
        frac = visible / full if full > 0 else 0.0
        posts = []
        for _side, tag in ((1.0, "away"), (-1.0, "home")):
            for label in ("left", "right"):
                g = m.geom(f"goal_{tag}_post_{label}").id
                c = d.geom_xpos[g][:2]
                rob = to_robot(c, origin, yaw)[0]
                dist = float(np.hypot(*rob))
                base = np.array([c[0], c[1], 0.06]) - cam_p
                bc = cam_r.T @ base
                seen = False
                if bc[0] > 0.05:
                    u = intr.cx - intr.fx * bc[1] / bc[0]
                    # Seen = its lowest 30 cm are in view and unoccluded: a post can only be ranged
                    # from its base, so one whose foot is hidden or out of the image does not count.
                    seen = True
                    for z in POST_VISIBLE_HEIGHTS:
                        pc = cam_r.T @ (np.array([c[0], c[1], z]) - cam_p)
                        pu = intr.cx - intr.fx * pc[1] / pc[0]
                        pv = intr.cy - intr.fy * pc[2] / pc[0]
                        if not (1 <= pu < intr.width - 1 and 1 <= pv < intr.height - 1):
                            seen = False
                            break
                        patch = seg[int(pv) - 1 : int(pv) + 2, int(pu) - 1 : int(pu) + 2]
                        if not ((patch[..., 1] == _GEOM) & (patch[..., 0] == g)).any():
                            seen = False
                            break
                    posts.append(
                        dict(
                            robot=rob,
                            distance=dist,
                            seen=seen,
                            u=u,
                            width_px=intr.fx * st.field.post_diameter / max(float(np.linalg.norm(base)), 0.1),
                        )
                    )
                else:
                    posts.append(dict(robot=rob, distance=dist, seen=False, u=None, width_px=0.0))
        return SceneTruth(
            ball_robot=ball_robot,
            ball_visible_fraction=frac,
            ball_full_px=full,
            ball_uv=uv,
            ball_r_px=r_px,
            posts=posts,
        )


def motion_blur(image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A linear blur of 3-7 px in a random direction: camera or ball motion during exposure."""
    length = int(rng.integers(3, 8))
    k = np.zeros((length, length), np.float32)
    k[length // 2, :] = 1.0 / length
    rot = cv2.getRotationMatrix2D(((length - 1) / 2, (length - 1) / 2), float(rng.uniform(0, 180)), 1.0)
    k = cast(np.ndarray, cv2.warpAffine(k, rot, (length, length)))  # float32 in, float32 out
    k /= max(k.sum(), 1e-6)
    return cv2.filter2D(image, -1, k)


def evaluate(
    frames: int,
    seed: int,
    config: CameraConfig = CameraConfig(),
    blur_fraction: float = 0.15,
    dump_dir: str | None = None,
    debug: bool = False,
) -> dict:
    """Render `frames` random scenes and score the detectors. Same seed, same numbers (timings aside)."""
    if frames <= 0:
        raise ValueError(f"--frames must be positive, got {frames}")
    rng = np.random.default_rng(seed)
    stage = Stage()
    cam = HeadCamera(stage.model, OBSERVER, config)
    seg_renderer = mujoco.Renderer(stage.model, height=config.height, width=config.width)
    seg_renderer.enable_segmentation_rendering()
    reader = SensorReader(stage.model, OBSERVER)
    kin = HeadKinematics(stage.world.config.teams[0].description)
    perception = FramePerception(cam.intrinsics)
    perception.profile = True
    stage_s = {name: 0.0 for name in ("pose", *DETECT_STAGES)}
    gen = SceneGenerator(stage, rng)
    render_s, detect_s = [], []
    ball_tp = ball_fp = ball_fn = 0
    eligible = found = 0
    range_err, bearing_err = [], []
    post_eligible = post_found = 0
    post_range_err = []
    pair_total = pair_labelled = 0
    post_detections = post_fp = 0
    obstacle_total = 0
    for i in range(frames):
        gen.make()
        t0 = time.perf_counter()
        image = cam.render(stage.data)
        t1 = time.perf_counter()
        if rng.random() < blur_fraction:
            image = motion_blur(image, rng)
        t2 = time.perf_counter()
        pose = kin.camera_pose(reader.read(stage.data))
        obs = perception.process(image, pose)
        t3 = time.perf_counter()
        stage_s["pose"] += perception.last_marks[0] - t2
        for name, sec in perception.stage_seconds().items():
            stage_s[name] += sec
        # The scoring below is kept out of the timed stretch (and must stay cheap in Python
        # objects: see _GEOM).
        render_s.append(t1 - t0)
        detect_s.append(t3 - t2)
        seg_renderer.update_scene(stage.data, camera=cam.cam_id)
        seg = seg_renderer.render()
        truth = gen.truth(seg, cam)
        obstacle_total += len(obs.obstacles)
        # Ball: a detection is right if its centre lies within the true image disc.
        det = obs.ball
        true_range = float(np.hypot(*truth.ball_robot))
        matched = False
        if det is not None:
            # A ball seen through the goal net is rightly found although the segmentation shows the net.
            if (
                truth.ball_uv is not None
                and math.hypot(det.u - truth.ball_uv[0], det.v - truth.ball_uv[1]) <= max(truth.ball_r_px, 2.0) + 1.0
            ):
                ball_tp += 1
                matched = True
            else:
                ball_fp += 1
                if debug:
                    print(
                        f"frame {i}: ball false positive {det} truth {truth.ball_uv}"
                        f" vis {truth.ball_visible_fraction:.2f}"
                    )
        if truth.ball_visible_fraction >= 0.5 and true_range <= 4.0:
            eligible += 1
            if matched:
                found += 1
                assert det is not None  # matched only with a detection
                if det.position is not None:
                    assert det.distance is not None  # the detector ranges the ball it places
                    range_err.append(abs(det.distance - true_range) / true_range)
                    b_est = math.atan2(det.position[1], det.position[0])
                    b_true = math.atan2(truth.ball_robot[1], truth.ball_robot[0])
                    bearing_err.append(abs(math.degrees(math.remainder(b_est - b_true, 2 * math.pi))))
            else:
                ball_fn += 1
                if debug:
                    print(
                        f"frame {i}: ball missed, vis {truth.ball_visible_fraction:.2f}"
                        f" range {true_range:.2f} det {det}"
                    )
        # Posts.
        seen_posts = [p for p in truth.posts if p["seen"] and p["distance"] <= 5.0]
        for p in seen_posts:
            post_eligible += 1
            hit = [q for q in obs.goal.posts if abs(q.u - p["u"]) <= max(3.0, p["width_px"])]
            if hit:
                post_found += 1
                post_range_err.append(abs(hit[0].distance - p["distance"]) / p["distance"])
            elif debug:
                print(f"frame {i}: post missed at u {p['u']:.1f} dist {p['distance']:.2f} width {p['width_px']:.1f}")
        visible_us = [p for p in truth.posts if p["u"] is not None]
        for q in obs.goal.posts:
            post_detections += 1
            if not any(abs(q.u - p["u"]) <= max(3.0, p["width_px"]) for p in visible_us):
                post_fp += 1
        if len(seen_posts) == 2:
            pair_total += 1
            pair_labelled += int(obs.goal.both_posts)
        if dump_dir is not None:
            _dump(dump_dir, i, image, obs, truth)
            np.savez(f"{dump_dir}/{i:04d}.npz", image=image, R=pose.rotation, t=pose.translation)
    seg_renderer.close()
    cam.close()
    med = lambda xs: float(np.median(xs)) if xs else float("nan")  # noqa: E731
    return {
        "frames": frames,
        "seed": seed,
        "resolution": [config.width, config.height],
        "ball_eligible": eligible,
        "ball_recall": found / eligible if eligible else float("nan"),
        "ball_precision": ball_tp / (ball_tp + ball_fp) if ball_tp + ball_fp else float("nan"),
        "ball_detections": ball_tp + ball_fp,
        "ball_false_positives": ball_fp,
        "ball_range_error_median": med(range_err),
        "ball_range_error_p90": float(np.percentile(range_err, 90)) if range_err else float("nan"),
        "ball_bearing_error_median_deg": med(bearing_err),
        "post_eligible": post_eligible,
        "post_recall": post_found / post_eligible if post_eligible else float("nan"),
        "post_range_error_median": med(post_range_err),
        "post_precision": (post_detections - post_fp) / post_detections if post_detections else float("nan"),
        "post_false_positives": post_fp,
        "goal_pairs_seen": pair_total,
        "goal_pairs_labelled": pair_labelled,
        "obstacles_per_frame": obstacle_total / frames,
        "detect_ms_per_frame": 1e3 * float(np.mean(detect_s)),
        "detect_ms_median": 1e3 * float(np.median(detect_s)),
        "detect_ms_p95": 1e3 * float(np.percentile(detect_s, 95)),
        "render_ms_per_frame": 1e3 * float(np.mean(render_s)),
        "render_plus_detect_ms_per_frame": 1e3 * float(np.mean(np.array(render_s) + np.array(detect_s))),
        # Where detect_ms goes: the camera pose from encoders + IMU, the HSV conversion, each detector.
        "detect_stage_ms_per_frame": {name: 1e3 * sec / frames for name, sec in stage_s.items()},
    }


def _dump(folder: str, i: int, image: np.ndarray, obs, truth: SceneTruth) -> None:
    import os

    os.makedirs(folder, exist_ok=True)
    img = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    for b in obs.balls:
        cv2.circle(img, (int(b.u), int(b.v)), max(1, int(b.radius_px)), (255, 255, 0), 1)
    for p in obs.goal.posts:
        cv2.line(img, (int(p.u), int(p.v)), (int(p.u), int(p.v) - 20), (0, 0, 255), 1)
        cv2.putText(img, p.label[0], (int(p.u), int(p.v) - 22), cv2.FONT_HERSHEY_SIMPLEX, 0.3, (0, 0, 255), 1)
    for o in obs.obstacles:
        cv2.drawMarker(img, (int(o.u), int(o.v)), (0, 255, 255), cv2.MARKER_TILTED_CROSS, 6)
    text = f"vis {truth.ball_visible_fraction:.2f} r {np.hypot(*truth.ball_robot):.2f}"
    cv2.putText(img, text, (2, 10), cv2.FONT_HERSHEY_SIMPLEX, 0.3, (255, 255, 255), 1)
    cv2.imwrite(
        os.path.join(folder, f"{i:04d}.png"), cv2.resize(img, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
    )


# ---- the localization check -------------------------------------------------------------------


@dataclass(frozen=True)
class OdometryNoise:
    """How the simulated gait odometry differs from the scripted motion (per camera frame).

    measured = true * (1 + scale_bias) + N(0, relative * |true| + floor), and the heading also
    drifts by `yaw_drift` rad/s. The biases stand in for a gait that slips and under-steps.
    """

    scale_bias: tuple[float, float, float] = (-0.08, 0.10, 0.06)
    relative: float = 0.10
    floor_xy: float = 0.002
    floor_theta: float = 0.002
    yaw_drift: float = 0.01


def scripted_path(t: float, period: float = 60.0) -> tuple[float, float, float]:
    """An ellipse in the home half, once per `period` s (~0.16 m/s), heading along the path."""
    a, b, cx, cy = 1.8, 1.2, -1.6, 0.0
    w = 2 * math.pi / period
    x, y = cx + a * math.cos(w * t), cy + b * math.sin(w * t)
    yaw = math.atan2(b * math.cos(w * t), -a * math.sin(w * t))
    return x, y, yaw


def localization_check(
    seconds: float = 60.0, seed: int = 0, rate_hz: float = 15.0, noise: OdometryNoise = OdometryNoise()
) -> dict:
    """Drive the observer kinematically along `scripted_path` with a scanning head, render its real
    camera, and let its world model localise from noisy odometry + goal posts."""
    from perception.robot_perception import RobotPerception
    from perception.world_model import Odometry

    if seconds <= 0:
        raise ValueError(f"localization seconds must be positive, got {seconds}")
    rng = np.random.default_rng(seed)
    stage = Stage()
    standing = stage.world.config.teams[0].description.standing_pose()
    start = scripted_path(0.0)
    perception = RobotPerception(
        stage.model,
        OBSERVER,
        FieldLandmarks(stage.field),
        start,
        camera=CameraConfig(rate_hz=rate_hz),
        rng=np.random.default_rng(seed + 1),
    )
    dt = 1.0 / rate_hz
    steps = int(round(seconds * rate_hz))
    prev = start
    dead = np.array(start, dtype=float)
    errors, heading_errors, dead_errors, posts_seen = [], [], [], 0
    for k in range(steps + 1):
        t = k * dt
        x, y, yaw = scripted_path(t)
        # Gait-like sway the IMU must take out, and a scanning head.
        roll = math.radians(2.0) * math.sin(2 * math.pi * t / 0.6)
        pitch = math.radians(1.5) * math.sin(2 * math.pi * t / 0.3)
        stage.set_robot(OBSERVER, x, y, yaw, roll, pitch)
        joints = dict(standing)
        joints["head_yaw"] = 1.2 * math.sin(2 * math.pi * t / 4.0)
        joints["head_pitch"] = 0.30 + 0.12 * math.sin(2 * math.pi * t / 2.0)
        stage.set_joints(joints)
        stage.settle_observer_on_ground()
        # Odometry: the true increment in the previous robot frame, corrupted.
        c, s = math.cos(prev[2]), math.sin(prev[2])
        gx, gy = x - prev[0], y - prev[1]
        true = np.array([c * gx + s * gy, -s * gx + c * gy, math.remainder(yaw - prev[2], 2 * math.pi)])
        meas = true * (1 + np.array(noise.scale_bias))
        meas[:2] += rng.normal(0, noise.relative * np.abs(true[:2]) + noise.floor_xy)
        meas[2] += rng.normal(0, noise.relative * abs(true[2]) + noise.floor_theta) + noise.yaw_drift * dt
        if k == 0:
            meas[:] = 0.0
        prev = (x, y, yaw)
        cd, sd = math.cos(dead[2]), math.sin(dead[2])
        dead += (cd * meas[0] - sd * meas[1], sd * meas[0] + cd * meas[1], meas[2])
        snap = perception.step(stage.data, t, Odometry(*meas))
        if perception.last_frame is not None and perception.last_frame.time == t:
            posts_seen += len(perception.last_frame.goal.posts)
        errors.append(math.hypot(snap.pose.x - x, snap.pose.y - y))
        heading_errors.append(abs(math.degrees(math.remainder(snap.pose.theta - yaw, 2 * math.pi))))
        dead_errors.append(math.hypot(dead[0] - x, dead[1] - y))
    perception.close()
    return {
        "seconds": seconds,
        "seed": seed,
        "frames": steps + 1,
        "posts_detected": posts_seen,
        "pose_error_median_m": float(np.median(errors)),
        "pose_error_max_m": float(np.max(errors)),
        "heading_error_median_deg": float(np.median(heading_errors)),
        "heading_error_max_deg": float(np.max(heading_errors)),
        "odometry_only_error_final_m": float(dead_errors[-1]),
        "odometry_only_error_max_m": float(np.max(dead_errors)),
    }
