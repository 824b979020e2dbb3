"""Soccer drills: `score`, `finish` and `avoid`. Each is a short match with fewer robots.

All use the full robot-side pipeline (camera perception by default, the behavior HSM with the
Attacker role fixed, the motion manager) and the match runner; only the start is scripted.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from matches.arena import RobotPlacement
from matches.play import match as play  # run_match looked up at each call, never bound at import
from matches.play.match import MatchSetup
from matches.referee import RefereeConfig
from matches.play.team_file import TeamFile
from gait.drills import drill_robot

from . import drill


def _drill_team(brain: str = "soccer") -> TeamFile:
    """A drill's one-robot team, with the sensors the drill runs (`hsm-soccer drill --sensors`)."""
    return TeamFile(robots=1, brain=brain, sensors=drill_robot().sensors)


#: The attacker "reaches" the ball when its trunk is this close to the ball centre.
REACH_DISTANCE_M = 0.35


def _drill_referee(seconds: float) -> RefereeConfig:
    return RefereeConfig(
        half_seconds=seconds + 5.0, halves=1, start_playing=True, stuck_seconds=max(120.0, seconds + 10.0)
    )


def _random_ball_near_goal(rng: np.random.Generator, max_from_goal: float = 3.5) -> tuple[float, float]:
    while True:
        x, y = rng.uniform(4.5 - max_from_goal, 4.2), rng.uniform(-2.7, 2.7)
        if math.hypot(4.5 - x, y) <= max_from_goal:
            return float(x), float(y)


def _play_until_home_scores(
    name: str, setup: MatchSetup, robot: tuple[float, float, float], ball: tuple[float, float], fallers: tuple[str, ...]
) -> dict[str, Any]:
    """Plays the drill's match until the first goal; the figures of home_2, the attacker
    (``falls`` adds up the robots named in ``fallers``)."""
    result = play.run_match(setup, stop_when=lambda runner: bool(runner.goals))
    goals = result["goals"]
    scored = bool(goals) and goals[0]["team"] == "home"
    return {
        "drill": name,
        "seed": setup.seed,
        "scored": scored,
        "time_to_goal_s": goals[0]["t"] if scored else None,
        "falls": sum(result["robots"][r]["falls"] for r in fallers),
        "kicks": result["robots"]["home_2"]["kicks"],
        "start": {"robot": [round(float(v), 3) for v in robot], "ball": [round(float(v), 3) for v in ball]},
        "sim_seconds": result["sim_seconds"],
        "perception": setup.perception,
    }


@drill(
    "score",
    help="one attacker 1-3 m from a ball within 3.5 m of the empty goal: score within the time",
    seconds=90.0,
    perception="camera",
)
def score(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    bx, by = _random_ball_near_goal(rng)
    while True:
        d, a = rng.uniform(1.0, 3.0), rng.uniform(-math.pi, math.pi)
        x, y = bx + d * math.cos(a), by + d * math.sin(a)
        if abs(x) < 4.3 and abs(y) < 2.8:
            break
    yaw = float(rng.uniform(-math.pi, math.pi))
    seconds = float(params["seconds"])
    setup = MatchSetup(
        seconds=seconds,
        seed=seed,
        perception=params["perception"],
        rerun=False,
        home=_drill_team(),
        placements={"home": (RobotPlacement(2, float(x), float(y), yaw),)},
        ball_xy=(bx, by),
        fixed_roles={"home_2": "Attacker"},
        referee=_drill_referee(seconds),
    )
    return _play_until_home_scores("score", setup, (x, y, yaw), (bx, by), ("home_2",))


@drill(
    "finish",
    help="one attacker near the centre with the ball, the opponents' goalie in its goal: score within the time",
    seconds=120.0,
    perception="camera",
)
def finish(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    """What a match's attack comes down to: a ball at the centre line, 4.5 m from a goal that a
    goalie keeps. A 1 m kick only scores from near the goal, so this measures the dribble, the
    shot and the goalie at once (docs/matches.md gives the figures)."""
    rng = np.random.default_rng(seed)
    bx, by = float(rng.uniform(-0.5, 0.5)), float(rng.uniform(-1.5, 1.5))
    d, a = float(rng.uniform(0.6, 1.5)), float(rng.uniform(-1.25, 1.25))
    x, y, yaw = bx - d * math.cos(a), by - d * math.sin(a), float(rng.uniform(-1.0, 1.0))
    seconds = float(params["seconds"])
    setup = MatchSetup(
        seconds=seconds,
        seed=seed,
        perception=params["perception"],
        rerun=False,
        home=_drill_team(),
        away=_drill_team(),
        placements={"home": (RobotPlacement(2, x, y, yaw),), "away": (RobotPlacement(1, 4.1, 0.0, math.pi),)},
        ball_xy=(bx, by),
        fixed_roles={"home_2": "Attacker", "away_1": "Goalie"},
        referee=_drill_referee(seconds),
    )
    return _play_until_home_scores("finish", setup, (x, y, yaw), (bx, by), ("home_2", "away_1"))


@drill(
    "avoid",
    help="an opponent stands between the attacker and the ball: reach the ball without contact",
    seconds=60.0,
    perception="camera",
)
def avoid(seed: int, params: dict[str, Any]) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    ax, ay = float(rng.uniform(-2.5, -1.5)), float(rng.uniform(-1.0, 1.0))
    heading = float(rng.uniform(-0.4, 0.4))
    dist = float(rng.uniform(2.2, 2.8))
    bx, by = ax + dist * math.cos(heading), ay + dist * math.sin(heading)
    frac = float(rng.uniform(0.45, 0.55))
    side = float(rng.uniform(-0.05, 0.05))
    ox = ax + frac * (bx - ax) - side * math.sin(heading)
    oy = ay + frac * (by - ay) + side * math.cos(heading)
    seconds = float(params["seconds"])
    setup = MatchSetup(
        seconds=seconds,
        seed=seed,
        perception=params["perception"],
        rerun=False,
        home=_drill_team(),
        away=_drill_team(brain="stand"),
        placements={
            "home": (RobotPlacement(2, ax, ay, heading),),
            "away": (RobotPlacement(2, ox, oy, heading + math.pi),),
        },
        ball_xy=(bx, by),
        fixed_roles={"home_2": "Attacker"},
        referee=_drill_referee(seconds),
    )
    reached_at: list[float] = []

    def reached(runner) -> bool:
        d = runner.data
        trunk = d.xpos[runner.slots["home_2"].trunk_body]
        ball = d.xpos[runner.ball_body]
        if math.hypot(trunk[0] - ball[0], trunk[1] - ball[1]) <= REACH_DISTANCE_M:
            reached_at.append(float(d.time))
            return True
        return False

    result = play.run_match(setup, stop_when=reached)
    return {
        "drill": "avoid",
        "seed": seed,
        "reached_ball": bool(reached_at),
        "time_to_ball_s": reached_at[0] if reached_at else None,
        "contacts": result["robots"]["home_2"]["robot_contacts"],
        "falls": result["robots"]["home_2"]["falls"],
        "start": {
            "robot": [round(ax, 3), round(ay, 3), round(heading, 3)],
            "ball": [round(bx, 3), round(by, 3)],
            "opponent": [round(ox, 3), round(oy, 3)],
        },
        "sim_seconds": result["sim_seconds"],
        "perception": params["perception"],
    }
