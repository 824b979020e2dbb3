"""`hsm-soccer report DIR`: (re)writes DIR/report.html for a match, tournament or ablation folder."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help="write DIR/report.html (self-contained HTML with plots) for a match, tournament or ablation output folder",
    )
    p.add_argument("dir", metavar="DIR", help="the --out folder of `hsm-soccer match`, `tournament` or `ablation`")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from matches.report import write_report

    print(f"  {write_report(args.dir)}")
    return 0
