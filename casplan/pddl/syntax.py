"""Checks on the S-expressions shared by every part of the parser.

Each helper raises a ``CasplanError`` at the node's ``file:line:col`` that
says what it found and what it expected; ``Warnings`` says each tolerated
quirk of a file once.
"""
from __future__ import annotations

import re
from fractions import Fraction
from typing import Iterable

from ..errors import CasplanError, UnsupportedError, warn
from ..expr import COMPARISONS, decimal
from .ast import Position
from .reader import Node, SList, Sym

NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


_NUMERIC_START = re.compile(r"[-+]?\.?\d")


UNSUPPORTED = {
    ":derived": "derived predicates are not supported",
    ":constraints": "PDDL3 trajectory constraints (:constraints) are not supported",
    "preference": "preferences are not supported",
}


_REPEATABLE = (":action", ":durative-action", ":process", ":event", ":constraint")


DURATION_VAR = "?duration"


CONNECTIVES = ("and", "or", "not", "imply", "exists", "forall") + COMPARISONS


def error(message: str, node: Node) -> CasplanError:
    return CasplanError(message, node.where)


def found(node: Node) -> str:
    text = str(node)
    return f"'{text if len(text) <= 40 else text[:37] + '...'}'"


def position(node: Node) -> Position:
    return Position(node.file, node.line, node.col)


def expect_sym(node: Node, expected: str) -> Sym:
    if not isinstance(node, Sym):
        raise error(f"expected {expected}, found {found(node)}", node)
    return node


def expect_list(node: Node, expected: str) -> SList:
    if not isinstance(node, SList):
        raise error(f"expected {expected}, found {found(node)}", node)
    return node


def head_of(node: SList) -> str | None:
    """The symbol a list starts with, or None."""
    return node[0].text if len(node) and isinstance(node[0], Sym) else None


def expect_name(node: Node, expected: str) -> str:
    """A name: a symbol that is not a keyword, variable or number (names such as
    ``03_chokepoint`` that start with a digit are accepted)."""
    sym = expect_sym(node, expected)
    if sym.text[0] in ":?" or NUMBER.fullmatch(sym.text):
        raise error(f"expected {expected}, found {found(sym)}", sym)
    return sym.text


def check_args(node: SList, what: str, count: int) -> None:
    """``node`` is ``(head arg1 ... argN)`` with exactly ``count`` arguments."""
    if len(node) - 1 != count:
        plural = "argument" if count == 1 else "arguments"
        raise error(f"'{what}' takes {count} {plural}, found {len(node) - 1}", node)


def number(sym: Sym) -> Fraction:
    """The exact value of a decimal number token such as ``0.1``, ``1e3``, ``.5``, ``-2``."""
    if not NUMBER.fullmatch(sym.text):
        raise error(f"bad number {found(sym)}: expected digits such as 12, -0.5 or 1e3", sym)
    try:
        return decimal(sym.text)
    except ValueError as problem:
        raise error(f"the number {found(sym)} is {problem}", sym) from None


def is_number(sym: Sym) -> bool:
    return bool(_NUMERIC_START.match(sym.text))


# --------------------------------------------------------------------------
# hints

def _edit_distance(a: str, b: str) -> int:
    """Insertions, deletions, substitutions and swaps of neighbours turning ``a`` into ``b``."""
    before, row = None, list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i]
        for j, cb in enumerate(b, 1):
            cost = min(row[j] + 1, current[j - 1] + 1, row[j - 1] + (ca != cb))
            if before is not None and i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cost = min(cost, before[j - 2] + 1)
            current.append(cost)
        before, row = row, current
    return row[-1]


# the edit distance takes time quadratic in the names' lengths: no hint for longer ones
_MAX_HINTED = 64


def typo_of(name: str, names: Iterable[str]) -> str | None:
    """The declared name that ``name`` is most likely a misspelling of, if any:
    one edit away (two for names of 8 characters or more)."""
    if len(name) > _MAX_HINTED:
        return None
    limit = 1 + len(name) // 8
    near = [n for n in names if abs(len(n) - len(name)) <= limit]
    best = min(near, key=lambda n: _edit_distance(name, n), default=None)
    return best if best is not None and _edit_distance(name, best) <= limit else None


def declared(names: Iterable[str]) -> str:
    names = sorted(names)
    shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
    return f"(declared: {shown})" if names else "(none declared)"


# --------------------------------------------------------------------------
# sections

def read_sections(form: SList, kind: str) -> tuple[str, list[SList]]:
    """Check ``(define (kind name) section...)``; return the name and the sections."""
    if head_of(form) != "define":
        raise error(f"expected '(define ...)', found {found(form[0] if len(form) else form)}", form)
    if len(form) < 2 or not isinstance(form[1], SList) or head_of(form[1]) != kind:
        given = form[1] if len(form) > 1 else form
        other = {"domain": "problem", "problem": "domain"}[kind]
        hint = ""
        if isinstance(given, SList) and head_of(given) == other:
            hint = (f": this is a {other} file, where the {kind} file was expected "
                    "(the domain comes first, then the problem)")
        raise error(f"expected '({kind} <name>)' after 'define', found {found(given)}{hint}",
                    given)
    header = form[1]
    check_args(header, kind, 1)
    name = expect_name(header[1], f"a {kind} name")
    sections = [expect_list(node, "a section '(:keyword ...)'") for node in form[2:]]
    for section in sections:
        if head_of(section) is None:
            raise error(f"expected a section '(:keyword ...)', found {found(section)}", section)
    return name, sections


def keyed_sections(sections: list[SList], allowed: tuple[str, ...], kind: str) -> list[tuple[str, SList]]:
    """Each section with its keyword; unknown keywords and repeated declarations are errors."""
    out = []
    seen: set[str] = set()
    for section in sections:
        key = head_of(section)
        if key in UNSUPPORTED:
            raise UnsupportedError(UNSUPPORTED[key], section.where)
        if key not in allowed:
            raise error(f"unknown {kind} section '{key}' (expected one of {', '.join(allowed)})", section[0])
        if key in seen and key not in _REPEATABLE:
            raise error(f"section '{key}' given twice", section[0])
        seen.add(key)
        out.append((key, section))
    return out


def ignore_trailing(trailing: Iterable[SList]) -> None:
    for node in trailing:
        warn(f"{found(node)} after the end of the (define ...) form is ignored", node.where)


def section_items(section: SList | None) -> tuple[Node, ...]:
    return section[1:] if section is not None else ()


class Warnings:
    """Says each kind of tolerated quirk once per file."""

    def __init__(self):
        self.said: set[str] = set()

    def once(self, kind: str, message: str, where: str) -> None:
        if kind not in self.said:
            self.said.add(kind)
            warn(message, where)
