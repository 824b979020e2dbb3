"""Where the opponent goal is, as the robot believes it: from posts seen, else from its own pose.

The symmetric field makes a goal seen an ambiguous thing: both goals look alike. The robot takes
the posts as the opponent's goal when its pose puts them in the opponent's half (or when it hardly
knows its pose); otherwise, and whenever no posts are in view, the bearing and distance come from
the pose and the known goal position. Everything here is in the team's field frame (the
opponent goal at +x), which the wiring layer mirrors the robot's pose into.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .world_model import GoalObservation

#: Below this pose confidence the robot trusts posts it sees over where its pose puts them.
TRUST_POSTS_BELOW_CONFIDENCE = 0.2


@dataclass(frozen=True)
class OpponentGoal:
    source: str  # "posts" (seen now) or "pose" (from the localisation)
    bearing_robot: float  # to the goal centre, rad
    distance: float  # to the goal centre, m
    posts_visible: int = 0
    left_post_robot: tuple[float, float] | None = None
    right_post_robot: tuple[float, float] | None = None
    seconds_since_seen: float = math.inf  # since a post was last seen


def opponent_goal(
    seen: GoalObservation, pose_field: tuple[float, float, float], pose_confidence: float, half_length: float
) -> OpponentGoal:
    """The opponent goal (centre at (+half_length, 0) in the team's field frame) from `seen`."""
    x, y, yaw = pose_field
    if seen.seen and seen.bearing is not None and seen.distance is not None:
        c, s = math.cos(yaw), math.sin(yaw)
        gx = x + c * seen.distance * math.cos(seen.bearing) - s * seen.distance * math.sin(seen.bearing)
        if gx > 0 or pose_confidence < TRUST_POSTS_BELOW_CONFIDENCE:
            return OpponentGoal(
                source="posts",
                bearing_robot=seen.bearing,
                distance=seen.distance,
                posts_visible=len(seen.posts),
                left_post_robot=seen.left_post,
                right_post_robot=seen.right_post,
                seconds_since_seen=seen.time_since_seen,
            )
    dx, dy = half_length - x, 0.0 - y
    bearing = math.atan2(dy, dx) - yaw
    bearing = math.atan2(math.sin(bearing), math.cos(bearing))
    return OpponentGoal(
        source="pose", bearing_robot=bearing, distance=math.hypot(dx, dy), seconds_since_seen=seen.time_since_seen
    )
