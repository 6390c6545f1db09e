"""Parser from PDDL+ S-expressions to the lifted ``Domain`` / ``Problem``.

It checks every name against its declaration and reports what it found and
what it expected at ``file:line:col``. Quirks of real benchmark files whose
intent is clear are accepted with one warning each (see ``tolerated`` notes in
the function docstrings); everything else is a ``CasplanError``.

Choices worth knowing downstream:

* ``either`` types are kept as the string ``"either a b"``.
* ``Problem.objects`` holds the problem's own objects; domain constants stay in
  ``Domain.constants``.
* ``(total-time)`` in a metric is ``Fluent("total-time")``.
"""
from __future__ import annotations

from .ast import Domain, Problem
from .domain import read_domain
from .problem import read_problem
from .reader import read_file, read_text


def parse_domain(path: str) -> Domain:
    """Read and check a PDDL+ domain file."""
    return read_domain(read_file(path, "the domain"))


def parse_domain_text(text: str, filename: str = "domain.pddl") -> Domain:
    """As ``parse_domain`` for text already in memory (``filename`` is used in messages)."""
    return read_domain(read_text(text, filename))


def parse_problem(path: str, domain: Domain) -> Problem:
    """Read a PDDL+ problem file and check it against ``domain``."""
    return read_problem(read_file(path, "the problem"), domain)


def parse_problem_text(text: str, domain: Domain, filename: str = "problem.pddl") -> Problem:
    """As ``parse_problem`` for text already in memory."""
    return read_problem(read_text(text, filename), domain)
