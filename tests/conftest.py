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
