"""Build-time errors name the offending behavior, state, transition or VA."""

import pytest

from behaviors import HSM, Behavior, Condition, ControlState, HierarchyError, Priority, Transition, VirtualActuator

ok = Condition("ok", lambda s, c: True)
VAS = [VirtualActuator("gait", Priority()), VirtualActuator("head", Priority())]


def leaf(name):
    return Behavior(name, [ControlState("Idle")])


def test_state_activating_an_unknown_behavior():
    root = Behavior("Attacker", [ControlState("ApproachBall", activates=["WalkToBal"])])
    with pytest.raises(
        HierarchyError, match="behavior 'Attacker', state 'ApproachBall' activates unknown behavior 'WalkToBal'"
    ):
        HSM(root, VAS)


def test_cycle_in_the_hierarchy_names_the_cycle():
    a = Behavior("A", [ControlState("SA", activates=["B"])])
    b = Behavior("B", [ControlState("SB", activates=["C"])])
    c = Behavior("C", [ControlState("SC1"), ControlState("SC2", activates=["A"])])
    with pytest.raises(HierarchyError, match=r"cycle in the behavior hierarchy: A\[SA\] -> B\[SB\] -> C\[SC2\] -> A"):
        HSM(a, VAS, [b, c])


def test_self_activation_is_a_cycle():
    with pytest.raises(HierarchyError, match=r"cycle .*: A\[S\] -> A"):
        HSM(Behavior("A", [ControlState("S", activates=["A"])]), VAS)


def test_reuse_is_not_a_cycle():
    shared = leaf("Shared")
    root = Behavior(
        "R", [ControlState("S", activates=[Behavior("X", [ControlState("S", activates=[shared])]), shared])]
    )
    HSM(root, VAS)


def test_transition_to_an_unknown_state():
    with pytest.raises(
        HierarchyError, match="behavior 'Attacker', state 'LineUp': transition 'ok' targets unknown state 'Kik'"
    ):
        Behavior("Attacker", [ControlState("LineUp", transitions=[Transition("Kik", ok)]), ControlState("Kick")])


def test_policy_for_an_undeclared_va():
    with pytest.raises(
        HierarchyError,
        match="behavior 'TrackBall', state 'Track' has a policy for virtual "
        "actuator 'gait' that behavior 'TrackBall' does not declare",
    ):
        Behavior("TrackBall", [ControlState("Track", policies={"head": (0, 0), "gait": (0, 0, 0)})], writes=("head",))


def test_declared_va_the_robot_does_not_have():
    b = Behavior.leaf("Kicker", {"kick": "left"})
    with pytest.raises(
        HierarchyError,
        match="behavior 'Kicker' writes unknown virtual actuator 'kick'; this robot "
        r"has \['gait', 'head'\]",
    ):
        HSM(b, VAS)


def test_final_state_must_be_idle():
    with pytest.raises(HierarchyError, match="behavior 'K', state 'Done' is final"):
        Behavior("K", [ControlState("Done", final=True, policies={"kick": "left"})], writes="kick")
    with pytest.raises(HierarchyError, match="state 'Done' is final"):
        Behavior("K", [ControlState("Done", final=True, activates=["X"])])


@pytest.mark.parametrize(
    "make, msg",
    [
        (lambda: Behavior("B", []), "behavior 'B' has no control states"),
        (lambda: Behavior("", [ControlState("S")]), "non-empty string name"),
        (lambda: Behavior("B", [ControlState("S"), ControlState("S")]), "two states named 'S'"),
        (lambda: Behavior("B", [ControlState("S")], initial="T"), "initial state 'T'"),
        (
            lambda: Behavior("B", [ControlState("S", transitions=[Transition("S", lambda s, c: True)])]),
            "transition to 'S' needs a name",
        ),
        (lambda: Behavior("B", [ControlState("S", activates=["X", "X"])]), "activates the same behavior twice"),
        (lambda: Transition("S", ok, min_dwell=-1.0), "min_dwell must be >= 0"),
    ],
)
def test_definition_errors(make, msg):
    with pytest.raises(HierarchyError, match=msg):
        make()


def test_two_different_behaviors_with_one_name():
    root = Behavior(
        "R",
        [
            ControlState("S", activates=[Behavior.leaf("X", {"gait": 1})]),
            ControlState("T", activates=[Behavior.leaf("X", {"gait": 2})]),
        ],
    )
    with pytest.raises(HierarchyError, match="two different behaviors are named 'X'"):
        HSM(root, VAS)


def test_unknown_root():
    with pytest.raises(HierarchyError, match="root behavior 'Nope'"):
        HSM("Nope", VAS, [leaf("A")])


def test_hierarchy_error_is_a_value_error():
    assert issubclass(HierarchyError, ValueError)
