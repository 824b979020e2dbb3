"""The paper's Fig. 3 Attacker walks through its states as the fake world changes."""

from fig3_attacker import FakeWorld, make_hsm

from behaviors import render_text

DT = 0.02


def run(hsm, world, t, seconds):
    results = []
    for _ in range(round(seconds / DT)):
        t += DT
        results.append(hsm.tick(world, t))
    return t, results


def test_attacker_goes_search_approach_lineup_kick():
    hsm = make_hsm()
    t = 0.0
    t, res = run(hsm, FakeWorld(), t, 1.0)
    assert res[-1].state_of("Attacker") == "SearchBall"
    assert set(res[-1].active) == {"Attacker", "LookAround", "TurnInPlace"}
    assert res[-1].commands["gait"] == (0.0, 0.0, 0.5)

    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=2.0, ball_bearing=0.2, obstacle=(0.3, 0.05)), t, 0.5)
    last = res[-1]
    assert last.state_of("Attacker") == "ApproachBall"
    # WalkToBall, TrackBall and AvoidObstacle run in parallel under ApproachBall
    for child in ("WalkToBall", "TrackBall", "AvoidObstacle"):
        rec = last.record(child)
        assert rec.parent == "Attacker" and rec.depth == 1
    assert last.record("Attacker").children == ("WalkToBall", "TrackBall", "AvoidObstacle")
    assert set(last.fusion["gait"].contributors) == {"WalkToBall", "AvoidObstacle"}
    assert last.commands["head"] == (0.2, -0.3)  # TrackBall outranks nobody else here

    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=0.3, ball_bearing=0.1), t, 0.2)
    assert res[-1].state_of("Attacker") == "LineUp"
    assert set(res[-1].active) == {"Attacker", "LineUpForKick", "TrackBall"}

    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=0.3, goal_in_front=True), t, 0.2)
    assert res[-1].state_of("Attacker") == "Kick"
    kicking = [r for r in res if r.state_of("KickBall") == "Swing"]
    assert kicking and all(r.commands["kick"] == "right_forward" for r in kicking)

    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=0.3, goal_in_front=True), t, 0.5)
    fired = [(r.source, r.target, r.condition) for r in hsm.transition_log if r.behavior == "Attacker"]
    # the ball is still in front after the kick, so the cycle starts again
    assert fired[:5] == [
        ("SearchBall", "ApproachBall", "Ball Found"),
        ("ApproachBall", "LineUp", "Ball Close"),
        ("LineUp", "Kick", "Open Shot"),
        ("Kick", "SearchBall", "Kick Done"),
        ("SearchBall", "ApproachBall", "Ball Found"),
    ]
    assert ("KickBall", "Swing", "Done", "after 0.3s") in [
        (r.behavior, r.source, r.target, r.condition) for r in hsm.transition_log
    ]


def test_open_shot_needs_goal_and_free_path():
    hsm = make_hsm()
    t, _ = run(hsm, FakeWorld(ball_seen=True, ball_distance=0.3), 0.0, 0.2)
    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=0.3, goal_in_front=True, robot_in_way=True), t, 0.5)
    assert res[-1].state_of("Attacker") == "LineUp"


def test_idle_child_requests_nothing():
    hsm = make_hsm()
    world = FakeWorld(ball_seen=True, ball_distance=0.3, goal_in_front=True)
    t, res = run(hsm, world, 0.0, 0.1)
    assert res[-1].state_of("Attacker") == "Kick"
    # KickBall swings 0.3 s, then idles in its final state; the parent leaves Kick one tick later.
    idle = None
    while idle is None:
        t += DT
        r = hsm.tick(world, t)
        if r.state_of("KickBall") == "Done":
            idle = r
    assert idle.state_of("Attacker") == "Kick"  # the child is idle but still active
    assert idle.requests_of("KickBall") == {}  # ... and requests nothing
    assert idle.fusion["kick"].trace == ()
    assert idle.commands["kick"] is None  # VA default: no kick
    nxt = hsm.tick(world, t + DT)
    assert nxt.state_of("Attacker") == "SearchBall" and "KickBall" in nxt.deactivated


def test_ball_lost_needs_to_hold_half_a_second():
    hsm = make_hsm()
    t, _ = run(hsm, FakeWorld(ball_seen=True, ball_distance=2.0), 0.0, 0.1)
    t, res = run(hsm, FakeWorld(), t, 0.4)
    assert all(r.state_of("Attacker") == "ApproachBall" for r in res)
    t, res = run(hsm, FakeWorld(), t, 0.2)
    assert res[-1].state_of("Attacker") == "SearchBall"


def test_render_text_shows_the_parallel_branch():
    hsm = make_hsm()
    t, res = run(hsm, FakeWorld(ball_seen=True, ball_distance=2.0, ball_bearing=0.0), 0.0, 0.1)
    text = render_text(res[-1])
    lines = text.splitlines()
    assert lines[1].startswith("Attacker: ApproachBall")
    assert any(line.startswith("  WalkToBall(speed=0.2): Active") and "gait=(0.2, 0, 0) used" in line for line in lines)
    assert any(line.startswith("  AvoidObstacle(") and "gait=None abstained" in line for line in lines)
    assert any(line.startswith("  TrackBall: Active") for line in lines)
