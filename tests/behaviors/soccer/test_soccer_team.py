"""Role assignment: exclusive, stable under noise, robust to fallen / penalized / missing robots."""

import math
import random

from behaviors.soccer import BallBelief, PoseBelief, RobotId, SoccerSensors, TeammateInfo, build_soccer_robot
from behaviors.soccer.geometry import field_to_robot

BALL = (0.5, 0.3)


class Team:
    """Three robots of one team exchanging messages every tick (optionally with noisy sensing)."""

    def __init__(self, poses, noise=0.0, seed=0):
        self.poses = dict(poses)  # number -> field pose
        self.robots = {n: build_soccer_robot() for n in self.poses}
        self.inbox = {}  # number -> TeamMessageOut
        self.fallen, self.penalized, self.silent = set(), set(), set()
        self.rng, self.noise = random.Random(seed), noise
        self.roles = {}

    def sensors(self, n, t):
        rel = field_to_robot(self.poses[n], BALL)
        k = 1.0 + self.rng.gauss(0.0, self.noise)
        ball = BallBelief(True, 1.0, (rel[0] * k, rel[1] * k), BALL, seconds_since_seen=0.0)
        team = tuple(
            TeammateInfo(
                m.name,
                m.number,
                m.pose_field,
                m.pose_confidence,
                m.ball_field,
                m.ball_confidence,
                m.time_to_ball_s,
                m.role,
                m.fallen,
                m.penalized,
                age_s=99.0 if num in self.silent else 0.1,
            )
            for num, m in self.inbox.items()
            if num != n
        )
        from behaviors.soccer import GameInfo, MotionInfo

        return SoccerSensors(
            now=t,
            me=RobotId(f"home_{n}", "home", n),
            ball=ball,
            pose=PoseBelief(*self.poses[n], confidence=0.9),
            team=team,
            game=GameInfo(penalized=n in self.penalized),
            motion=MotionInfo(state="fallen" if n in self.fallen else "walking"),
        )

    def tick(self, t):
        out = {n: r.tick(self.sensors(n, t), t) for n, r in self.robots.items()}
        for n, c in out.items():
            self.inbox[n] = c.message
            self.roles[n] = c.role
        return out


POSES = {1: (-4.0, 0.0, 0.0), 2: (-0.5, 0.2, 0.0), 3: (-1.5, -1.0, 0.0)}


def run(team, seconds, dt=0.1, t0=0.0):
    t, history = t0, []
    while t < t0 + seconds - 1e-9:
        team.tick(t)
        history.append(dict(team.roles))
        t += dt
    return t, history


def test_one_of_each_role_with_consistent_information():
    team = Team(POSES)
    _, hist = run(team, 2.0)
    assert hist[-1] == {1: "Goalie", 2: "Attacker", 3: "Defender"}


def test_never_two_attackers_for_long_when_both_race_for_the_ball():
    # Two field players the same distance from the ball: the tie must not give two attackers.
    poses = {1: (-4.0, 0.0, 0.0), 2: (0.5 - 1.0, 0.3, 0.0), 3: (0.5 + 1.0, 0.3, math.pi)}
    team = Team(poses, noise=0.05, seed=1)
    _, hist = run(team, 10.0)
    double = [h for h in hist if list(h.values()).count("Attacker") > 1]
    assert len(double) * 0.1 <= 0.3
    assert list(hist[-1].values()).count("Attacker") == 1


def test_roles_do_not_flap_under_noise():
    poses = {1: (-4.0, 0.0, 0.0), 2: (-0.5, 0.3, 0.0), 3: (-0.4, -0.2, 0.0)}  # nearly equal
    team = Team(poses, noise=0.08, seed=2)
    _, hist = run(team, 30.0)
    changes = sum(1 for a, b in zip(hist, hist[1:]) for n in a if a[n] != b[n])
    assert changes <= 3


def test_fallen_teammate_loses_its_role_and_gets_it_back_when_up():
    team = Team(POSES)
    run(team, 1.0)
    assert team.roles[2] == "Attacker"
    team.fallen.add(2)
    _, hist = run(team, 2.0, t0=1.0)
    assert team.roles[2] is None  # fallen: plays no role
    assert team.roles[3] == "Attacker"
    team.fallen.clear()
    run(team, 2.0, t0=3.0)
    assert sorted(team.roles.values()) == ["Attacker", "Defender", "Goalie"]
    assert list(team.roles.values()).count("Attacker") == 1


def test_penalized_robot_waits_and_its_role_is_taken():
    team = Team(POSES)
    run(team, 1.0)
    team.penalized.add(2)
    out = None
    for i in range(20):
        out = team.tick(1.0 + 0.1 * i)
    assert out[2].result.state_of("Game") == "Penalized"
    assert out[2].gait == (0.0, 0.0, 0.0)
    assert team.roles[3] == "Attacker"


def test_missing_teammate_is_replaced():
    team = Team(POSES)
    run(team, 1.0)
    team.silent.add(2)  # its messages are stale now
    for i in range(10):
        team.tick(1.0 + 0.1 * i)
    assert team.roles[3] == "Attacker"
    assert team.roles[1] == "Goalie"


def test_goalie_is_player_one_even_if_nearest_the_ball():
    poses = {1: (0.3, 0.3, 0.0), 2: (-2.0, 0.0, 0.0), 3: (-3.0, 0.0, 0.0)}
    team = Team(poses)
    run(team, 1.0)
    assert team.roles[1] == "Goalie"
