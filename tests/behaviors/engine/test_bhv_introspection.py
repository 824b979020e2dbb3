"""Introspection: records, transition log, text tree, DOT and Mermaid export."""

import re

from fig3_attacker import Attacker, FakeWorld, make_hsm

from behaviors import HSM, Behavior, ControlState, export_dot, export_mermaid, render_text


def test_activation_path_records_carry_state_timers_and_params():
    hsm = make_hsm()
    hsm.tick(FakeWorld(), 0.0)
    r = hsm.tick(FakeWorld(ball_seen=True, ball_distance=2.0), 0.5)
    rec = r.record("WalkToBall")
    assert (rec.state, rec.depth, rec.parent, dict(rec.params)) == ("Active", 1, "Attacker", {"speed": 0.2})
    assert rec.time_in_state == 0.0 and r.record("Attacker").time_since_activation == 0.5
    (tr,) = r.transitions
    assert (tr.time, tr.tick, tr.behavior, tr.source, tr.target, tr.condition) == (
        0.5,
        2,
        "Attacker",
        "SearchBall",
        "ApproachBall",
        "Ball Found",
    )


def test_transition_log_is_bounded():
    from behaviors import Condition, Transition

    flip = Condition("flip", lambda s, c: True)
    b = Behavior(
        "B",
        [
            ControlState("A", transitions=[Transition("B", flip)]),
            ControlState("B", transitions=[Transition("A", flip)]),
        ],
    )
    hsm = HSM(b, [], log_size=5)
    for t in range(20):
        hsm.tick({}, t)
    assert len(hsm.transition_log) == 5 and hsm.transition_log[-1].time == 19.0


def test_render_text_marks_a_shared_behavior():
    shared = Behavior.leaf("Shared", {"v": 1})
    root = Behavior(
        "Root", [ControlState("S", activates=[Behavior("L", [ControlState("X", activates=[shared])]), shared])]
    )
    text = render_text(HSM(root, {"v": {"fusion": "priority"}}).tick({}, 0.0))
    assert text.splitlines()[1:] == [
        "Root: S (0.00s)",
        "  L: X (0.00s)",
        "    Shared: Active (0.00s)  v=1 used",
        "  Shared (shared, ran once above)",
    ]


def test_export_dot_lists_states_transitions_and_sub_behaviors():
    dot = export_dot(make_hsm())
    assert dot.startswith("digraph HSM {") and dot.rstrip().endswith("}")
    assert 'subgraph "cluster_Attacker"' in dot
    assert '"Attacker.SearchBall" [label="SearchBall", peripheries=2];' in dot
    assert '"Attacker.LineUp" -> "Attacker.Kick" [label="Open Shot"];' in dot
    assert '"Attacker.LineUp" -> "Attacker.ApproachBall" [label="Ball Far"];' in dot
    assert (
        '"Attacker.ApproachBall" -> "AvoidObstacle.Active" [style=dashed, arrowhead=empty, '
        'lhead="cluster_AvoidObstacle"];' in dot
    )
    assert '"KickBall.Done" [label="Done", shape=box, style=filled, fillcolor=lightgrey];' in dot
    # every behavior of the hierarchy has a cluster; braces balance
    assert len(re.findall(r"subgraph \"cluster_", dot)) == len(make_hsm().behaviors) == 8
    assert dot.count("{") == dot.count("}")


def test_export_mermaid_lists_states_transitions_and_sub_behaviors():
    mm = export_mermaid(make_hsm())
    lines = mm.splitlines()
    assert lines[0] == "flowchart TD"
    assert '  subgraph B_Attacker["Attacker"]' in lines
    assert "    B_Attacker__start(( )) --> B_Attacker__SearchBall" in lines
    assert '    B_Attacker__SearchBall -->|"Ball Found"| B_Attacker__ApproachBall' in lines
    assert '    B_Attacker__Kick -->|"Kick Done"| B_Attacker__SearchBall' in lines
    for sub in ("WalkToBall", "TrackBall", "AvoidObstacle"):
        assert f"  B_Attacker__ApproachBall -.-> B_{sub}" in lines
    assert '    B_KickBall__Done[["Done"]]' in lines
    assert lines.count("  end") == 8


def test_exports_cover_the_definition_not_the_runtime():
    hsm = make_hsm()
    before = (export_dot(hsm), export_mermaid(hsm))
    hsm.tick(FakeWorld(ball_seen=True, ball_distance=0.1), 0.0)
    assert (export_dot(hsm), export_mermaid(hsm)) == before
    assert Attacker.state("ApproachBall").activates == ("WalkToBall", "TrackBall", "AvoidObstacle")


def test_one_preorder_serves_the_flat_mode_the_exporters_and_the_text_view():
    """The static hierarchy is walked in one place (behaviors.engine.behavior.preorder): depth
    first, state by state, a reused behavior expanded once and reported again where reached."""
    from behaviors.engine.behavior import preorder
    from behaviors.soccer.graph import hierarchy_text

    shared = Behavior.leaf("Shared", {"v": 1})
    inner = Behavior("L", [ControlState("X", activates=[shared])])
    root = Behavior("Root", [ControlState("S", activates=[inner]), ControlState("T", activates=[shared])])
    hsm = HSM(root, {"v": {"fusion": "priority"}})
    visits = [(v.behavior, v.depth, v.parent, v.state, v.first) for v in preorder(hsm.behaviors, "Root")]
    assert visits == [
        ("Root", 0, None, None, True),
        ("L", 1, "Root", "S", True),
        ("Shared", 2, "L", "X", True),
        ("Shared", 1, "Root", "T", False),
    ]
    assert hsm.total_behaviors == 3
    assert export_dot(hsm).index("cluster_L") < export_dot(hsm).index("cluster_Shared")
    text = hierarchy_text(hsm)
    assert "  state S (initial) runs L" in text and "Shared (see above)  [Root.T]" in text
    assert text.count("Shared  [L.X]") == 1
