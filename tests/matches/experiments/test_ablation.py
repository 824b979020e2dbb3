"""The ablation: its variant team files, the engine switches they use, its result figures and the
`hsm-soccer ablation` command (docs/ablation.md)."""

import dataclasses
import json
import os
import random

import pytest

from behaviors import (
    HSM,
    Behavior,
    ControlState,
    HierarchyError,
    Policy,
    Priority,
    Superposition,
    Threshold,
    Transition,
    VirtualActuator,
)
from behaviors.engine.conditions import after
from behaviors.soccer import build_soccer_robot
from behaviors.soccer.actuators import actuator_set
from behaviors.soccer.robot import build_hierarchy
from behaviors.soccer.team_config import TeamConfig
from matches.experiments.ablation import VARIANTS, AblationConfig, run_ablation
from matches.play.results import write_json_atomic
from matches.play.play_figures import SUMMARY_FIGURES
from matches.play.team_file import load_team_file
from matches.experiments.tournament import MatchJob

FILES = {v.name: v.path() for v in VARIANTS}

#: ablation.json keys: the contract with the HTML report (matches/report/stats_report.py)
TOP_KEYS = {"kind", "opponent", "perception", "match_seconds", "seeds", "workers", "wall_seconds", "variants"}
FIGURES = {
    "goals_for",
    "goals_against",
    "falls",
    "robot_contacts",
    "flip_flops_per_min",
    "role_changes_per_min",
    "behavior_cpu_ms_per_tick",
    "active_behaviors_per_tick",
} | set(SUMMARY_FIGURES)
VARIANT_KEYS = {
    "name",
    "description",
    "team_file",
    "matches",
    "failed",
    "wins",
    "draws",
    "losses",
    "win_rate",
    "draw_rate",
    "loss_rate",
    "total_behaviors",
    "goalless_matches",
} | FIGURES


def differences(config: TeamConfig) -> dict:
    """The sections (and actuator overrides) in which a team differs from the default team."""
    default = TeamConfig()
    out = {}
    for f in dataclasses.fields(TeamConfig):
        if f.name in ("base_dir", "team"):
            continue
        if getattr(config, f.name) != getattr(default, f.name):
            out[f.name] = getattr(config, f.name)
    return out


# ---- the variant files ------------------------------------------------------------------------------


def test_variant_files_ship_with_the_package_and_differ_from_the_default_in_one_thing():
    assert set(FILES) == {"hsm_fusion", "arbitration_only", "flat_fusion", "no_hysteresis"}
    teams = {name: load_team_file(path) for name, path in FILES.items()}
    for name, team in teams.items():
        assert (team.robots, team.brain) == (3, "soccer")
        assert team.behavior.team.name == name
    assert differences(teams["hsm_fusion"].behavior) == {}
    assert differences(teams["arbitration_only"].behavior) == {
        "actuators": {
            "gait": {"fusion": {"type": "priority"}},
            "kick": {"fusion": {"type": "priority", "ballots": True}},
        }
    }
    assert differences(teams["flat_fusion"].behavior) == {
        "engine": dataclasses.replace(TeamConfig().engine, hierarchy="flat")
    }
    assert differences(teams["no_hysteresis"].behavior) == {
        "engine": dataclasses.replace(TeamConfig().engine, hysteresis="off")
    }


def test_unknown_engine_values_name_the_key_and_the_choices():
    with pytest.raises(ValueError, match=r"\[engine\] hierarchy must be one of 'hsm', 'flat', got 'flt'"):
        TeamConfig.from_dict({"engine": {"hierarchy": "flt"}})
    with pytest.raises(ValueError, match=r"\[engine\] hysteresis must be one of 'on', 'off', got 'none'"):
        TeamConfig.from_dict({"engine": {"hysteresis": "none"}})
    with pytest.raises(HierarchyError, match="hierarchy must be one of 'hsm', 'flat'"):
        HSM(Behavior.leaf("A", {}), [], hierarchy="tree")


# ---- arbitration_only: winner-take-all gait and kick ------------------------------------------------


def two_walkers() -> Behavior:
    """ApproachBall's pattern: a walk (priority 0) and AvoidObstacle (priority 1) side by side."""
    walk = Behavior.leaf("WalkToBall", {"gait": (0.1, 0.0, 0.2)})
    avoid = Behavior.leaf("AvoidObstacle", {"gait": Policy(lambda s, c: s["avoid"], priority=1.0)})
    return Behavior("Approach", [ControlState("Go", activates=[walk, avoid])])


def test_arbitration_only_fuses_the_gait_winner_take_all_and_the_default_superposes():
    wta = HSM(two_walkers(), actuator_set(load_team_file(FILES["arbitration_only"]).behavior))
    fused = HSM(two_walkers(), actuator_set(TeamConfig()))
    avoiding = {"avoid": (0.0, 0.05, 0.0)}
    assert wta.tick(avoiding, 0.0).commands["gait"] == (0.0, 0.05, 0.0)  # avoid wins outright
    assert fused.tick(avoiding, 0.0).commands["gait"] == pytest.approx((0.1, 0.05, 0.2))  # a detour
    # with nothing to avoid, the walk is the only request: winner-take-all walks
    assert wta.tick({"avoid": None}, 0.1).commands["gait"] == (0.1, 0.0, 0.2)


def test_winner_take_all_kick_takes_the_winners_best_scored_kick():
    kick = Behavior.leaf("KickBall", {"kick": lambda s, c: {"left_forward": 1.2, "right_forward": 1.9}})
    hsm = HSM(
        Behavior("Kick", [ControlState("K", activates=[kick])]),
        actuator_set(load_team_file(FILES["arbitration_only"]).behavior),
    )
    assert hsm.tick({}, 0.0).commands["kick"] == "right_forward"
    assert Priority(ballots=True).fuse("kick", [], None).command is None


def test_a_kick_ballot_under_plain_priority_is_a_clear_error():
    from behaviors.soccer.robot import SoccerRobot

    config = TeamConfig.from_dict({"actuators": {"kick": {"fusion": {"type": "priority"}}}})
    kick = Behavior.leaf("KickBall", {"kick": lambda s, c: {"left_forward": 1.0}})
    robot = SoccerRobot(HSM(Behavior("Kick", [ControlState("K", activates=[kick])]), actuator_set(config)), config)
    with pytest.raises(ValueError, match="ballots = true"):
        robot.tick({}, 0.0)


# ---- flat_fusion: every behaviour every tick ------------------------------------------------------


def tree() -> Behavior:
    """Root alternates A (activating Walk) and B (activating a counting FSA and Turn) every 0.1 s."""
    walk = Behavior.leaf("Walk", {"gait": (0.1, 0.0, 0.0)})
    turn = Behavior.leaf("Turn", {"gait": (0.0, 0.0, 0.3)})
    counter = Behavior(
        "Counter",
        [
            ControlState("One", transitions=[Transition("Two", after(0.05), name="t1")]),
            ControlState("Two", transitions=[Transition("Done", after(0.05), name="t2")]),
            ControlState("Done", final=True),
        ],
    )
    return Behavior(
        "Root",
        [
            ControlState(
                "A",
                activates=[walk],
                policies={"gait": (0.0, 0.1, 0.0)},
                transitions=[Transition("B", after(0.1), name="to B")],
            ),
            ControlState("B", activates=[counter, turn], transitions=[Transition("A", after(0.1), name="to A")]),
        ],
        writes=("gait",),
    )


def test_flat_mode_ticks_every_behaviour_every_tick_and_fuses_all_requests():
    gait = [VirtualActuator("gait", Superposition(dims=3), default=(0.0, 0.0, 0.0))]
    flat = HSM(tree(), gait, hierarchy="flat")
    hsm = HSM(tree(), gait)
    assert flat.total_behaviors == hsm.total_behaviors == 4
    counter_states = []
    for k in range(30):
        t = 0.02 * k
        res = flat.tick({}, t)
        assert len(res.path) == flat.total_behaviors
        # every leaf requests, and the root's default (state A) is not overridden by them
        root_default = 0.1 if flat.state_of("Root") == "A" else 0.0
        assert res.commands["gait"] == pytest.approx((0.1, root_default, 0.3))
        counter_states.append(flat.state_of("Counter"))
        assert len(hsm.tick({}, t).path) < hsm.total_behaviors
    # the Counter's own FSA runs, and restarts once it is done (no parent is left to restart it)
    assert counter_states[:8] == ["One", "One", "One", "Two", "Two", "Two", "Done", "One"]


def test_flat_fusion_team_runs_all_its_behaviours_in_a_match(tmp_path):
    from matches.play.match import MatchSetup, run_match

    setup = MatchSetup(
        seconds=2.0,
        seed=3,
        perception="oracle",
        rerun=False,
        out_dir=str(tmp_path),
        home=load_team_file(FILES["flat_fusion"]),
        away=load_team_file(None),
    )
    result = run_match(setup)
    n = build_soccer_robot().total_behaviors  # every behaviour reachable from the root
    home, away = result["teams"]["home"], result["teams"]["away"]
    assert home["total_behaviors"] == away["total_behaviors"] == n
    assert home["active_behaviors_per_tick"] == float(n)
    assert 0 < away["active_behaviors_per_tick"] < n
    assert home["behavior_cpu_ms_per_tick"] > 0 and away["behavior_cpu_ms_per_tick"] > 0
    for name, robot in result["robots"].items():
        # every brain tick of every robot: the brain decides at behavior_hz for the whole match
        assert robot["behavior_ticks"] == round(setup.seconds * setup.behavior_hz), name
        assert robot["total_behaviors"] == n, name


# ---- no_hysteresis ------------------------------------------------------------------------------


def flips(hysteresis: bool) -> int:
    close = Threshold("close", lambda s, c: s["d"], enter_below=0.4, leave_above=0.6)
    b = Behavior(
        "B",
        [
            ControlState("Far", transitions=[Transition("Near", close)]),
            ControlState("Near", transitions=[Transition("Far", ~close)]),
        ],
    )
    hsm = HSM(b, [], hysteresis=hysteresis)
    rng = random.Random(7)
    for k in range(1000):  # 1 -> 0 -> 1 over 20 s, with noise wider than the midpoint's margin
        t = 0.02 * k
        hsm.tick({"d": (1.0 - t / 10.0 if t < 10.0 else (t - 10.0) / 10.0) + rng.uniform(-0.08, 0.08)}, t)
    return len(hsm.transition_log)


def test_without_hysteresis_a_noisy_signal_flips_more():
    assert flips(True) == 2
    assert flips(False) > 10


def test_no_hysteresis_team_collapses_every_threshold_pair_and_dwell():
    config = load_team_file(FILES["no_hysteresis"]).behavior
    plain = config.without_hysteresis()
    a, d = TeamConfig().attacker, plain.attacker
    assert d.close_enter == d.close_leave == pytest.approx((a.close_enter + a.close_leave) / 2)
    assert d.kick_margin == d.kick_stay_margin == pytest.approx((a.kick_margin + a.kick_stay_margin) / 2)
    assert plain.ball.found_confidence == plain.ball.lost_confidence
    assert plain.ball.lost_hold == plain.roles.attacker_bonus_s == plain.roles.defender_bonus_m == 0.0
    thresholds, team_holds = [], []
    seen, todo = set(), [build_hierarchy(config)]
    while todo:
        b = todo.pop()
        if b.name in seen:
            continue
        seen.add(b.name)
        thresholds += [lt for lt in b.latches if isinstance(lt, Threshold)]
        if b.name == "Team":
            team_holds = [t.hold for st in b.states for t in st.transitions]
        todo += [sub for st in b.states for sub in st.inline]
    assert len(thresholds) >= 4 and team_holds
    for lt in thresholds:
        assert len(set(lt.thresholds.values())) == 1, lt  # enter == leave
    assert set(team_holds) == {0.0}
    assert build_soccer_robot(config).hsm.hysteresis is False


# ---- the command -------------------------------------------------------------------------------


def fake_match(job: MatchJob) -> dict:
    """A match without the simulator (module level: it runs in a worker process). flat_fusion wins
    every match 1:0, the rest draw; figures depend on the variant so the aggregation can be checked."""
    flat = "flat_fusion" in (job.home or "")
    os.makedirs(job.out_dir, exist_ok=True)
    with open(os.path.join(job.out_dir, "played"), "a") as fh:
        fh.write("x")
    teams = {
        side: {
            "falls": 0,
            "robot_contacts": job.seed,
            "flip_flops_per_minute": 1.0,
            "role_changes_per_minute": 0.5,
            "behavior_cpu_ms_per_tick": 0.2 if flat and side == "home" else 0.1,
            "active_behaviors_per_tick": 22.0 if flat and side == "home" else 7.0,
            "total_behaviors": 22,
        }
        for side in ("home", "away")
    }
    play = {key: float(job.seed) for key in SUMMARY_FIGURES}
    result = {
        "seed": job.seed,
        "partial": False,
        "score": {"home": int(flat), "away": 0},
        "play": play,
        "robots": {"home_1": {"falls": 1}, "away_1": {"falls": 0}},
        "teams": teams,
        "real_time_factor": 1.0,
        "sim_seconds": job.seconds,
        "wall_seconds": 1.0,
        "config": {
            "seconds": job.seconds,
            "perception": job.perception,
            "home": {"source": job.home},
            "away": {"source": "default"},
        },
    }
    write_json_atomic(os.path.join(job.out_dir, "result.json"), result)
    from matches.experiments.tournament import record_of

    return record_of(result)


def always_fails(job: MatchJob) -> dict:
    raise RuntimeError("a finished match must not be played again")


def test_ablation_writes_the_schema_and_a_table_and_resumes(tmp_path):
    config = AblationConfig(matches=3, workers=2, seconds=3.0, perception="oracle", out_dir=str(tmp_path))
    doc = run_ablation(config, match_fn=fake_match)
    on_disk = json.loads((tmp_path / "ablation.json").read_text())
    assert on_disk == json.loads(json.dumps(doc))
    assert set(on_disk) == TOP_KEYS
    assert (on_disk["kind"], on_disk["opponent"], on_disk["perception"], on_disk["seeds"]) == (
        "ablation",
        "default",
        "oracle",
        [0, 1, 2],
    )
    assert [v["name"] for v in on_disk["variants"]] == [v.name for v in VARIANTS]
    for v in on_disk["variants"]:
        assert set(v) == VARIANT_KEYS, v["name"]
        assert v["team_file"] == f"matches/teams/ablation/{v['name']}.toml"
        assert (v["matches"], v["failed"]) == (3, 0)
        for key in FIGURES:
            assert set(v[key]) == {"mean", "ci95", "n"} and v[key]["n"] == 3, key
        for key in ("win_rate", "draw_rate", "loss_rate"):
            assert set(v[key]) == {"p", "ci95"} and 0 <= v[key]["ci95"][0] <= v[key]["p"] <= v[key]["ci95"][1] <= 1
        assert v["robot_contacts"]["mean"] == 1.0 and v["falls"]["mean"] == 1.0
        assert v["goals_per_10min"]["mean"] == 1.0 and v["goalless_matches"] == (0 if v["name"] == "flat_fusion" else 3)
    flat = on_disk["variants"][2]
    assert (flat["wins"], flat["draws"], flat["losses"], flat["win_rate"]["p"]) == (3, 0, 0, 1.0)
    assert flat["active_behaviors_per_tick"]["mean"] == 22.0 and flat["total_behaviors"] == 22
    assert on_disk["variants"][0]["draws"] == 3
    md = (tmp_path / "ablation.md").read_text()
    for v in VARIANTS:
        assert f"| {v.name} | 3 |" in md
    assert "flat_fusion" in md.split("## What it found")[1] and "higher goals for" in md
    from matches.report import write_report  # the HTML report reads this very file

    html = open(write_report(str(tmp_path))).read()
    assert "state flip-flops per minute" in html and "no_hysteresis" in html

    again = run_ablation(config, match_fn=always_fails)
    assert [v["failed"] for v in again["variants"]] == [0, 0, 0, 0]
    assert [v["wins"] for v in again["variants"]] == [v["wins"] for v in doc["variants"]]
    assert (tmp_path / "flat_fusion" / "matches" / "seed_1" / "played").read_text() == "x"


def test_ablation_command_end_to_end_with_real_matches(tmp_path):
    from matches.cli import main

    assert main(["ablation", "--matches", "1", "--seconds", "2", "--perception", "oracle", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "ablation.json").read_text())
    assert set(doc) == TOP_KEYS and doc["match_seconds"] == 2.0
    by_name = {v["name"]: v for v in doc["variants"]}
    assert all(set(v) == VARIANT_KEYS and v["matches"] == 1 for v in by_name.values())
    n = build_soccer_robot().total_behaviors
    assert by_name["flat_fusion"]["active_behaviors_per_tick"]["mean"] == float(n)
    assert by_name["hsm_fusion"]["active_behaviors_per_tick"]["mean"] < n
    assert (tmp_path / "ablation.md").exists()
    html = (tmp_path / "report.html").read_text()
    assert "flat_fusion" in html and "<svg" in html
    assert (tmp_path / "flat_fusion" / "matches" / "seed_0" / "report.html").exists()


def test_ablation_bad_input_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="--matches must be at least 1"):
        run_ablation(AblationConfig(matches=0, out_dir=str(tmp_path)), match_fn=fake_match)
    with pytest.raises(ValueError, match="unknown backend 'mpi'"):
        run_ablation(AblationConfig(backend="mpi", out_dir=str(tmp_path)), match_fn=fake_match)
