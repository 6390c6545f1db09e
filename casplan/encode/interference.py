"""Which happenings must not share a step: VAL's mutex rule, made a little
stricter (two updates of one fluent interfere here, though they commute), so
that the effects of a step can be written as one equation per fluent.

Two happenings interfere when one adds an atom the other deletes, one changes
an atom the other reads, or one changes a fluent the other reads or changes;
and, for VAL's sake, when they change two instances of a function that the
condition of a process or event compares: after a happening that changes
several, VAL starts and fires those of one instance only (casplan/validate/
triggers.py).
"""
from __future__ import annotations

from collections import defaultdict
from itertools import product

from ..task.expr import atoms_of, comparisons_of, fluents_of


def mutex_pairs(happenings: dict[str, tuple],
                watched: frozenset[str] = frozenset()) -> list[tuple[str, str]]:
    """Sorted pairs of interfering happening terms. ``happenings`` maps a term to
    (condition read or None, effect, expressions read ...); ``watched``: the
    functions that conditions of processes and events compare."""
    adders, deleters, readers = defaultdict(set), defaultdict(set), defaultdict(set)
    writers, fluent_readers = defaultdict(set), defaultdict(set)
    for term, (cond, effect, *exprs) in happenings.items():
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
    pairs: set[tuple[str, str]] = set()

    def clash(first, second) -> None:
        pairs.update((min(a, b), max(a, b)) for a, b in product(first, second) if a != b)

    for atom in set(adders) | set(deleters):
        clash(adders[atom], deleters[atom])
        clash(adders[atom] | deleters[atom], readers[atom])
    for f, ws in writers.items():
        clash(ws, ws | fluent_readers[f])
    instances = defaultdict(list)
    for f, ws in writers.items():
        if f.name in watched:
            instances[f.name].append(ws)
    for written in instances.values():
        for i, first in enumerate(written):
            for second in written[i + 1:]:
                clash(first, second)
    return sorted(pairs)
