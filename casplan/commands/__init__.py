"""What the sub-commands share: argument types that refuse meaningless numbers
while argparse reads them (a usage message and exit status 2, before any file
is read), the check of an output path before the work whose result it keeps,
and the count of the cores a run may use.

Each command imports the stages it runs inside its ``run``, not at the top of
its module: ``casplan --help`` imports every command's module."""
from __future__ import annotations

import argparse
import math
import os

from ..errors import CasplanError


def cores() -> int:
    """The cores this process may run on (its CPU affinity, which a container or
    ``taskset`` may limit below the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:          # no affinity on this platform
        return os.cpu_count() or 1


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1 (0 steps would plan nothing)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def positive_number(text: str) -> float:
    """An argparse type: a finite number above 0 (times and tolerances become
    exact rationals, which nan and inf are not)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, got '{text}'")
    return value


def check_output(path: str, inputs: tuple[str, ...]) -> None:
    """CasplanError unless ``path`` can take the result: it is not one of the
    ``inputs`` (nor a link to one), not a directory, and its directory exists.
    Checked before planning, so that neither an input nor the plan is lost."""
    if any(os.path.exists(p) and os.path.exists(path) and os.path.samefile(p, path)
           for p in inputs):
        raise CasplanError("refusing to overwrite an input file with the plan", path)
    if os.path.isdir(path):
        raise CasplanError("is a directory: expected the name of the file to write the plan to",
                           path)
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        raise CasplanError(f"cannot write the plan: no directory '{folder}'", path)
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise CasplanError("cannot write the plan: permission denied", path)
