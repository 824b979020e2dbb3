"""The `hsm-soccer` command line: one subcommand per module in matches/commands/.

Each command module defines `register(subparsers)`, which adds its parser and sets `func`, a
callable taking the parsed arguments and returning an exit code. Adding a command is adding a
module and one name to COMMANDS.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

#: Modules under matches.commands, in the order `--help` lists them.
COMMANDS = [
    "model",
    "snapshot",
    "drill",
    "tune_kick",
    "tune_getup",
    "perception_eval",
    "hsm_graph",
    "match",
    "bench",
    "tournament",
    "report",
    "replay",
    "view",
    "ablation",
]


def _prepare_environment() -> None:
    # Headless rendering must be chosen before mujoco is first imported; EGL works on a machine
    # without a GPU (Mesa llvmpipe).
    os.environ.setdefault("MUJOCO_GL", "egl")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hsm-soccer",
        description="Simulated kid-size humanoid soccer in MuJoCo with behavioral HSMs.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"matches.commands.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    _prepare_environment()
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:  # bad input: a clear message, not a traceback
        print(f"hsm-soccer {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
