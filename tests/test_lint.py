"""The code passes the checks configured in pyproject.toml: the linter and the formatter
([tool.ruff]: one style, no unused imports or names, no Python idioms the project left behind such
as `Optional`) and the type checker ([tool.mypy])."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGES = ["robot_models", "gait", "perception", "behaviors", "matches"]


def _tool(name: str) -> str:
    """The tool installed beside this Python (the test extra pins it), else the one on PATH."""
    path = os.path.join(os.path.dirname(sys.executable), name)
    path = path if os.path.isfile(path) else shutil.which(name)
    if path is None:
        if os.environ.get("CI"):
            pytest.fail(f"{name} is not installed: pip install -e '.[test]'")
        pytest.skip(f"{name} is not installed (pip install -e '.[test]')")
    return path


def _run(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run(list(argv), cwd=ROOT, capture_output=True, text=True)


def test_ruff_check_is_clean():
    done = _run(_tool("ruff"), "check", "--no-cache", *PACKAGES, "tests")
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]


def test_the_code_is_laid_out_by_ruff_format():
    done = _run(_tool("ruff"), "format", "--check", "--no-cache", *PACKAGES, "tests")
    assert done.returncode == 0, "run `ruff format` on these:\n" + done.stdout[-4000:] + done.stderr[-2000:]


def test_mypy_finds_no_type_errors():
    done = _run(_tool("mypy"), "--cache-dir", os.devnull)  # the files and settings: pyproject's [tool.mypy]
    assert done.returncode == 0, done.stdout[-6000:] + done.stderr[-2000:]
