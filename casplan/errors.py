"""Errors and warnings about the user's input.

Every error a user can cause is a ``CasplanError`` carrying where it is and what
was expected; the command line prints it as ``file:line:col: error: ...`` and
exits with status 2, never with a traceback.
"""
from __future__ import annotations

import sys


class CasplanError(Exception):
    """Bad or unsupported input; ``location`` is ``file:line:col`` (or just a file)."""

    def __init__(self, message: str, location: str | None = None):
        super().__init__(message)
        self.message = message
        self.location = location

    def __str__(self) -> str:
        return f"{self.location}: error: {self.message}" if self.location else f"error: {self.message}"


class UnsupportedError(CasplanError):
    """Valid PDDL+ that casplan does not handle (yet). Ground expressions carry
    no positions: the encoder locates the message at the definition of the
    operator being encoded, or of ``source`` (its ASP term) where the error
    names it."""

    def __init__(self, message: str, location: str | None = None, source: str | None = None):
        super().__init__(message, location)
        self.source = source


def warn(message: str, location: str | None = None) -> None:
    """A tolerated problem in the input: said once on stderr, never fatal."""
    prefix = f"{location}: warning: " if location else "warning: "
    print(prefix + message, file=sys.stderr)
