"""The ``casplan`` command line: one sub-command per module in ``casplan.commands``.

Bad input is reported as ``file:line:col: error: ...`` with exit status 2 and no
traceback; each sub-command decides its other exit statuses.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from .errors import CasplanError

COMMANDS = ("check", "validate", "plan", "encode", "bench")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="casplan", description="PDDL+ planning via Constraint Answer Set Programming")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"casplan.commands.{name}")
        command = sub.add_parser(name, help=module.HELP, description=module.__doc__)
        module.configure(command)
        command.set_defaults(run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except CasplanError as error:
        print(error, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("casplan: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
