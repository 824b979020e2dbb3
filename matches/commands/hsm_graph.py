"""`hsm-soccer hsm-graph [--format dot|mermaid|text] [--team FILE]`: print a team's whole hierarchy."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("hsm-graph", help="print the team's behavior hierarchy (text, dot or mermaid)")
    p.add_argument("--format", choices=("text", "dot", "mermaid"), default="text")
    p.add_argument("--team", default=None, help="team TOML file (default: the default team)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from behaviors.soccer import build_soccer_robot
    from behaviors.soccer.graph import render_hierarchy

    robot = build_soccer_robot(args.team)
    print(render_hierarchy(robot.hsm, args.format), end="")
    return 0
