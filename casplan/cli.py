"""The ``casplan`` command line: each name in COMMANDS is a module in
``casplan.commands`` that defines HELP, ``configure(parser)`` and ``run(args) -> exit status``.

Bad input is reported as ``file:line:col: error: ...`` with exit status 2 and no
traceback; each sub-command decides its other exit statuses.
"""
from __future__ import annotations

import time

STARTED = time.perf_counter()       # the time limit counts from here (limits.began)

import argparse  # noqa: E402
import gc  # noqa: E402
import importlib  # noqa: E402
import os  # noqa: E402
import sys  # noqa: E402

from . import __version__, limits  # noqa: E402
from .errors import CasplanError  # noqa: E402
from .limits import LimitReached  # noqa: E402

COMMANDS = ("plan", "validate", "check", "encode", "plot", "bench")


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, told the terminal's width: argparse would import
    shutil (and with it bz2, lzma, fnmatch) to ask, on every run."""

    def __init__(self, prog: str) -> None:
        try:
            width = int(os.environ.get("COLUMNS", "")) or os.get_terminal_size(sys.stdout.fileno()).columns
        except (ValueError, OSError):
            width = 80
        super().__init__(prog, width=max(width - 2, 11))


class _CommandParser(argparse.ArgumentParser):
    """A sub-command's parser, which takes positional arguments after options as
    well (``plan DOMAIN PROBLEM -q PLANFILE``, as the IPC calls a planner)."""
    _mixing = False

    def parse_known_args(self, args=None, namespace=None):
        if self._mixing:
            return super().parse_known_args(args, namespace)
        self._mixing = True
        try:
            return self.parse_known_intermixed_args(args, namespace)
        finally:
            self._mixing = False


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser for all sub-commands, or for ``only`` one of them: every plan is
    a fresh process, so the modules of the other commands are not even imported."""
    parser = argparse.ArgumentParser(
        prog="casplan", description="PDDL+ planning via Constraint Answer Set Programming",
        formatter_class=_HelpFormatter)
    parser.add_argument("--version", action="version", version=f"casplan {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND",
                                parser_class=_CommandParser)
    for name in (only,) if only else COMMANDS:
        module = importlib.import_module(f"casplan.commands.{name}")
        command = sub.add_parser(name, help=module.HELP, description=module.__doc__,
                                 formatter_class=_HelpFormatter)
        module.configure(command)
        command.set_defaults(run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    only = argv[0] if argv and argv[0] in COMMANDS else None
    args = build_parser(only).parse_args(argv)
    try:
        return args.run(args)
    except CasplanError as error:
        print(error, file=sys.stderr)
        return 2
    except LimitReached as reached:
        print(f"casplan: {reached}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("casplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of stdout has gone (``casplan check ... | head -1``): what
        # is still buffered goes nowhere, and Python says nothing at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    finally:
        limits.start()          # a command's limits end with it (main may run again)


def entry() -> None:
    """The ``casplan`` command: ``main`` in a process of its own, which it may
    set up for speed, as no one else runs in it (see ``_own_process``). Ctrl-C
    ends the process at once, whatever it is doing (``limits.watch``); ``bench``
    keeps Python's KeyboardInterrupt instead: it must stop its runs first."""
    if sys.argv[1:2] != ["bench"]:
        limits.began = STARTED
        limits.watch()
    _own_process()
    status = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, ValueError):     # the reader has gone
            status = status or 1
    # no interpreter teardown (freeing clingo's grounder and solver and every
    # module: 10 % of a small plan's time); files are closed, streams flushed
    os._exit(status)


def _own_process() -> None:
    """What only the ``casplan`` process itself does, never an importer of this module."""
    # casplan's data are trees: the cyclic collector, every 700 allocations by
    # default, costs 2 % of a small plan; a hundred times less often
    gc.set_threshold(70_000, 10, 10)
    # argparse's gettext looks for catalogues on disk at each of its ~30 calls
    # (1 % of a run); casplan's messages, and so argparse's, are English only
    argparse._ = lambda message: message
    argparse.ngettext = lambda singular, plural, n: singular if n == 1 else plural
