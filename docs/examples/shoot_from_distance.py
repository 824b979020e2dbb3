"""Worked example for docs/researcher-guide.md: a new behavior, ShootFromDistance.

The default Attacker lines up until the goal is within ``align_enter_deg`` of a kick and then
kicks from its Kick state.  ShootFromDistance runs *in parallel* with LineUpForKick and votes for a
forward kick as soon as the ball is in that kick's region and the goal is roughly ahead and within
range, so a long shot happens earlier.  It only adds votes to the ``kick`` VA (voting fusion):
the line-up keeps driving the gait.
"""

import math

from behaviors import Behavior
from behaviors.soccer.edit import add_to_state
from behaviors.soccer.world import goal_centre_robot, own_ball_ok


def shoot_from_distance(s, ctx):
    """Vote for every forward kick whose region holds the ball when the goal is near and ahead."""
    p = ctx.params
    if not own_ball_ok(s, 0.5) or s.motion.current_kick is not None or not s.motion.can_kick:
        return None
    goal = goal_centre_robot(s)
    if goal is None or math.hypot(*goal) > p["max_range"]:
        return None
    if abs(math.atan2(goal[1], goal[0])) > math.radians(p["max_angle_deg"]):
        return None
    votes = {
        k.name: 1.0 for k in s.kicks if abs(k.direction_robot) < math.radians(20) and k.contains(s.ball.position_robot)
    }
    return votes or None


def customize(roles, params, config):
    """Called by build_soccer_robot with the role behaviors; returns them, edited."""
    settings = {"max_range": 3.0, "max_angle_deg": 12.0, **config.plugin}
    unknown = set(settings) - {"max_range", "max_angle_deg"}
    if unknown:
        raise ValueError(f"unknown key {sorted(unknown)[0]!r} in [plugin]; known keys: max_range, max_angle_deg")
    shoot = Behavior.leaf(
        "ShootFromDistance",
        {"kick": shoot_from_distance},
        params=settings,
        doc="Kick early when the goal is near and ahead",
    )
    roles["Attacker"] = add_to_state(roles["Attacker"], "LineUp", shoot)
    return roles
