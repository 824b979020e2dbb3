"""Benchmark: ticks of a 50-behavior hierarchy (target <= 0.2 ms a tick).  Prints numbers; not a test.

    python tests/benchmarks/bench_behaviors.py [--ticks 5000]

Shape: Root -> 7 decision behaviors (2 states, a hysteresis latch, 3 transitions) -> 6 leaves each
(2 states, a transition, one policy on gait / head / kick), so all 50 behaviors are active every
tick and three fusion mechanisms run.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # run from anywhere without installing

from behaviors import (
    HSM,
    Behavior,
    Condition,
    ControlState,
    Priority,
    Superposition,
    Threshold,
    Transition,
    VirtualActuator,
    VirtualSensors,
    Voting,
)

KICKS = ("left", "right", "none")


@dataclass(frozen=True)
class Sensors(VirtualSensors):
    ball_distance: float
    ball_bearing: float
    phase: int


def build() -> HSM:
    leaves_per_mid, mids = 6, 7
    odd = Condition("odd phase", lambda s, c: s.phase % 2 == 1)
    even = Condition("even phase", lambda s, c: s.phase % 2 == 0)
    policies = [
        ("gait", lambda s, c: (0.2 * math.cos(s.ball_bearing), 0.2 * math.sin(s.ball_bearing), 0.1)),
        ("head", lambda s, c: (s.ball_bearing, -0.3)),
        ("kick", lambda s, c: KICKS[s.phase % 3]),
    ]
    mid_behaviors = []
    n = 0
    for m in range(mids):
        leaves = []
        for k in range(leaves_per_mid):
            va, fn = policies[n % 3]
            n += 1
            leaves.append(
                Behavior(
                    f"Leaf{m}_{k}",
                    [
                        ControlState("Run", policies={va: fn}, transitions=[Transition("Hold", odd, min_dwell=0.05)]),
                        ControlState("Hold", policies={va: fn}, transitions=[Transition("Run", even)]),
                    ],
                    writes=(va,),
                )
            )
        close = Threshold(f"close{m}", lambda s, c: s.ball_distance, enter_below=0.5, leave_above=0.7)
        mid_behaviors.append(
            Behavior(
                f"Mid{m}",
                [
                    ControlState(
                        "Far",
                        activates=leaves,
                        transitions=[Transition("Near", close), Transition("Far", lambda s, c: False, "never")],
                    ),
                    ControlState("Near", activates=leaves, transitions=[Transition("Far", ~close, min_dwell=0.1)]),
                ],
            )
        )
    root = Behavior("Root", [ControlState("Play", activates=mid_behaviors)])
    vas = [
        VirtualActuator("gait", Superposition(dims=3, max_norm=0.3, norm_axes=(0, 1)), default=(0.0, 0.0, 0.0)),
        VirtualActuator("head", Priority(), default=(0.0, 0.0)),
        VirtualActuator("kick", Voting(options=KICKS)),
    ]
    return HSM(root, vas)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000)
    args = ap.parse_args(argv)
    hsm = build()
    snaps = [Sensors(0.6 + 0.3 * math.sin(0.01 * k), 0.3 * math.sin(0.02 * k), k // 10) for k in range(1000)]
    for k in range(500):  # warm-up
        hsm.tick(snaps[k % 1000], 0.01 * k)
    times = []
    clock = time.perf_counter
    t0, fired = 500, 0
    for k in range(args.ticks):
        s = snaps[k % 1000]
        a = clock()
        r = hsm.tick(s, 0.01 * (t0 + k))
        times.append(clock() - a)
        fired += len(r.transitions)
    assert len(r.path) == len(hsm.behaviors) == 50, (len(r.path), len(hsm.behaviors))
    ms = sorted(1e3 * t for t in times)
    print(
        f"behaviors: {len(hsm.behaviors)} (all active), VAs: {len(hsm.actuators)}, ticks: {args.ticks}, "
        f"transitions fired: {fired}"
    )
    print(
        f"ms per tick: mean {statistics.fmean(ms):.4f}  median {statistics.median(ms):.4f}  "
        f"p95 {ms[int(0.95 * len(ms))]:.4f}  max {ms[-1]:.4f}   (target <= 0.2 ms)"
    )
    print(f"python {sys.version.split()[0]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
