"""Which processes and events VAL surely starts or fires at a happening.

After a happening VAL does not look at every process and event: it takes the
fluents and literals the happening changed and, conjunct by conjunct of each
precondition, the instances that a change could have made true
(``getParametersDiscrete`` in VAL's Events.cpp). For a comparison it keeps
only the instances offered by the last changed fluent of a matching function,
in the order of a set of pointers: when one happening changes several
instances of a function, such as the tokens of three traffic signals switched
at once, VAL starts the processes of only one of them, and which one is not
known. A process or event that PDDL+ starts or fires there is sure in VAL
if a conjunct offers it whatever that order: a literal it reads that the
happening made true (or false, under ``not``), or a comparison whose function
the happening changed at one instance only, read by it. casplan rejects a plan
that depends on one that VAL may or may not consider.
"""
from __future__ import annotations

from ..record import record
from ..expr import And, Atom, Compare, Condition, Fluent, Not, Or, fluents_of


@record(frozen=True)
class Changes:
    """What one happening (or one round of events) changed."""
    fluents: frozenset[Fluent] = frozenset()
    atoms: frozenset[Atom] = frozenset()     # added or deleted


def offered(cond: Condition, changes: Changes, atoms) -> str:
    """How VAL considers a process or event with precondition ``cond`` (true in
    the state with ``atoms``) after ``changes``: 'sure', 'maybe' (a comparison
    reads one of several changed instances of a function: it depends on which
    VAL takes last), or 'no' (nothing it reads changed: VAL does not start or
    fire it there)."""
    if isinstance(cond, Atom):
        return "sure" if cond in changes.atoms and cond in atoms else "no"
    if isinstance(cond, Not) and isinstance(cond.arg, Atom):
        return "sure" if cond.arg in changes.atoms and cond.arg not in atoms else "no"
    if isinstance(cond, Not) and isinstance(cond.arg, Compare):
        return offered(cond.arg, changes, atoms)
    if isinstance(cond, Compare):
        read = fluents_of(cond.left) | fluents_of(cond.right)
        names = {f.name for f in read}
        matching = {f for f in changes.fluents if f.name in names}
        if not matching & read:
            return "no"
        return "sure" if matching <= read else "maybe"
    if isinstance(cond, (And, Or)):
        found = {offered(c, changes, atoms) for c in cond.args}
        return "sure" if "sure" in found else "maybe" if "maybe" in found else "no"
    return "no"
