"""Perception benchmark: prints the detector scores and timings (no assertions on time).

MUJOCO_GL=egl .venv/bin/python tests/benchmarks/bench_perception.py [FRAMES] [SEED]
"""

import json
import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")

from matches.experiments.perception_eval import evaluate, localization_check  # noqa: E402


def main() -> None:
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 300
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    results = evaluate(frames, seed)
    results["localization"] = localization_check(60.0, seed)
    print(json.dumps(results, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
