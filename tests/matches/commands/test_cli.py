"""The command line works as the README says."""

import subprocess
import sys

import cv2
import mujoco

from matches.cli import COMMANDS, main


def test_help_lists_every_subcommand():
    out = subprocess.run(
        [sys.executable, "-m", "matches.cli", "--help"], capture_output=True, text=True, check=True
    ).stdout
    for name in COMMANDS:
        assert name.replace("_", "-") in out


def test_model_writes_files_that_plain_mujoco_loads(tmp_path):
    assert main(["model", "--out", str(tmp_path)]) == 0
    for name in ("robot.xml", "robot_placo.xml", "world_3v3.xml"):
        model = mujoco.MjModel.from_xml_path(str(tmp_path / name))
        assert model.nbody > 10
    world = mujoco.MjModel.from_xml_path(str(tmp_path / "world_3v3.xml"))
    assert world.nu == 6 * 20


def test_snapshot_renders_broadcast_and_head_view(tmp_path):
    out = tmp_path / "snap.png"
    assert main(["snapshot", "--out", str(out), "--settle", "0.1"]) == 0
    image = cv2.imread(str(out))
    assert image.shape == (540, 960 + 720, 3)
    # Neither half is blank: the field is green and the head view shows the turf.
    assert image[:, :960].std() > 10 and image[:, 960:].std() > 10


def test_unknown_robot_gets_a_clear_error(tmp_path, capsys):
    assert main(["snapshot", "--out", str(tmp_path / "x.png"), "--robot", "home_9"]) == 2
    assert "unknown robot 'home_9'" in capsys.readouterr().err


def test_match_bad_input_gets_a_clear_error(tmp_path, capsys):
    assert main(["match", "--seconds", "-3", "--out", str(tmp_path)]) == 2
    assert "--seconds must be positive" in capsys.readouterr().err
    assert main(["match", "--seconds", "3", "--out", str(tmp_path), "--home", str(tmp_path / "nope.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text("[lineup]\nrobots = 7\n")
    assert main(["match", "--seconds", "3", "--out", str(tmp_path), "--home", str(bad)]) == 2
    assert "robots must be 1 to 4" in capsys.readouterr().err
    bad.write_text("[attacker]\nclose_entr = 0.5\n")
    assert main(["match", "--seconds", "3", "--out", str(tmp_path), "--home", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "unknown key 'close_entr' in [attacker]" in err and "close_enter" in err


def _fake_matches(monkeypatch) -> list:
    """`hsm-soccer match` without a simulation: the setups it would run are collected."""
    setups = []

    def fake_run_match(setup):
        setups.append(setup)
        return {
            "score": {},
            "sim_seconds": 1.0,
            "wall_seconds": 1.0,
            "real_time_factor": 1.0,
            "partial": False,
            "interrupted": None,
        }

    monkeypatch.setattr("matches.play.match.run_match", fake_run_match)
    return setups


def test_match_rerun_cameras_is_threaded_and_an_unknown_value_is_refused(tmp_path, capsys, monkeypatch):
    import pytest

    setups = _fake_matches(monkeypatch)
    quick = ["match", "--seconds", "1", "--no-report"]
    assert main([*quick, "--out", str(tmp_path / "a")]) == 0
    assert main([*quick, "--out", str(tmp_path / "b"), "--rerun-cameras", "full"]) == 0
    assert [s.rerun_cameras for s in setups] == ["low", "full"]
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_:
        main([*quick, "--out", str(tmp_path / "c"), "--rerun-cameras", "hd"])
    assert exit_.value.code == 2 and len(setups) == 2
    err = capsys.readouterr().err
    assert "argument --rerun-cameras: invalid choice: 'hd'" in err
    assert all(name in err for name in ("none", "low", "full"))


def test_match_length_flags_halves_and_conflicts(tmp_path, capsys, monkeypatch):
    setups = _fake_matches(monkeypatch)
    base = ["match", "--no-report", "--no-rerun"]
    assert main([*base, "--out", str(tmp_path / "a"), "--halves", "2"]) == 0
    assert (
        main([*base, "--out", str(tmp_path / "b"), "--halves", "2", "--half-seconds", "20", "--half-time-seconds", "2"])
        == 0
    )
    assert main([*base, "--out", str(tmp_path / "c"), "--seconds", "7"]) == 0
    two, short, one = setups
    assert two.referee_config().half_seconds == 600 and two.referee_config().halves == 2
    assert short.referee_config().half_seconds == 20 and short.referee_config().half_time_seconds == 2
    assert short.sim_seconds() > short.planned_seconds() == 2 * (5 + 1 + 20) + 2
    assert one.half_seconds is None and one.sim_seconds() == 7
    capsys.readouterr()
    for bad, says in (
        (["--halves", "2", "--seconds", "30"], "with --halves 2 give --half-seconds"),
        (["--seconds", "30", "--half-seconds", "20"], "not both"),
        (["--half-time-seconds", "3"], "needs --halves 2"),
        (["--halves", "2", "--half-seconds", "-1"], "--half-seconds must be positive"),
    ):
        assert main([*base, "--out", str(tmp_path / "bad"), *bad]) == 2
        err = capsys.readouterr().err
        assert says in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert len(setups) == 3


def test_a_drill_runs_with_the_robots_own_sensors_unless_asked_off_and_says_which(tmp_path):
    import json

    def walk(*flags):
        out = tmp_path / f"walk{len(flags)}.json"
        assert main(["drill", "walk", "--seed", "3", "--param", "duration=4", "--json", str(out), *flags]) == 0
        return json.loads(out.read_text())

    exact, noisy = walk("--sensors", "off"), walk()
    assert exact["sensors"] == "off" and noisy["sensors"] == "on"
    assert not exact["fell"] and not noisy["fell"]
    # The gait's feedback reads the noisy IMU and encoders: the same seed walks a little differently.
    assert exact["distance_m"] != noisy["distance_m"]
    assert abs(exact["distance_m"] - noisy["distance_m"]) < 0.1
