"""Subcommands of the `hsm-soccer` CLI, one module each (see matches/cli.py)."""
