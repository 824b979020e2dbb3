"""Shared test set-up: headless rendering, and models built once per session."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def robot_files(tmp_path_factory):
    """robot.xml and robot_placo.xml written from the default description."""
    from robot_models import DARWIN_OP, write_robot_files

    return write_robot_files(DARWIN_OP, str(tmp_path_factory.mktemp("robot")))


@pytest.fixture(scope="session")
def world_3v3():
    from matches.arena import build_world, default_3v3

    return build_world(default_3v3())


@pytest.fixture(scope="session")
def goal_hook():
    """`goal_hook(done, half=1, playing_s=10.5)`: a match's `stop_when` hook that puts the ball over
    the +x goal line once, `playing_s` into that half's PLAYING (past the kick-off's protection: a
    goal, not a goal kick), and appends the time to `done`. For tests that need a goal."""

    def make(done: list, half: int = 1, playing_s: float = 10.5):
        def hook(runner) -> bool:
            ref, t = runner.referee, runner.data.time
            if (
                not done
                and ref.half == half
                and ref.phase.value == "PLAYING"
                and ref.view(t).seconds_remaining <= ref.config.half_seconds - playing_s
            ):
                d, q, v = runner.data, runner.ball_qpos, runner.ball_qvel
                d.qpos[q : q + 3] = (4.5 + 0.2, 0.3, 0.0725)
                d.qvel[v : v + 6] = 0
                done.append(t)
            return False

        return hook

    return make


CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-sync",
    "--disable-background-networking",
    "--disable-component-update",
]


@pytest.fixture(scope="session")
def browser():
    """Debian's Chromium driven by Playwright (never a downloaded browser). Missing: a skip, but a
    failure under CI, which installs it (.ci/run)."""
    import shutil

    executable = shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        sync_playwright = None
    missing = (
        "chromium is not installed (apt-get install chromium)"
        if executable is None
        else "playwright is not installed (pip install -e '.[test]')"
        if sync_playwright is None
        else None
    )
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"browser test under CI: {missing}")
        pytest.skip(missing)
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=executable, args=CHROMIUM_FLAGS)
        yield b
        b.close()
