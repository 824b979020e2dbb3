"""The symmetric field's ambiguity, told from what the team sees: a robot localized at the mirror
image of its pose (the field turned half a turn about its centre) sees the ball where its teammates
see the ball's mirror image.

The field's two halves look alike: goal posts and lines fit a pose and its point mirror equally
well, and only the prior (the own half at READY) and the IMU's heading keep a robot in the right
one. Teammates' balls break the tie. A frame is evidence of a mirrored pose when the robot sees the
ball itself, well off the centre spot (a ball near the centre is its own mirror), and every
teammate with a fresh ball of its own sees it near the mirror image and far from where this robot
puts it. One teammate alone could be the mirrored one, so it takes two of them, or the goalie,
whose pose its own goal area anchors. A teammate that agrees with this robot clears the evidence.
After `evidence_frames` such frames the robot's cloud is turned half a turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from collections.abc import Sequence


@dataclass(frozen=True)
class MirrorCheckConfig:
    #: Ours and a teammate's: a ball fused from a teammate's message has at most 0.5, so a
    #: teammate only reporting back what it was told does not count.
    min_ball_confidence: float = 0.6
    max_age_s: float = 1.0  # a teammate's ball older than this has rolled on
    agree_m: float = 0.75  # two balls nearer than this are one
    #: A ball nearer the centre spot than this is too near its own mirror image to tell the two.
    min_ball_offset_m: float = 1.0
    evidence_frames: int = 10

    def __post_init__(self) -> None:
        if self.evidence_frames < 1 or self.agree_m <= 0 or self.min_ball_offset_m < self.agree_m:
            raise ValueError("MirrorCheckConfig: evidence_frames >= 1, agree_m > 0, min_ball_offset_m >= agree_m")


@dataclass(frozen=True)
class SharedBall:
    """A teammate's ball from its message (field frame)."""

    position: tuple[float, float]
    confidence: float
    age_s: float
    goalie: bool = False


class MirrorCheck:
    def __init__(self, config: MirrorCheckConfig = MirrorCheckConfig()):
        self.config = config
        self.evidence = 0
        self.flips = 0

    def reset(self) -> None:
        self.evidence = 0

    def update(self, my_ball: tuple[float, float] | None, my_confidence: float, shared: Sequence[SharedBall]) -> bool:
        """One frame: `my_ball` is where this robot sees the ball now (field frame; None when it
        does not). True when the evidence says the robot's pose is mirrored (then it restarts)."""
        cfg = self.config
        if my_ball is None or my_confidence < cfg.min_ball_confidence:
            return False
        bx, by = my_ball
        if math.hypot(bx, by) < cfg.min_ball_offset_m:
            return False
        fresh = [b for b in shared if b.confidence >= cfg.min_ball_confidence and b.age_s <= cfg.max_age_s]
        mirrored = []
        for b in fresh:
            same = math.hypot(b.position[0] - bx, b.position[1] - by)
            if same < cfg.agree_m:
                self.evidence = 0  # a teammate sees the ball where we do
                return False
            if math.hypot(b.position[0] + bx, b.position[1] + by) < cfg.agree_m:
                mirrored.append(b)
        if len(mirrored) != len(fresh) or not (len(mirrored) >= 2 or any(b.goalie for b in mirrored)):
            return False
        self.evidence += 1
        if self.evidence < cfg.evidence_frames:
            return False
        self.evidence = 0
        self.flips += 1
        return True
