"""base.lp cut down to the statements that can apply to one task.

clingo instantiates every statement of a program part at each ground call,
whether or not its body can ever hold, and a theory atom statement costs more
than a plain one. A task without timed literals, events, numeric effects or
non-linear flows has no facts for the statements about them: leaving those
out saves their cost at every step, and changes nothing the program derives
(tests/test_encode_specialise.py grounds both and compares). `casplan plan
--stats` says how many are left out, and `casplan encode` prints what is kept.

A statement is left out when a positive literal of its body (not one inside a
conditional literal or an aggregate) uses a predicate name that no fact of the
task defines and no statement can derive. Names are compared without
arities, so a name that occurs at all keeps the statements that use it.
"""
from __future__ import annotations

import re

_COMMENT = re.compile(r"%.*")
# a statement ends with a period followed by white space (never so in an
# interval, 1..5); #heuristic statements carry [weight,modifier] after it
_END = re.compile(r"\.(?:\s*\[[^\]]*\])?(?=\s|$)")
_ARGUMENTS = re.compile(r"\([^()]*\)")
_BRACES = re.compile(r"\{[^{}]*\}")
_PART = re.compile(r"^#program\s+(\w+)(?:\(([\w,\s]*)\))?\.\s*$", re.M)
_FACT_NAME = re.compile(r"(?:^|(?<=\.)\s)\s*([a-z_]\w*)", re.M)


def defined_names(facts: str) -> set[str]:
    """The predicate names of the facts (and rule heads) in ``facts``."""
    return set(_FACT_NAME.findall(_COMMENT.sub("", facts)))


def parts(text: str) -> list[tuple[str, tuple[str, ...], str]]:
    """``(name, parameters, body)`` of each ``#program`` part of ``text``."""
    found = list(_PART.finditer(text))
    out = []
    for match, following in zip(found, found[1:] + [None]):
        end = following.start() if following else len(text)
        params = tuple(p.strip() for p in (match.group(2) or "").split(",") if p.strip())
        out.append((match.group(1), params, text[match.end():end]))
    return out


def specialised(program: str, present: set[str]) -> tuple[str, int]:
    """``program`` (base.lp) without the statements that cannot apply where the
    predicates ``present`` are the only ones given by facts; and how many were
    left out. ``#program`` lines stay, so that every part can still be grounded."""
    statements = _statements(program)
    analysed = [_analyse(flat) for flat in _flattened(statements)]
    # the names that may have atoms: those of facts, then the heads of the
    # statements whose bodies need only such names, until nothing is added
    defined = set(present)
    growing = True
    while growing:
        size = len(defined)
        for heads, needs in analysed:
            if needs <= defined:
                defined.update(heads)
        growing = len(defined) > size
    kept = [needs <= defined for _, needs in analysed]
    text = "\n".join(s for s, keep in zip(statements, kept) if keep) + "\n"
    return text, kept.count(False)


def _statements(program: str) -> list[str]:
    code = _COMMENT.sub("", program)
    out, start = [], 0
    for match in _END.finditer(code):
        statement = code[start:match.end()].strip()
        if statement:
            out.append(statement)
        start = match.end()
    return out


def _flattened(statements: list[str]) -> list[str]:
    """The statements with their argument lists taken out, all at once (no
    argument list spans two statements)."""
    flat = "\0".join(statements)
    while "(" in flat:
        flat = _ARGUMENTS.sub("", flat)
    return flat.split("\0")


def _analyse(flat: str) -> tuple[set[str], set[str]]:
    """The names a statement (without argument lists) defines, its head atoms
    or an external, and the names its body needs: positive literals outside
    conditions and aggregates."""
    if flat[0] == "#":
        if flat.startswith("#external"):
            return {flat[9:].strip(" .")}, set()
        if flat.startswith("#heuristic"):
            return set(), _needs(flat[10:].partition(":")[2].split(".")[0])
        return set(), set()
    head, _, body = flat.rstrip(".").partition(":-")
    return _heads(head.strip()), _needs(body) if body else set()


def _heads(head: str) -> set[str]:
    if not head or head[0] == "&":
        return set()
    if "{" in head:
        inner = head[head.index("{") + 1:head.rindex("}")]
        return {e.split(":")[0].strip() for e in inner.split(";")} - {""}
    return {head}


def _needs(body: str) -> set[str]:
    needs = set()
    if "{" in body:
        body = _BRACES.sub(" ", body)
    for segment in body.split(";"):
        for element in segment.split(","):
            if ":" in element:        # a conditional literal: its condition follows
                break
            element = element.strip()
            if element.isidentifier() and element[0].islower():
                needs.add(element)
    return needs
