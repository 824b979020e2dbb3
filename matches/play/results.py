"""Writing results so that an interrupted run always leaves a valid file."""

from __future__ import annotations

import json
import math
import os
import tempfile
from typing import Any


def _clean(value: Any) -> Any:
    """JSON-safe: non-finite floats become None (JSON has no NaN), tuples become lists."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if hasattr(value, "item") and callable(value.item):  # numpy scalars
        return _clean(value.item())
    return value


#: Keys of result.json that measure the machine that ran the match, not the match: they differ between
#: two runs of the same seed. Everything else in a result is a function of the seed and the config.
MACHINE_KEYS = frozenset({"wall_seconds", "real_time_factor", "behavior_cpu_ms_per_tick"})


def without_machine_figures(value: Any) -> Any:
    """`value` with every MACHINE_KEYS entry removed at any depth: what two same-seed runs share."""
    if isinstance(value, dict):
        return {k: without_machine_figures(v) for k, v in value.items() if k not in MACHINE_KEYS}
    if isinstance(value, list):
        return [without_machine_figures(v) for v in value]
    return value


def write_json_atomic(path: str, payload: dict, sort_keys: bool = False) -> None:
    """Writes to a temporary file in the same folder, then renames it over `path`."""
    write_text_atomic(path, json.dumps(_clean(payload), indent=2, sort_keys=sort_keys) + "\n")


def write_text_atomic(path: str, text: str) -> None:
    """Writes `text` (UTF-8) to a temporary file in the same folder, then renames it over `path`."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.splitext(path)[1])
    try:
        os.chmod(tmp, 0o644)  # mkstemp makes it private; results are for everyone to read
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
