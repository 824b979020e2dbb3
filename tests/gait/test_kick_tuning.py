"""A robot's kicks (gait.kicks.KickTuning): the built-in scripts slowed, leaned and moved for a
robot of another build, and only the kick types the robot has, down to what the behaviours see."""

import pytest

from gait.kicks import KICK_TYPES, KickTuning
from gait.manager import ManagerConfig, MotionManager
from matches.robot.perceiver import kick_regions


def test_no_tuning_is_the_built_in_kicks_themselves():
    assert KickTuning().kick_set(KICK_TYPES) is KICK_TYPES


def test_a_tuning_slows_the_script_leans_the_com_and_moves_the_ball():
    base = KICK_TYPES["forward_left"]
    kind = KickTuning(time_scale=2.0, lean_x=0.01, ball_x=0.02, shot_speed=1.5).apply(base)
    assert kind.duration == pytest.approx(2 * base.duration)
    assert [k.t for k in kind.foot_keys] == pytest.approx([2 * k.t for k in base.foot_keys])
    shot = next(i for i, k in enumerate(base.foot_keys) if any(k.vel))
    assert kind.foot_keys[shot].vel[0] == pytest.approx(base.foot_keys[shot].vel[0] * 1.5 / 2)
    assert kind.region.x_min == pytest.approx(base.region.x_min + 0.02)
    assert kind.region.y_min == base.region.y_min
    # Leaning only while the CoM is over one foot; centred at the start and the end.
    for (t0, x0, y0), (t1, x1, y1) in zip(base.com_keys, kind.com_keys):
        assert x1 == pytest.approx(x0 + (0.01 if y0 else 0.0)) and y1 == y0 and t1 == pytest.approx(2 * t0)


def test_a_robot_without_side_kicks_refuses_them_and_its_behaviours_never_see_them():
    forward = ("forward_left", "forward_right")
    motion = MotionManager(config=ManagerConfig(kick=KickTuning(time_scale=1.1, kicks=forward)))
    assert set(motion.kicks) == set(forward)
    assert "unknown kick 'side_left'" in motion.request_kick("side_left")
    assert {k.name for k in kick_regions(motion.kicks.values())} == set(forward)


def test_an_unknown_kick_name_is_refused_with_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown kick 'lob'; known: forward_inner_left"):
        KickTuning(kicks=("lob",)).kick_set(KICK_TYPES)


def test_the_kick_search_keeps_the_kicks_a_robot_stays_up_in_and_writes_their_table(tmp_path):
    """On the second humanoid (a small grid around what the full search finds, one CE round):
    the forward kicks stay up and go >= 0.6 m; the side kicks, which tip it over, are left out."""
    import os
    import sys
    import tomllib

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "robot_models"))
    from humanoid_urdf import SECOND_TEAM_ROBOT, second_humanoid

    from gait.drills import DrillRobot
    from gait.drills.kick_search import search_kick_tuning
    from matches.play.robot_section import RobotSection

    second_humanoid(str(tmp_path))
    section = RobotSection.from_dict(dict(SECOND_TEAM_ROBOT, kick={}), base_dir=str(tmp_path), source="test")
    robot = DrillRobot(section.robot(), section.manager_config(), "second")
    result = search_kick_tuning(robot, rounds=1, candidates=2, seeds=1, check_seeds=2, grid=(0.009, 0.012))
    kept = set(result.tuning.kicks or ())
    assert {"forward_left", "forward_right"} <= kept and not kept & {"side_left", "side_right"}
    assert all(result.kicks[k]["median_m"] >= 0.6 and result.kicks[k]["falls"] == 0 for k in kept)
    table = tomllib.loads(result.toml())["robot"]["kick"]
    again = RobotSection.from_dict(dict(SECOND_TEAM_ROBOT, kick=table), base_dir=str(tmp_path), source="test")
    read, found = again.manager_config().kick, result.tuning
    assert read.kicks == found.kicks
    for name in ("time_scale", "lean_x", "ball_x", "shot_speed"):
        assert getattr(read, name) == pytest.approx(getattr(found, name), abs=1e-4)
