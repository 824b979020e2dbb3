"""The symmetric field's ambiguity told from the team's balls (perception/mirror_check.py)."""

import math

import numpy as np
import pytest

from perception.ball_detector import BallDetection
from perception.field_model import FieldLandmarks
from perception.goal_detector import GoalDetection
from perception.kinematics import CameraPose
from perception.mirror_check import MirrorCheck, MirrorCheckConfig, SharedBall
from perception.pipeline import FrameObservation
from perception.world_model import WorldModel

MINE = (2.0, 1.0)  # where this robot sees the ball (field frame)
MIRRORED = SharedBall((-2.0, -1.0), 0.9, 0.2)  # a teammate sees it at the mirror image
AGREEING = SharedBall((2.1, 0.9), 0.9, 0.2)


def _frames(check: MirrorCheck, shared, n: int, ball=MINE, confidence: float = 0.9) -> int | None:
    """The frame (1-based) at which the check says mirrored, or None in n frames."""
    for k in range(1, n + 1):
        if check.update(ball, confidence, shared):
            return k
    return None


def test_two_teammates_at_the_mirror_image_turn_the_robot_after_the_evidence_frames():
    assert _frames(MirrorCheck(), [MIRRORED, SharedBall((-1.9, -1.1), 0.8, 0.0)], 30) == 10


def test_the_goalie_alone_is_enough_and_one_field_player_alone_is_not():
    goalie = SharedBall(MIRRORED.position, 0.9, 0.2, goalie=True)
    assert _frames(MirrorCheck(), [goalie], 30) == 10
    assert _frames(MirrorCheck(), [MIRRORED], 100) is None  # that teammate may be the mirrored one


def test_a_teammate_that_agrees_clears_the_evidence():
    check = MirrorCheck()
    both = [MIRRORED, SharedBall((-1.9, -1.1), 0.8, 0.0)]
    assert _frames(check, both, 9) is None
    assert _frames(check, [AGREEING, MIRRORED], 1) is None  # one sees it where we do
    assert check.evidence == 0
    assert _frames(check, [AGREEING, MIRRORED, MIRRORED], 50) is None  # not every teammate says mirrored


def test_no_evidence_from_a_ball_near_the_centre_or_weak_or_old_balls():
    both = [MIRRORED, SharedBall((-1.9, -1.1), 0.8, 0.0)]
    near_centre = [SharedBall((-0.3, -0.2), 0.9, 0.0), SharedBall((-0.3, -0.2), 0.9, 0.0)]
    assert _frames(MirrorCheck(), near_centre, 50, ball=(0.3, 0.2)) is None  # its own mirror image
    assert _frames(MirrorCheck(), both, 50, confidence=0.4) is None  # our ball is no sighting
    relayed = [SharedBall(b.position, 0.5, b.age_s) for b in both]  # a ball fused from a message
    assert _frames(MirrorCheck(), relayed, 50) is None
    old = [SharedBall(b.position, b.confidence, 2.0) for b in both]
    assert _frames(MirrorCheck(), old, 50) is None
    assert _frames(MirrorCheck(), both, 50, ball=None) is None


def test_bad_config_is_refused():
    with pytest.raises(ValueError, match="evidence_frames"):
        MirrorCheckConfig(evidence_frames=0)


def _frame_with_ball(t: float, rel: tuple[float, float]) -> FrameObservation:
    ball = BallDetection(160, 120, 10, 1.0, 1.0, position=(rel[0], rel[1], 0.07), distance=math.hypot(*rel))
    camera = CameraPose(np.eye(3), np.array([0.0, 0.0, 0.45]))
    return FrameObservation(t, (ball,), GoalDetection((), None), (), camera)


def test_a_robot_localized_at_the_mirror_image_is_turned_by_its_teammates_balls():
    """The robot stands at (1.5, 0.5) facing +x, its filter at the point mirror (-1.5, -0.5)
    facing -x; it sees the ball 1 m ahead, at (2.5, 0.5). Its teammates see it there too."""
    truth = (1.5, 0.5, 0.0)
    wm = WorldModel(FieldLandmarks(), (-1.5, -0.5, math.pi), rng=np.random.default_rng(0))
    shared = [SharedBall((2.5, 0.5), 0.9, 0.1), SharedBall((2.45, 0.55), 0.9, 0.1, goalie=True)]
    for k in range(30):
        t = (k + 1) / 15
        wm.predict(t)
        wm.fuse_teammates_ball(shared)
        wm.observe(_frame_with_ball(t, (1.0, 0.0)))
    pose = wm.pose()
    assert wm.mirror_check.flips == 1
    assert math.hypot(pose.x - truth[0], pose.y - truth[1]) < 0.1
    assert abs(math.remainder(pose.theta - truth[2], 2 * math.pi)) < 0.05
    assert wm.snapshot().ball.position_field == pytest.approx((2.5, 0.5), abs=0.1)
