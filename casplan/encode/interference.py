"""Which happenings must not share a step: VAL's mutex rule, made a little
stricter (two updates of one fluent interfere here, though they commute), so
that the effects of a step can be written as one equation per fluent.

Two happenings interfere when one adds an atom the other deletes, one changes
an atom the other reads, or one changes a fluent the other reads or changes;
and, for VAL's sake, when they change two instances of a function that the
condition of a process or event compares: after a happening that changes
several, VAL starts and fires those of one instance only (casplan/validate/
triggers.py).
Each of these is a clash on one resource (an atom or a fluent) between a
happening on its side ``a`` and another on its side ``b``: adders against
deleters, changers against readers, writers against writers and readers. The
clashes on a resource with many happenings are given as its sides, which
base.lp turns into constraints of a size linear in the sides, instead of all
pairs (a thousand tanks that refuel one generator are half a million pairs).
"""
from __future__ import annotations

from collections import defaultdict

from ..limits import checkpoint
from ..expr import atoms_of, comparisons_of, fluents_of

MAX_PAIRS = 256         # a resource with more clashing pairs is given by its sides


def resources(happenings: dict[str, tuple], watched: frozenset[str] = frozenset()) \
        -> list[tuple[frozenset[str], frozenset[str]]]:
    """The sides (a, b) of every resource on which two happenings can clash,
    each once. ``happenings`` maps a term to (condition read or None, effect,
    expressions read ...); ``watched``: the functions that conditions of
    processes and events compare (two instances of one are a resource too)."""
    adders, deleters, readers = defaultdict(set), defaultdict(set), defaultdict(set)
    writers, fluent_readers = defaultdict(set), defaultdict(set)
    for term, (cond, effect, *exprs) in happenings.items():
        checkpoint()
        if cond is not None:
            for atom, _ in atoms_of(cond):
                readers[atom].add(term)
            for c in comparisons_of(cond):
                exprs.extend((c.left, c.right))
        for atom in effect.add:
            adders[atom].add(term)
        for atom in effect.delete:
            deleters[atom].add(term)
        for a in effect.numeric:
            writers[a.fluent].add(term)
            exprs.append(a.value)
        for e in exprs:
            for f in fluents_of(e):
                fluent_readers[f].add(term)
    sides = []
    for atom in set(adders) | set(deleters):
        sides.append((adders[atom], deleters[atom]))
        sides.append((adders[atom] | deleters[atom], readers[atom]))
    for f, ws in writers.items():
        sides.append((ws, ws | fluent_readers[f]))
    instances = defaultdict(list)
    for f, ws in writers.items():
        if f.name in watched:
            instances[f.name].append(ws)
    for written in instances.values():
        sides.extend((first, second) for i, first in enumerate(written)
                     for second in written[i + 1:])
    found = {(frozenset(a), frozenset(b)) for a, b in sides if a and b and len(a | b) > 1}
    return sorted(found, key=lambda ab: (sorted(ab[0]), sorted(ab[1])))


def interference_facts(happenings: dict[str, tuple],
                       watched: frozenset[str] = frozenset()) -> list[str]:
    """``mutex(H1,H2)`` for each pair of happenings that clash on a resource of
    ``resources`` with few pairs (a binary constraint propagates best), then
    ``side(R,H,a)``, ``side(R,H,b)`` and ``both(R,H)`` (H on both sides) for the
    resources with more, numbered R = 0, 1, ..."""
    pairs: set[tuple[str, str]] = set()
    sides = []
    for a, b in resources(happenings, watched):
        if len(a) * len(b) > MAX_PAIRS:
            sides.append((a, b))
        else:
            pairs.update((min(x, y), max(x, y)) for x in a for y in b if x != y)
    out = [f"mutex({x},{y})." for x, y in sorted(pairs)]
    for r, (a, b) in enumerate(sides):
        out.extend(f"both({r},{h})." for h in sorted(a & b))
        out.extend(f"side({r},{h},a)." for h in sorted(a - b))
        out.extend(f"side({r},{h},b)." for h in sorted(b - a))
    return out
