"""Imports go one way (the README's layout table): each layer imports only the layers below it.

robot_models/ imports none of ours; gait/ and perception/ only robot_models; behaviors/ none of
ours (and no simulator: tests/behaviors/engine/test_bhv_imports.py); matches/ anything."""

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
OURS = {"robot_models", "gait", "perception", "behaviors", "matches"}
ALLOWED = {
    "robot_models": set(),
    "gait": {"robot_models"},
    "perception": {"robot_models"},
    "behaviors": set(),
    "matches": OURS,
}


def _our_imports(path: pathlib.Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names & OURS


@pytest.mark.parametrize("layer", sorted(ALLOWED))
def test_a_layer_imports_only_the_layers_below_it(layer):
    offenders = []
    for path in (ROOT / layer).rglob("*.py"):
        wrong = _our_imports(path) - ALLOWED[layer] - {layer}
        offenders += [f"{path.relative_to(ROOT)} imports {', '.join(sorted(wrong))}" for _ in [0] if wrong]
    assert (ROOT / layer).is_dir() and offenders == []


def test_the_check_sees_an_upward_import(tmp_path):
    bad = tmp_path / "x.py"
    bad.write_text("import numpy\nfrom matches.play.match import run_match\nfrom .local import y\n")
    assert _our_imports(bad) == {"matches"}
