"""Interference between things applied at the same happening, by VAL's rule
(``Ownership``): every member first claims what its precondition reads; then
each effect claims what it writes.

- an atom may be added by several members, or deleted by several, but not
  added (deleted) by one member while another reads or deletes (adds) it;
- a fluent may be increased/decreased by several members (the updates
  commute), but a member may not write a fluent another one reads or writes
  otherwise, nor read one another member writes;
- one member may not both assign and update the same fluent, nor assign it twice.
"""
from __future__ import annotations

from typing import Sequence

from ..record import record
from ..expr import Condition, atoms_of, comparisons_of, fluents_of
from ..task.model import Effect

SHARED = -1                     # owner of a resource read by several members
READ, ADD, DELETE, UPDATE, ASSIGN = "read", "add", "delete", "update", "assign"


@record(frozen=True)
class Member:
    """Something applied at a happening: a snap action or an event."""
    name: str
    reads: Condition
    effect: Effect


@record(frozen=True)
class Conflict:
    first: str
    second: str | None          # None: the member conflicts with itself
    resource: str
    how: str

    def describe(self) -> str:
        if self.second is None:
            return f"{self.first} {self.how} {self.resource}"
        return f"{self.first} {self.how} {self.resource}, which {self.second} also uses"


SEVERAL = "other members of the happening"


def find_conflict(members: Sequence[Member]) -> Conflict | None:
    """The first interference among ``members``, or None."""
    atoms: dict = {}             # atom -> (owner index, use)
    fluents: dict = {}           # fluent -> (owner index, use)
    names = [m.name for m in members]

    def other(owner: int) -> str:
        return SEVERAL if owner == SHARED else names[owner]

    def read_fluent(i: int, f) -> Conflict | None:
        owner, use = fluents.get(f, (i, READ))
        if owner == i:
            fluents.setdefault(f, (i, READ))
            return None
        if use == READ:
            fluents[f] = (SHARED, READ)
            return None
        return Conflict(names[i], other(owner), str(f), "reads")

    for i, m in enumerate(members):
        for atom, _ in atoms_of(m.reads):
            owner = atoms.get(atom, (i, READ))[0]
            atoms[atom] = (i if owner == i else SHARED, READ)
        for c in comparisons_of(m.reads):
            for f in fluents_of(c.left) | fluents_of(c.right):
                read_fluent(i, f)

    for i, m in enumerate(members):
        for atom, use in [(a, ADD) for a in m.effect.add] + [(a, DELETE) for a in m.effect.delete]:
            owner, old = atoms.get(atom, (i, None))
            if owner != i and old != use:
                return Conflict(names[i], other(owner), str(atom),
                                "adds" if use == ADD else "deletes")
            if owner != i:
                atoms[atom] = (SHARED, use)
            elif old in (None, READ):
                atoms[atom] = (i, use if old is None else READ + "+" + use)
            elif old not in (ADD, DELETE):      # it reads the atom, then writes it twice
                return Conflict(names[i], None, str(atom), "both adds and deletes")
        for assignment in m.effect.numeric:
            for f in fluents_of(assignment.value):
                conflict = read_fluent(i, f)
                if conflict:
                    return conflict
            additive = assignment.op in ("increase", "decrease")
            use = UPDATE if additive else ASSIGN
            f = assignment.fluent
            owner, old = fluents.get(f, (i, READ))
            if owner != i:
                if old == UPDATE and additive:
                    fluents[f] = (SHARED, UPDATE)
                    continue
                return Conflict(names[i], other(owner), str(f), "changes")
            if old == READ:
                fluents[f] = (i, use)
            elif old == UPDATE and not additive:
                return Conflict(names[i], None, str(f), "both assigns and updates")
            elif old == ASSIGN:
                return Conflict(names[i], None, str(f), "assigns twice")
    return None
