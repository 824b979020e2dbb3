"""Motion drills: walk, turn, sidestep, omni, kick, getup, push (issue 3).

Every drill draws its randomness (start yaw jitter, omni commands, ball offset, push direction)
from numpy's Generator seeded with --seed, so the same seed gives the same JSON.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from robot_models.bench import CONTROL_DT, RobotBench
from robot_models.sensor_models import OnRobotSensors

from gait.manager import ManagerConfig, MotionMode

from . import drill, drill_robot
from .runner import FALLEN_HEIGHT, DrillRunner


def _config(params: dict[str, Any]) -> ManagerConfig:
    cfg = drill_robot().config
    if not params.get("feedback", True):
        cfg = replace(cfg, stabilizer=replace(cfg.stabilizer, enabled=False))
    return cfg


def _runner(rng: np.random.Generator, params: dict[str, Any], ball_xy=(3.0, 2.5)) -> DrillRunner:
    yaw = float(rng.uniform(-0.1, 0.1))
    x, y = (float(v) for v in rng.uniform(-0.05, 0.05, 2))
    robot = drill_robot()
    # The sensors draw from a generator spawned off the drill's (spawning draws nothing from it):
    # the drill's own draws stay as they were.
    sensors = OnRobotSensors(robot.sensors, rng.spawn(1)[0])
    bench = RobotBench(x - 2.0, y, yaw, ball_xy=ball_xy, description=robot.model)
    return DrillRunner(bench, _config(params), robot.model, sensors)


def _compose(pose, d):
    x, y, a = pose
    dx, dy, da = d
    c, s = math.cos(a), math.sin(a)
    return x + c * dx - s * dy, y + s * dx + c * dy, a + da


def _timing(r: DrillRunner, on: bool) -> dict[str, Any]:
    """CPU cost of the motion layer; only on request, as it differs run to run (JSON stays seeded)."""
    return {"gait_cpu_ms_per_tick": round(r.cpu_ms_per_tick(), 4)} if on else {}


def _locomotion(r: DrillRunner, commands, duration: float, settle: float = 1.0, timing: bool = False) -> dict[str, Any]:
    """Runs gait commands (a function of time since start) and scores the walking window."""
    r.settle(settle)
    r.manager.read_odometry()
    p0 = r.pose()
    yaw0 = r.track.yaw_unwrapped
    odo = (0.0, 0.0, 0.0)
    n = int(round(duration / CONTROL_DT))
    clipped = 0
    for i in range(n):
        r.tick(commands(i * CONTROL_DT))
        clipped += r.manager.state.gait_clipped
        odo = _compose(odo, r.manager.read_odometry())
    p1 = r.pose()
    dx, dy = p1.x - p0.x, p1.y - p0.y
    c, s = math.cos(p0.yaw), math.sin(p0.yaw)
    true_local = (c * dx + s * dy, -s * dx + c * dy)
    dist = math.hypot(dx, dy)
    dyaw = r.track.yaw_unwrapped - yaw0
    return {
        "fell": r.track.falls > 0,
        "falls": r.track.falls,
        "duration_s": duration,
        "distance_m": round(dist, 4),
        "speed_mps": round(dist / duration, 4),
        "forward_m": round(true_local[0], 4),
        "left_m": round(true_local[1], 4),
        "yaw_change_rad": round(dyaw, 4),
        "yaw_rate_rps": round(dyaw / duration, 4),
        "odometry": {
            "forward_m": round(odo[0], 4),
            "left_m": round(odo[1], 4),
            "yaw_rad": round(odo[2], 4),
            "error_m": round(math.hypot(odo[0] - true_local[0], odo[1] - true_local[1]), 4),
        },
        "max_tilt_deg": round(math.degrees(r.track.max_tilt), 2),
        "clipped_ticks": int(clipped),
    } | _timing(r, timing)


@drill("walk", "walk forward for `duration` s at `vx` m/s", vx=0.20, duration=30.0, feedback=True, timing=False)
def walk(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    r = _runner(rng, params)
    return _locomotion(r, lambda t: (params["vx"], 0.0, 0.0), params["duration"], timing=params["timing"])


@drill("turn", "turn on the spot at `wz` rad/s", wz=1.0, duration=20.0, feedback=True)
def turn(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    r = _runner(rng, params)
    sign = 1.0 if rng.random() < 0.5 else -1.0
    out = _locomotion(r, lambda t: (0.0, 0.0, sign * params["wz"]), params["duration"])
    out["turn_direction"] = "left" if sign > 0 else "right"
    return out


@drill("sidestep", "step sideways at `vy` m/s (side drawn from the seed)", vy=0.10, duration=20.0, feedback=True)
def sidestep(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    r = _runner(rng, params)
    sign = 1.0 if rng.random() < 0.5 else -1.0
    out = _locomotion(r, lambda t: (0.0, sign * params["vy"], 0.0), params["duration"])
    out["side"] = "left" if sign > 0 else "right"
    out["lateral_speed_mps"] = round(abs(out["left_m"]) / params["duration"], 4)
    return out


@drill("omni", "a new random gait vector every `period` s", duration=60.0, period=2.0, feedback=True, timing=False)
def omni(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    r = _runner(rng, params)
    n = int(math.ceil(params["duration"] / params["period"]))
    cmds = []
    for _ in range(n):
        if rng.random() < 0.1:
            cmds.append((0.0, 0.0, 0.0))
        else:
            cmds.append((float(rng.uniform(-0.1, 0.2)), float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-1.0, 1.0))))
    period = params["period"]
    out = _locomotion(r, lambda t: cmds[min(int(t / period), n - 1)], params["duration"], timing=params["timing"])
    out["commands"] = [[round(v, 4) for v in c] for c in cmds]
    return out


def _ball_travel(r: DrillRunner, start: np.ndarray, wait: float = 8.0) -> np.ndarray:
    for i in range(int(round(wait / CONTROL_DT))):
        r.tick()
        if i > 100 and r.sim.ball_speed() < 0.005:
            break
    return r.sim.ball_xy() - start


@drill("kick", "kick the ball with `kick` (a gait.kicks type)", kick="forward_right", feedback=True)
def kick(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    name = params["kick"]
    r = _runner(rng, params)
    kicks = r.manager.kicks
    if name not in kicks:
        raise ValueError(f"unknown kick {name!r}; known: {', '.join(sorted(kicks))}")
    kind = kicks[name]
    r.settle(1.0)
    # Put the ball in the kick's region (its centre plus a seeded offset within a third of it).
    bx, by = kind.region.centre()
    hx, hy = kind.region.half_extents()
    bx += float(rng.uniform(-hx, hx)) / 3
    by += float(rng.uniform(-hy, hy)) / 3
    pose = r.pose()
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    r.sim.place_ball(pose.x + c * bx - s * by, pose.y + s * bx + c * by)
    start = r.sim.ball_xy()
    stable = r.stand_until_stable(3.0)
    r.tick(kick=name)
    refusal = r.manager.state.refusal
    t0 = r.sim.time
    steps = 0
    while r.manager.mode is MotionMode.KICKING and steps < 1000:
        r.tick()
        steps += 1
    kick_time = r.sim.time - t0
    travel = _ball_travel(r, start)
    dist = float(np.hypot(*travel))
    dx, dy = kind.direction
    want = math.atan2(s * dx + c * dy, c * dx - s * dy)
    got = math.atan2(travel[1], travel[0])
    err = math.degrees(math.atan2(math.sin(got - want), math.cos(got - want))) if dist > 0.02 else 180.0
    local = (c * travel[0] + s * travel[1], -s * travel[0] + c * travel[1])
    return {
        "kick": name,
        "accepted": refusal is None,
        "refusal": refusal,
        "stable_before": stable,
        "fell": r.track.falls > 0,
        "falls": r.track.falls,
        "ball_offset_m": [round(bx, 4), round(by, 4)],
        "ball_distance_m": round(dist, 4),
        "ball_forward_m": round(local[0], 4),
        "ball_left_m": round(local[1], 4),
        "ball_direction_error_deg": round(err, 2),
        "kick_duration_s": round(kick_time, 3),
        "distance_m": 0.0,
        "speed_mps": 0.0,
        "yaw_rate_rps": 0.0,
        "max_tilt_deg": round(math.degrees(r.track.max_tilt), 2),
    }


@drill("getup", "lie on `side` (front/back) and get up", side="front", timeout=10.0, feedback=True)
def getup(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    side = params["side"]
    if side not in ("front", "back"):
        raise ValueError(f"side must be 'front' or 'back', got {side!r}")
    r = _runner(rng, params)
    r.settle(0.5)
    r.sim.lay_down(side)
    r.track.down = True  # lying is where the drill starts, not a fall
    t0 = r.sim.time
    up_at = None
    for _ in range(int(round(params["timeout"] / CONTROL_DT))):
        r.tick()
        st = r.manager.state
        if st.getups > 0 and st.mode is MotionMode.STANDING and up_at is None:
            up_at = r.sim.time
            break
    r.run(1.0)  # standing must hold
    pose = r.pose()
    upright = pose.z > FALLEN_HEIGHT + 0.06 and pose.tilt < math.radians(20)
    duration = (up_at - t0) if up_at is not None else None
    success = bool(upright and duration is not None and duration <= 8.0)
    return {
        "side": side,
        "success": success,
        "duration_s": round(duration, 3) if duration else None,
        "detected_side": r.manager.state.fall_side,
        "getups": r.manager.state.getups,
        "fell": not upright,
        "falls": r.track.falls,
        "distance_m": 0.0,
        "speed_mps": 0.0,
        "yaw_rate_rps": 0.0,
        "final_height_m": round(pose.z, 4),
        "final_tilt_deg": round(math.degrees(pose.tilt), 2),
    }


@drill(
    "push",
    "walk at `vx` and take a push of `impulse` N*s on the trunk",
    vx=0.1,
    impulse=1.0,
    direction="side",
    push_time=0.05,
    feedback=True,
)
def push(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    r = _runner(rng, params)
    r.settle(1.0)
    r.run(3.0, (params["vx"], 0.0, 0.0))
    pose = r.pose()
    base = {"side": math.pi / 2, "forward": 0.0, "backward": math.pi}.get(params["direction"])
    if base is None:
        raise ValueError("direction must be side, forward or backward")
    if params["direction"] == "side" and rng.random() < 0.5:
        base = -base
    ang = pose.yaw + base + float(rng.uniform(-0.15, 0.15))
    f = params["impulse"] / params["push_time"]
    r.force = np.array([f * math.cos(ang), f * math.sin(ang), 0.0])
    for _ in range(max(1, int(round(params["push_time"] / CONTROL_DT)))):
        r.tick((params["vx"], 0.0, 0.0))
    r.force = None
    r.run(4.0, (params["vx"], 0.0, 0.0))
    return {
        "fell": r.track.falls > 0,
        "falls": r.track.falls,
        "impulse_Ns": params["impulse"],
        "push_angle_rad": round(base, 4),
        "feedback": params["feedback"],
        "detected_falls": r.manager.state.falls,
        "distance_m": 0.0,
        "speed_mps": 0.0,
        "yaw_rate_rps": 0.0,
        "max_tilt_deg": round(math.degrees(r.track.max_tilt), 2),
    }
