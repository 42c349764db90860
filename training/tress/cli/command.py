"""How a command is declared: a subparser that names its handler, with --json for reports."""
from __future__ import annotations

import argparse


def command(parent, name: str, run, help: str, json_flag: bool = True) -> argparse.ArgumentParser:
    """A subcommand `name` of `parent` (an add_subparsers object) that runs `run(args)`."""
    p = parent.add_parser(name, help=help, description=help)
    p.set_defaults(run=run, command=name)
    if json_flag:
        p.add_argument("--json", action="store_true", help="print one JSON object")
    return p
