"""SearchBall: look, turn, and after a while move to a new vantage point (a ball hidden behind a robot)."""

from behaviors.soccer import BallBelief, Obstacle, PoseBelief, RobotId, SoccerSensors, build_soccer_robot

ME = RobotId("home_2", "home", 2)


def test_search_moves_to_a_new_vantage_point_after_looking_and_turning_in_vain():
    robot = build_soccer_robot(role="Attacker")
    blocker = (Obstacle((0.8, 0.0), team_is_mine=False),)
    t, seen = 0.0, []
    while t < 30.0:
        s = SoccerSensors(now=t, me=ME, pose=PoseBelief(-2.0, 0.5, 0.0, 0.9), ball=BallBelief(), obstacles=blocker)
        cmd = robot.tick(s, t)
        seen.append((t, cmd.result.state_of("SearchBall"), cmd.gait))
        t += 0.05
    states = [st for _, st, _ in seen]
    assert states[0] == "Look" and "Turn" in states
    wander = [(t, g) for t, st, g in seen if st == "Wander"]
    assert wander and wander[0][0] >= 7.0  # only after looking and turning from one spot
    assert all(g[0] > 0 for _, g in wander[5:])  # it walks...
    # ...and AvoidObstacle runs beside it, steering around the robot ahead
    assert any(abs(g[1]) > 0.01 for _, g in wander)
    assert states[-1] in ("Look", "Turn", "Wander")
