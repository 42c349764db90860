"""The `tress` command line: one module per command group, each group's options beside its
handlers (files, dataset, learn, package, generate, bench). Every report command takes --json
(one JSON object on stdout)."""
from __future__ import annotations

import argparse
import json
import sys

from tress import formats
from tress.cli import bench, dataset, files, generate, learn, package
from tress.core.hairstyle import HairstyleError

DESCRIPTION = "The `tress` command line. Every report command takes --json (one JSON object on stdout)."
GROUPS = (files, dataset, learn, package, generate, bench)  # in the order `tress --help` lists them


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help()
        return 2
    try:
        report = args.run(args)
    except (formats.FormatError, HairstyleError, ValueError, OSError, RuntimeError) as error:
        print(f"tress {args.command}: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # Every long job writes whole files only (temp file, then rename): rerunning resumes.
        print(f"tress {args.command}: interrupted; finished outputs are kept, rerun to resume",
              file=sys.stderr)
        return 130
    if report is not None:
        data, text = report
        print(json.dumps(data, indent=2) if getattr(args, "json", False) else text)
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tress", description=DESCRIPTION)
    sub = parser.add_subparsers(dest="command")
    for group in GROUPS:
        group.add_commands(sub)
    return parser
