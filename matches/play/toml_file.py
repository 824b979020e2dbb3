"""Reading the project's TOML files (team files, robot configs): one clear error for a missing or
malformed file, never a parser traceback."""

from __future__ import annotations

import os
import tomllib


def read_toml(path: str, what: str) -> dict:
    """The TOML at `path` as a dict; `what` names the file in errors ("team file")."""
    if not os.path.isfile(path):
        raise ValueError(f"{what} {path!r} does not exist")
    with open(path, "rb") as fh:
        try:
            return tomllib.load(fh)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"{path}: not valid TOML: {exc}") from None
