"""The pitch, goals, ball and 3v3 world follow the KidSize rules."""

import mujoco
import numpy as np
import pytest

from matches.arena import (
    BallSpec,
    FieldSpec,
    RobotPlacement,
    TeamSetup,
    WorldConfig,
    build_world,
    kickoff_formation,
)


def _geom_box_extent(model, data, name, axis):
    g = model.geom(name).id
    center = data.geom_xpos[g][axis]
    rot = data.geom_xmat[g].reshape(3, 3)
    half = np.abs(rot[axis]) @ model.geom_size[g]
    return center - half, center + half


def test_field_lines_and_goals_have_rule_dimensions(world_3v3):
    model = world_3v3.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    _, left_outer = _geom_box_extent(model, data, "line_touch_left", 1)
    right_outer, _ = _geom_box_extent(model, data, "line_touch_right", 1)
    _, goal_outer = _geom_box_extent(model, data, "line_goal_away", 0)
    assert left_outer - right_outer == pytest.approx(6.0, abs=1e-6)
    assert goal_outer == pytest.approx(4.5, abs=1e-6)
    assert model.geom_contype[model.geom("line_halfway").id] == 0  # lines are visual only
    turf = model.geom("turf").id
    assert model.geom_size[turf][:2] == pytest.approx([5.5, 4.0])  # 1 m border
    r = FieldSpec().post_diameter / 2
    left = data.geom_xpos[model.geom("goal_away_post_left").id]
    right = data.geom_xpos[model.geom("goal_away_post_right").id]
    assert (left[1] - right[1]) - 2 * r == pytest.approx(2.6, abs=1e-6)  # inner width
    bar = model.geom("goal_away_crossbar").id
    assert data.geom_xpos[bar][2] - model.geom_size[bar][0] == pytest.approx(1.2, abs=1e-6)
    back_inner, _ = _geom_box_extent(model, data, "goal_away_net_back", 0)
    assert back_inner - 4.5 == pytest.approx(0.6, abs=1e-6)
    for name in ("goal_away_post_left", "goal_away_crossbar", "goal_away_net_back"):
        assert model.geom_contype[model.geom(name).id] == 1, name
    assert 0.08 <= 2 * r <= 0.12


def test_ball_is_fifa_size_one(world_3v3):
    model = world_3v3.model
    ball = model.geom("ball").id
    assert 0.14 <= 2 * model.geom_size[ball][0] <= 0.15
    assert 0.15 <= model.body_mass[model.body("ball").id] <= 0.30
    with pytest.raises(ValueError, match="diameter"):
        BallSpec(diameter=0.2)
    with pytest.raises(ValueError, match="mass"):
        BallSpec(mass=0.5)


def _roll_distance(speed: float) -> float:
    world = build_world(WorldConfig(teams=(), ball_xy=(-3.5, 0.0)))
    model, data = world.model, world.make_data()
    ball = model.body("ball").id
    r = model.geom_size[model.geom("ball").id][0]
    adr = model.jnt_dofadr[model.joint("ball_root").id]
    data.qvel[adr : adr + 3] = [speed, 0, 0]
    data.qvel[adr + 3 : adr + 6] = [0, speed / r, 0]  # rolling, not sliding
    start = data.xpos[ball].copy()
    for _ in range(int(20 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        if np.linalg.norm(data.qvel[adr : adr + 3]) < 0.005:
            break
    return float(np.linalg.norm(data.xpos[ball][:2] - start[:2]))


def test_ball_rolling_at_two_metres_per_second_stops_within_two_to_six_metres():
    distance = _roll_distance(2.0)
    assert 2.0 <= distance <= 6.0


def test_net_stops_the_ball():
    world = build_world(WorldConfig(teams=(), ball_xy=(4.0, 0.0)))
    model, data = world.model, world.make_data()
    adr = model.jnt_dofadr[model.joint("ball_root").id]
    data.qvel[adr : adr + 3] = [4.0, 0, 0]
    for _ in range(int(3 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    x = data.xpos[model.body("ball").id][0]
    assert 4.5 < x < 4.5 + 0.6  # in the goal, held by the net


def test_3v3_world_has_unique_prefixed_names_and_ball_on_the_centre_spot(world_3v3):
    model = world_3v3.model
    data = world_3v3.make_data()
    prefixes = world_3v3.config.robot_prefixes()
    assert prefixes == ["home_1/", "home_2/", "home_3/", "away_1/", "away_2/", "away_3/"]
    bodies = [model.body(i).name for i in range(model.nbody)]
    assert len(bodies) == len(set(bodies))
    per_robot = {p: sum(1 for b in bodies if b.startswith(p)) for p in prefixes}
    assert len(set(per_robot.values())) == 1 and per_robot["home_1/"] > 10
    for p in prefixes:
        assert sum(1 for i in range(model.nu) if model.actuator(i).name.startswith(p)) == 20
    ball = data.xpos[model.body("ball").id]
    assert ball[:2] == pytest.approx([0, 0], abs=1e-9)
    home = kickoff_formation("home")
    assert all(r.x < 0 for r in home) and all(r.x > 0 for r in kickoff_formation("away"))


def _team(name, *positions):
    return TeamSetup(name, tuple(RobotPlacement(i + 1, x, y) for i, (x, y) in enumerate(positions)))


def test_overlapping_robots_are_refused():
    with pytest.raises(ValueError, match="overlap"):
        WorldConfig(teams=(_team("home", (0, 0)), _team("away", (0.1, 0))))


def test_robot_off_the_field_is_refused():
    with pytest.raises(ValueError, match="off the field"):
        WorldConfig(teams=(_team("home", (7.0, 0)),))


@pytest.mark.parametrize("count", [0, 5])
def test_team_size_outside_one_to_four_is_refused(count):
    with pytest.raises(ValueError, match="1 to 4"):
        _team("home", *[(-4 + i, 0) for i in range(count)])


def test_negative_field_dimension_is_refused():
    with pytest.raises(ValueError, match="goal_width"):
        FieldSpec(goal_width=-1)
