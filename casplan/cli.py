"""The ``casplan`` command line: each module in ``casplan.commands`` is a sub-command
(it defines HELP, ``configure(parser)`` and ``run(args) -> exit status``).

Bad input is reported as ``file:line:col: error: ...`` with exit status 2 and no
traceback; each sub-command decides its other exit statuses.
"""
from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from .errors import CasplanError

ORDER = ("plan", "validate", "check", "encode", "bench")


def command_names() -> list[str]:
    from . import commands
    found = [m.name for m in pkgutil.iter_modules(commands.__path__)]
    return sorted(found, key=lambda n: (ORDER.index(n) if n in ORDER else len(ORDER), n))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="casplan", description="PDDL+ planning via Constraint Answer Set Programming")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in command_names():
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
