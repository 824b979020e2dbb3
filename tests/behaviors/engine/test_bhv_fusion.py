"""Fusion mechanisms: superposition, voting, priority, registry; potential-field steering."""

import math
from dataclasses import dataclass

import pytest

from behaviors import (
    ABSTAINED,
    FUSION_MECHANISMS,
    HSM,
    LOST,
    USED,
    ActuatorSet,
    Behavior,
    ControlState,
    FusionError,
    FusionMechanism,
    FusionResult,
    HierarchyError,
    Priority,
    Request,
    Superposition,
    VirtualActuator,
    Voting,
    make_fusion,
    register_fusion,
)
from behaviors.engine.fusion import Contribution


def req(behavior, value, weight=1.0, priority=0.0):
    return Request(behavior, "S", "va", value, weight, priority)


# --- superposition -----------------------------------------------------------------------------
def test_superposition_weighted_sum_gains_and_shares():
    res = Superposition(gains=(1.0, 0.5)).fuse("va", [req("a", (1.0, 0.0)), req("b", (0.0, 2.0), weight=0.5)], None)
    assert res.command == pytest.approx((1.0, 0.5))
    shares = {c.behavior: c.share for c in res.trace}
    assert shares == pytest.approx({"a": 0.5, "b": 0.5})
    assert all(c.outcome == USED for c in res.trace)


def test_superposition_clips_per_component_then_norm_keeping_direction():
    sp = Superposition(limits=[(-1, 1), (-1, 1), (-0.2, 0.2)], max_norm=0.5, norm_axes=(0, 1))
    res = sp.fuse("va", [req("a", (3.0, 4.0, 1.0))], None)
    # limits -> (1, 1, 0.2); norm over x, y: sqrt(2) > 0.5 -> scaled, theta untouched
    assert res.command == pytest.approx((0.5 / math.sqrt(2), 0.5 / math.sqrt(2), 0.2))
    assert res.detail["raw_sum"] == (3.0, 4.0, 1.0)


def test_superposition_normalize_is_a_weighted_average():
    res = Superposition(normalize=True).fuse("va", [req("a", (1.0,), 3.0), req("b", (5.0,), 1.0)], None)
    assert res.command == pytest.approx((2.0,))


def test_superposition_abstain_default_and_numpy_values():
    np = pytest.importorskip("numpy")
    sp = Superposition(dims=2)
    res = sp.fuse("va", [req("a", None)], (0.0, 0.0))
    assert res.command == (0.0, 0.0) and res.trace[0].outcome == ABSTAINED
    res = sp.fuse("va", [req("a", np.array([1.0, 2.0])), req("b", (1.0, 1.0))], None)
    assert res.command == (2.0, 3.0) and isinstance(res.command[0], float)


def test_superposition_rejects_mismatched_vectors():
    with pytest.raises(FusionError, match="'b' requested a 3-vector, expected 2"):
        Superposition().fuse("va", [req("a", (1, 2)), req("b", (1, 2, 3))], None)
    with pytest.raises(ValueError, match="disagree"):
        Superposition(gains=(1, 1), dims=3)


def test_superposition_steers_around_an_obstacle():
    """A point robot following walk-to-ball + avoid-obstacle (potential field) passes the obstacle."""
    ball, obstacle, radius = (3.0, 0.0), (1.5, 0.05), 0.35

    def walk(s, c):
        dx, dy = ball[0] - s["x"], ball[1] - s["y"]
        d = math.hypot(dx, dy)
        return (0.3 * dx / d, 0.3 * dy / d) if d > 1e-6 else (0.0, 0.0)

    def avoid(s, c):
        dx, dy = s["x"] - obstacle[0], s["y"] - obstacle[1]
        d = math.hypot(dx, dy)
        if d > 0.8:
            return None
        push = 0.6 * (0.8 - d) / 0.8 / d
        return (push * dx, push * dy)

    def simulate(with_avoid):
        subs = [Behavior.leaf("WalkToBall", {"gait": walk})]
        if with_avoid:
            subs.append(Behavior.leaf("AvoidObstacle", {"gait": avoid}))
        hsm = HSM(
            Behavior("Go", [ControlState("Go", activates=subs)]),
            [VirtualActuator("gait", Superposition(max_norm=0.3), default=(0.0, 0.0))],
        )
        x, y, closest, dt = 0.0, 0.0, math.inf, 0.05
        for k in range(400):
            vx, vy = hsm.tick({"x": x, "y": y}, k * dt).commands["gait"]
            x, y = x + vx * dt, y + vy * dt
            closest = min(closest, math.hypot(x - obstacle[0], y - obstacle[1]))
        return closest, math.hypot(x - ball[0], y - ball[1])

    straight_closest, _ = simulate(with_avoid=False)
    assert straight_closest < radius  # walking straight would hit the obstacle
    closest, to_ball = simulate(with_avoid=True)
    assert closest > radius  # the fused field steers around it
    assert to_ball < 0.1  # ... and still reaches the ball


# --- voting ------------------------------------------------------------------------------------
KICKS = ("right_forward", "left_forward", "right_side")


def test_voting_majority_with_weights():
    res = Voting(options=KICKS).fuse(
        "va",
        [
            req("a", "left_forward", 1.0),
            req("b", "right_side", 1.0),
            req("c", "right_side", 0.5),
            req("d", "left_forward", 0.2),
        ],
        None,
    )
    assert res.command == "right_side"
    assert {c.behavior: c.outcome for c in res.trace} == {"a": LOST, "b": USED, "c": USED, "d": LOST}
    assert [c.share for c in res.trace if c.outcome == USED] == pytest.approx([1 / 1.5, 0.5 / 1.5])
    assert res.detail["tally"]["left_forward"] == pytest.approx(1.2) and not res.detail["tie_broken"]


def test_voting_tie_is_broken_by_declared_order_and_abstentions_do_not_count():
    reqs = [req("z", None), req("a", "right_side"), req("b", "left_forward"), req("c", None)]
    res = Voting(options=KICKS).fuse("va", reqs, None)
    assert res.command == "left_forward"  # declared before right_side
    assert res.detail["tie_broken"]
    assert [c.outcome for c in res.trace if c.behavior in "zc"] == [ABSTAINED, ABSTAINED]
    # reordering the requests does not change the winner
    assert Voting(options=KICKS).fuse("va", reqs[::-1], None).command == "left_forward"
    # no declared options: tie broken by the option's string
    assert Voting().fuse("va", [req("a", "b_opt"), req("b", "a_opt")], None).command == "a_opt"


def test_voting_all_abstain_gives_default_and_scores_can_veto():
    assert Voting(options=KICKS).fuse("va", [req("a", None)], "right_forward").command == "right_forward"
    res = Voting(options=KICKS).fuse(
        "va", [req("a", "left_forward", 1.0), req("b", {"left_forward": -2.0, "right_side": 0.5})], None
    )
    assert res.command == "right_side"
    assert Voting().fuse("va", [req("a", {"x": -1.0})], "none").command == "none"


def test_voting_rejects_unknown_options():
    with pytest.raises(FusionError, match="'a' voted for unknown option 'banana'"):
        Voting(options=KICKS).fuse("va", [req("a", "banana")], None)
    with pytest.raises(HierarchyError, match="default 'banana'"):
        VirtualActuator("kick", Voting(options=KICKS), default="banana")


# --- priority ----------------------------------------------------------------------------------
def test_priority_highest_wins_then_weight_then_name():
    p = Priority()
    assert p.fuse("va", [req("a", 1, priority=1), req("b", 2, priority=3), req("c", 3, priority=2)], 0).command == 2
    assert p.fuse("va", [req("b", 1, weight=1), req("a", 2, weight=2)], 0).command == 2
    res = p.fuse("va", [req("b", 1), req("a", 2)], 0)
    assert res.command == 2 and [c.outcome for c in res.trace] == [LOST, USED]
    assert p.fuse("va", [], "idle").command == "idle"


# --- registry / config -------------------------------------------------------------------------
def test_make_fusion_from_config_and_errors():
    assert isinstance(make_fusion({"type": "superposition", "max_norm": 1.0}), Superposition)
    assert isinstance(make_fusion("winner_take_all"), Priority)
    with pytest.raises(HierarchyError, match=r"'gait': unknown fusion 'magic'"):
        make_fusion("magic", "gait")
    with pytest.raises(HierarchyError, match="bad 'voting' fusion options"):
        make_fusion({"type": "voting", "colour": "red"}, "kick")
    with pytest.raises(HierarchyError, match="fusion must be"):
        make_fusion(42, "kick")


def test_a_custom_mechanism_can_be_registered_and_configured_per_robot():
    @register_fusion("test_mean")
    @dataclass(frozen=True)
    class Mean(FusionMechanism):
        def fuse(self, va, requests, default):
            live = [r for r in requests if r.value is not None]
            if not live:
                return FusionResult(va, default)
            m = sum(r.value for r in live) / len(live)
            return FusionResult(
                va,
                m,
                tuple(
                    Contribution(r.behavior, r.state, r.value, r.weight, r.priority, 1 / len(live), USED) for r in live
                ),
            )

    assert FUSION_MECHANISMS["test_mean"] is Mean
    root = Behavior(
        "R", [ControlState("S", activates=[Behavior.leaf("A", {"v": 1.0}), Behavior.leaf("B", {"v": 3.0})])]
    )
    robot_x = HSM(root, ActuatorSet.from_config({"v": {"fusion": "test_mean"}}))
    robot_y = HSM(root, ActuatorSet.from_config({"v": {"fusion": {"type": "priority"}}}))
    assert robot_x.tick({}, 0).commands["v"] == 2.0
    assert robot_y.tick({}, 0).commands["v"] == 1.0  # tie -> name order: A
    with pytest.raises(ValueError, match="already registered"):
        register_fusion("test_mean")(Priority)


def test_actuator_set_config_errors_and_replace():
    with pytest.raises(HierarchyError, match="needs a 'fusion'"):
        ActuatorSet.from_config({"gait": {}})
    with pytest.raises(HierarchyError, match="unknown config keys"):
        ActuatorSet.from_config({"gait": {"fusion": "priority", "gain": 2}})
    with pytest.raises(HierarchyError, match="declared twice"):
        ActuatorSet([VirtualActuator("a", "priority"), VirtualActuator("a", "voting")])
    vas = ActuatorSet.from_config({"gait": {"fusion": "superposition", "default": (0, 0)}})
    swapped = vas.replace("gait", fusion=Priority())
    assert isinstance(swapped["gait"].fusion, Priority) and isinstance(vas["gait"].fusion, Superposition)
    assert swapped["gait"].default == (0, 0)
