"""Tick semantics: top-down arbitration, one transition per tick, reuse, commonality,
re-activation, timers, determinism, read-only sensors and runtime errors."""

import dataclasses
import math

import pytest

from behaviors import (
    HSM,
    OVERRIDDEN,
    USED,
    Behavior,
    BehaviorError,
    Command,
    Condition,
    ControlState,
    Policy,
    Priority,
    Superposition,
    Threshold,
    Transition,
    VirtualActuator,
    VirtualSensors,
    Voting,
    condition,
)

always = Condition("always", lambda s, c: True)


def flag(name):
    return Condition(name, lambda s, c: s.get(name, False))


def vas(*names, fusion=Priority):
    return [VirtualActuator(n, fusion()) for n in names]


def test_at_most_one_transition_per_behavior_per_tick():
    b = Behavior(
        "B",
        [
            ControlState("A", transitions=[Transition("B", always)]),
            ControlState("B", transitions=[Transition("C", always)]),
            ControlState("C"),
        ],
    )
    hsm = HSM(b, [])
    assert [hsm.tick({}, t).state_of("B") for t in (0, 1, 2, 3)] == ["B", "C", "C", "C"]


def test_first_enabled_transition_in_declaration_order_wins():
    b = Behavior(
        "B",
        [
            ControlState("A", transitions=[Transition("X", flag("x")), Transition("Y", always)]),
            ControlState("X"),
            ControlState("Y"),
        ],
    )
    assert HSM(b, []).tick({"x": True}, 0).state_of("B") == "X"
    assert HSM(b, []).tick({"x": False}, 0).state_of("B") == "Y"


def test_top_down_a_parent_transition_switches_children_in_the_same_tick():
    calls = []
    child1 = Behavior.leaf("One", {"out": lambda s, c: calls.append("One") or 1})
    child2 = Behavior.leaf("Two", {"out": lambda s, c: calls.append("Two") or 2})
    parent = Behavior(
        "P",
        [
            ControlState("S1", activates=[child1], transitions=[Transition("S2", flag("go"))]),
            ControlState("S2", activates=[child2]),
        ],
    )
    hsm = HSM(parent, vas("out"))
    assert hsm.tick({}, 0).commands["out"] == 1
    r = hsm.tick({"go": True}, 1)
    assert r.active == ("P", "Two") and r.commands["out"] == 2
    assert r.activated == ("Two",) and r.deactivated == ("One",)
    assert calls == ["One", "Two"]  # One did not run in the tick its parent left S1


def test_reused_behavior_runs_once_per_tick_and_its_request_counts_once():
    runs = {"cond": 0, "policy": 0}

    def counting_cond(s, c):
        runs["cond"] += 1
        return False

    def counting_policy(s, c):
        runs["policy"] += 1
        return (1.0,)

    shared = Behavior(
        "Shared",
        [ControlState("S", policies={"v": counting_policy}, transitions=[Transition("S", counting_cond)])],
        writes="v",
    )
    left = Behavior("Left", [ControlState("L", activates=[shared])])
    right = Behavior("Right", [ControlState("R", activates=["Shared"])])
    root = Behavior("Root", [ControlState("Both", activates=[left, right, shared])])
    hsm = HSM(root, [VirtualActuator("v", Superposition())])
    r = hsm.tick({}, 0.0)
    assert runs == {"cond": 1, "policy": 1}
    assert r.commands["v"] == (1.0,)
    assert [c.behavior for c in r.fusion["v"].trace] == ["Shared"]
    rec = r.record("Shared")
    assert rec.parent == "Left" and rec.depth == 2 and set(rec.also_under) == {"Right", "Root"}
    assert r.active == ("Root", "Left", "Shared", "Right")


def _commonality_hsm(child_head=None, overridable=True, grandchild_head=None):
    grand_pol = {"head": grandchild_head} if grandchild_head else {}
    grand = Behavior("Grand", [ControlState("G", policies=grand_pol)], writes=tuple(grand_pol))
    child_pol = {"head": child_head} if child_head else {}
    child = Behavior("Child", [ControlState("C", activates=[grand], policies=child_pol)], writes=tuple(child_pol))
    other = Behavior.leaf("Other", {"gait": (0.1,)})
    top = Behavior(
        "Top",
        [ControlState("T", activates=[child, other], policies={"head": Policy((1.0, 0.0), overridable=overridable)})],
        writes=("head",),
    )
    return HSM(top, [VirtualActuator("head", Superposition()), VirtualActuator("gait", Superposition())])


def test_commonality_parent_policy_is_the_default_for_its_subtree():
    r = _commonality_hsm().tick({}, 0)
    assert r.commands["head"] == (1.0, 0.0)
    assert r.fusion["head"].contributors == ("Top",)


def test_commonality_a_request_anywhere_in_the_subtree_overrides_the_default():
    for kwargs in ({"child_head": (0.0, 2.0)}, {"grandchild_head": (0.0, 2.0)}):
        r = _commonality_hsm(**kwargs).tick({}, 0)
        assert r.commands["head"] == (0.0, 2.0)
        outcomes = {c.behavior: c.outcome for c in r.fusion["head"].trace}
        assert outcomes["Top"] == OVERRIDDEN and USED in outcomes.values()


def test_commonality_an_abstaining_child_does_not_override():
    r = _commonality_hsm(child_head=lambda s, c: None).tick({}, 0)
    assert r.commands["head"] == (1.0, 0.0)


def test_commonality_non_overridable_policy_fuses_with_the_subtree():
    r = _commonality_hsm(child_head=(0.0, 2.0), overridable=False).tick({}, 0)
    assert r.commands["head"] == (1.0, 2.0)


class _Restart:
    def __init__(self, keep_state):
        close = Threshold("close", lambda s, c: s.get("d"), enter_below=0.3, leave_above=0.5)
        self.child = Behavior(
            "Child",
            [
                ControlState("First", policies={"out": "first"}, transitions=[Transition("Second", flag("next"))]),
                ControlState("Second", policies={"out": lambda s, c: "second+close" if c.latch("close") else "second"}),
            ],
            writes="out",
            keep_state=keep_state,
            latches=[close],
        )
        self.root = Behavior(
            "Root",
            [
                ControlState("On", activates=[self.child], transitions=[Transition("Off", flag("off"))]),
                ControlState("Off", transitions=[Transition("On", flag("on"))]),
            ],
        )
        self.hsm = HSM(self.root, vas("out", fusion=Voting))


@pytest.mark.parametrize("keep_state", [False, True])
def test_reactivation_restarts_unless_keep_state(keep_state):
    h = _Restart(keep_state).hsm
    assert h.tick({}, 0.0).commands["out"] == "first"
    r = h.tick({"next": True, "d": 0.1}, 1.0)
    assert r.commands["out"] == "second+close"
    h.context("Child").memory["seen"] = True
    r = h.tick({"off": True}, 2.0)
    assert r.state_of("Child") is None and r.deactivated == ("Child",) and r.commands["out"] is None
    r = h.tick({"on": True, "d": 0.4}, 5.0)  # 0.4: inside the hysteresis band, latch keeps its value
    rec = r.record("Child")
    assert rec.time_in_state == 0.0 and rec.time_since_activation == 0.0
    if keep_state:
        assert r.commands["out"] == "second+close" and h.context("Child").memory == {"seen": True}
    else:
        assert r.commands["out"] == "first" and h.context("Child").memory == {}
        assert h.tick({"next": True, "d": 0.4}, 6.0).commands["out"] == "second"  # latch was reset


def test_timers_time_in_state_and_since_activation():
    seen = []
    child = Behavior(
        "C",
        [
            ControlState("A", transitions=[Transition("B", lambda s, c: c.time_in_state >= 0.5, "half")]),
            ControlState("B", policies={"t": lambda s, c: seen.append((c.time_in_state, c.time_since_activation))}),
        ],
        writes="t",
    )
    root = Behavior("R", [ControlState("S", activates=[child])])
    hsm = HSM(root, vas("t"))
    for k in range(11):
        r = hsm.tick({}, 1.0 + 0.1 * k)
    assert r.state_of("C") == "B"
    assert seen[0] == pytest.approx((0.0, 0.5)) and seen[-1] == pytest.approx((0.5, 1.0))
    assert r.record("C").time_in_state == pytest.approx(0.5)
    assert hsm.transition_log[-1].time == pytest.approx(1.5)


def test_same_inputs_same_outputs():
    def run():
        from fig3_attacker import FakeWorld, make_hsm

        hsm, out = make_hsm(), []
        worlds = [
            FakeWorld(),
            FakeWorld(ball_seen=True, ball_distance=1.0, obstacle=(0.2, 0.1)),
            FakeWorld(ball_seen=True, ball_distance=0.2, goal_in_front=True),
        ]
        for k in range(120):
            out.append(hsm.tick(worlds[(k // 40)], k * 0.02))
        return out, hsm.transition_log

    a, b = run(), run()
    assert a == b
    assert [r.commands for r in a[0]] == [r.commands for r in b[0]]


def test_one_definition_many_robots_keeps_separate_state():
    b = Behavior("B", [ControlState("A", transitions=[Transition("B", flag("go"))]), ControlState("B")])
    r1, r2 = HSM(b, []), HSM(b, [])
    r1.tick({"go": True}, 0)
    r2.tick({}, 0)
    assert (r1.state_of("B"), r2.state_of("B")) == ("B", "A")


def test_clock_belongs_to_the_caller():
    hsm = HSM(Behavior("B", [ControlState("A")]), [])
    hsm.tick({}, 1.0)
    hsm.tick({}, 1.0)  # same time is fine
    with pytest.raises(ValueError, match="non-decreasing"):
        hsm.tick({}, 0.5)
    with pytest.raises(ValueError, match="finite"):
        hsm.tick({}, math.nan)
    hsm.reset()
    assert hsm.tick({}, 0.0).tick == 1


@dataclasses.dataclass(frozen=True)
class Snap(VirtualSensors):
    x: float = 0.0


@dataclasses.dataclass
class Mutable:
    x: float = 0.0


def _writer(pol):
    return HSM(Behavior.leaf("W", {"out": pol}), vas("out"))


def test_sensors_are_read_only():
    with pytest.raises(BehaviorError, match="behavior 'W', state 'Active', policy for virtual actuator 'out'"):
        _writer(lambda s, c: setattr(s, "x", 1.0)).tick(Snap(), 0)

    def assign(s, c):
        s["x"] = 1.0

    raw = {"x": 0.0}
    with pytest.raises(BehaviorError, match="does not support item assignment"):
        _writer(assign).tick(raw, 0)
    assert raw == {"x": 0.0}
    with pytest.raises(TypeError, match="read-only"):
        _writer(lambda s, c: 0).tick(Mutable(), 0)
    with pytest.raises(TypeError, match="non-frozen"):

        @dataclasses.dataclass
        class Sub(VirtualSensors):
            y: int = 0


def test_a_raising_condition_names_behavior_state_and_condition():
    @condition(name="Ball Close")
    def bad(s, c):
        return 1 / 0

    hsm = HSM(Behavior("Striker", [ControlState("Approach", transitions=[Transition("Approach", bad)])]), [])
    with pytest.raises(
        BehaviorError, match="behavior 'Striker', state 'Approach', condition 'Ball Close': ZeroDivisionError"
    ) as info:
        hsm.tick({}, 0)
    assert isinstance(info.value.__cause__, ZeroDivisionError)
    assert (info.value.behavior, info.value.state) == ("Striker", "Approach")


def test_command_sets_weight_and_priority_per_tick():
    a = Behavior.leaf("A", {"h": Policy(lambda s, c: Command("a", priority=5.0), priority=0.0)})
    b = Behavior.leaf("B", {"h": Policy("b", priority=1.0)})
    hsm = HSM(Behavior("R", [ControlState("S", activates=[a, b])]), vas("h"))
    r = hsm.tick({}, 0)
    assert r.commands["h"] == "a" and r.fusion["h"].trace[0].priority == 5.0


def test_joint_policy_coordinates_vas_and_is_checked_at_tick_time():
    ok = Behavior("J", [ControlState("S", joint_policy=lambda s, c: {"a": 1, "b": 2})], writes=("a", "b"))
    r = HSM(ok, vas("a", "b")).tick({}, 0)
    assert dict(r.commands) == {"a": 1, "b": 2}
    sneaky = Behavior("J", [ControlState("S", joint_policy=lambda s, c: {"a": 1, "b": 2})], writes=("a",))
    with pytest.raises(BehaviorError, match="behavior 'J', state 'S', joint policy: writes virtual actuator 'b'"):
        HSM(sneaky, vas("a", "b")).tick({}, 0)


def test_observers_see_every_tick_result():
    hsm = HSM(Behavior("B", [ControlState("A")]), [])
    seen = []
    hsm.observers.append(seen.append)
    r = hsm.tick({}, 0)
    assert seen == [r]


def test_finished_on_an_unknown_behavior_is_an_error():
    b = Behavior("B", [ControlState("A", transitions=[Transition("A", lambda s, c: c.finished("Nope"), "nope")])])
    with pytest.raises(BehaviorError, match="no such behavior"):
        HSM(b, []).tick({}, 0)


def test_the_engine_stays_consistent_after_a_failing_tick():
    boom = Condition("boom", lambda s, c: 1 / 0 if s.get("boom") else False)
    x = Behavior("X", [ControlState("S", transitions=[Transition("S", boom)])])
    root = Behavior(
        "Root", [ControlState("A", activates=[x], transitions=[Transition("B", flag("leave"))]), ControlState("B")]
    )
    hsm = HSM(root, [])
    with pytest.raises(BehaviorError, match="behavior 'X', state 'S', condition 'boom'"):
        hsm.tick({"boom": True}, 0.0)  # X got activated before it failed
    r = hsm.tick({"leave": True}, 0.1)
    assert r.active == ("Root",) and r.deactivated == ("X",) and hsm.state_of("X") is None


def test_variant_reuses_a_definition_with_other_params():
    walk = Behavior.leaf("WalkTo", {"gait": lambda s, c: (c.params["speed"],)}, params={"speed": 0.1})
    fast = walk.variant("WalkFast", speed=0.3)
    root = Behavior(
        "R",
        [
            ControlState("Slow", activates=[walk], transitions=[Transition("Fast", flag("hurry"))]),
            ControlState("Fast", activates=[fast]),
        ],
    )
    hsm = HSM(root, [VirtualActuator("gait", Superposition())])
    assert hsm.tick({}, 0).commands["gait"] == (0.1,)
    r = hsm.tick({"hurry": True}, 1)
    assert r.commands["gait"] == (0.3,) and dict(r.record("WalkFast").params) == {"speed": 0.3}
    assert dict(walk.params) == {"speed": 0.1}
