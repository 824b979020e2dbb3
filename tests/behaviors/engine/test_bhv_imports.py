"""behaviors/ stays pure Python: no simulator, motion or vision imports."""

import ast
import pathlib
import subprocess
import sys

PKG = pathlib.Path(__file__).resolve().parents[3] / "behaviors"
FORBIDDEN = {"mujoco", "placo", "cv2", "dm_control", "rerun"}


def test_import_behaviors_does_not_load_mujoco():
    code = "import behaviors, sys; assert not {'mujoco', 'placo', 'cv2'} & set(sys.modules), sorted(sys.modules)"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=PKG.parent)


def test_no_forbidden_imports_anywhere_in_the_package():
    offenders = []
    for path in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module or ""]
                if isinstance(node, ast.ImportFrom) and node.level == 0
                else []
            )
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert PKG.is_dir() and not offenders
