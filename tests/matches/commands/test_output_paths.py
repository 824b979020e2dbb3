"""--out paths (matches/recording/output_dir.py): a bad one is one clear line and a non-zero exit before any
simulation starts; a finished match in --out is kept unless --overwrite."""

import json
import os
from collections import namedtuple

import pytest

from matches.cli import main

#: Each command with the function that would start its simulation (patched to record a call).
COMMANDS = {
    "match": ("matches.play.match.run_match", ["match", "--seconds", "1", "--perception", "oracle"]),
    "tournament": (
        "matches.experiments.tournament.run_tournament",
        ["tournament", "--matches", "1", "--seconds", "1", "--perception", "oracle"],
    ),
    "ablation": (
        "matches.experiments.ablation.run_ablation",
        ["ablation", "--matches", "1", "--seconds", "1", "--perception", "oracle"],
    ),
}
QUICK_MATCH = ["match", "--seconds", "1", "--seed", "1", "--perception", "oracle", "--no-rerun", "--no-report"]


@pytest.fixture
def no_simulation(monkeypatch):
    """Replaces every command's simulation with a recorder of the calls it gets: none may come."""
    calls = []
    for target, _ in COMMANDS.values():
        module, name = target.rsplit(".", 1)
        monkeypatch.setattr(f"{module}.{name}", lambda *a, **k: calls.append(a) or {})
    monkeypatch.setattr("matches.drills.run_drill", lambda *a, **k: calls.append(a) or {})
    return calls


def _one_error_line(capsys, command: str) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"hsm-soccer {command}: error: ") and "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("command", list(COMMANDS))
def test_an_out_that_is_a_file_is_one_clear_error_before_any_simulation(tmp_path, capsys, no_simulation, command):
    target = tmp_path / "taken"
    target.write_text("keep me")
    assert main(COMMANDS[command][1] + ["--out", str(target)]) == 2
    line = _one_error_line(capsys, command)
    assert "is a file, not a folder" in line and "give a new folder" in line
    assert no_simulation == [] and target.read_text() == "keep me"


@pytest.mark.parametrize("command", list(COMMANDS))
def test_an_out_under_a_file_is_one_clear_error_before_any_simulation(tmp_path, capsys, no_simulation, command):
    (tmp_path / "file").write_text("x")
    out = tmp_path / "file" / "sub" / "out"
    assert main(COMMANDS[command][1] + ["--out", str(out)]) == 2
    line = _one_error_line(capsys, command)
    assert f"cannot create --out '{out}'" in line and f"'{tmp_path / 'file'}' is a file" in line
    assert no_simulation == []


def test_drill_json_under_a_file_or_at_a_folder_is_one_clear_error(tmp_path, capsys, no_simulation):
    (tmp_path / "file").write_text("x")
    assert main(["drill", "walk", "--json", str(tmp_path / "file" / "m.json")]) == 2
    assert "is a file, not a folder" in _one_error_line(capsys, "drill")
    assert main(["drill", "walk", "--json", str(tmp_path)]) == 2
    assert "is a folder, not a file" in _one_error_line(capsys, "drill")
    assert no_simulation == []


def test_an_out_without_permission_is_one_clear_error(tmp_path, capsys, no_simulation, monkeypatch):
    import matches.recording.output_dir as output_dir

    out = tmp_path / "locked" / "out"
    real_makedirs = os.makedirs

    def makedirs(path, *args, **kwargs):  # what a folder owned by someone else answers (tests run as root)
        if str(path).startswith(str(tmp_path / "locked")):
            raise PermissionError(13, "Permission denied", str(path))
        return real_makedirs(path, *args, **kwargs)

    monkeypatch.setattr(output_dir.os, "makedirs", makedirs)
    assert main(COMMANDS["match"][1] + ["--out", str(out)]) == 2
    line = _one_error_line(capsys, "match")
    assert "no permission to write in" in line and "choose a folder you can write to" in line
    assert no_simulation == []


@pytest.mark.parametrize("command", ["match", "tournament"])
def test_an_out_on_a_full_disk_is_one_clear_error(tmp_path, capsys, no_simulation, monkeypatch, command):
    import matches.recording.output_dir as output_dir

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(output_dir.shutil, "disk_usage", lambda path: usage(10**9, 10**9 - 10**6, 10**6))
    args = COMMANDS[command][1] + ["--out", str(tmp_path / "out"), "--seconds", "1200"]
    assert main(args) == 2
    line = _one_error_line(capsys, command)
    assert "not enough space" in line and "1 MB free" in line and "free some space" in line
    assert no_simulation == []


def _finished_match(folder) -> dict[str, bytes]:
    """A folder holding a finished match's outputs; returns their bytes."""
    folder.mkdir(exist_ok=True)
    (folder / "result.json").write_text(json.dumps({"partial": False, "seed": 99, "score": {"home": 7, "away": 0}}))
    (folder / "match.mp4").write_bytes(b"old video")
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_a_finished_match_in_out_is_kept_without_overwrite(tmp_path, capsys, no_simulation):
    before = _finished_match(tmp_path)
    assert main(QUICK_MATCH + ["--out", str(tmp_path)]) == 2
    line = _one_error_line(capsys, "match")
    assert "already holds a finished match" in line and "--overwrite" in line
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert no_simulation == []


def test_overwrite_replaces_a_finished_match_and_says_so(tmp_path, capsys):
    _finished_match(tmp_path)
    assert main(QUICK_MATCH + ["--out", str(tmp_path), "--overwrite"]) == 0
    assert "replacing the finished match" in capsys.readouterr().err
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["seed"] == 1 and result["partial"] is False and result["sim_seconds"] == pytest.approx(1.0)
    assert not (tmp_path / "match.mp4").exists()  # no stale video beside the new result


def test_a_partial_match_in_out_is_replaced_with_a_note(tmp_path, capsys):
    (tmp_path / "result.json").write_text(json.dumps({"partial": True, "seed": 99}))
    assert main(QUICK_MATCH + ["--out", str(tmp_path)]) == 0
    assert "replacing the partial match" in capsys.readouterr().err
    assert json.loads((tmp_path / "result.json").read_text())["partial"] is False


def test_the_recording_estimate_of_a_full_match_fits_the_budget_by_default():
    """issue 19: a 2 x 10 min match's match.rrd <= 150 MB by default; full-rate images are more."""
    from matches.recording.output_dir import match_bytes

    def rerun_mb(**kw) -> float:
        return (match_bytes(1200, rerun=True, **kw) - match_bytes(1200)) / 1e6

    assert 80 <= rerun_mb() <= 150
    assert rerun_mb(cameras="full") > 3 * rerun_mb()
    assert rerun_mb(perception="oracle", cameras="full") == rerun_mb(cameras="none") < rerun_mb()
