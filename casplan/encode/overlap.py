"""Which durative actions may run as several copies at once.

PDDL+ lets a durative action start again while an earlier occurrence is still
running (two thrusts of one engine at once); each copy in progress then adds
its own rates. The encoding counts copies only where that can happen: most
durative actions exclude themselves, their start deleting a fact that it needs
and that only their own end adds back (a refuel that takes a tank's
`available`), and counting them would cost grounding time in every step for
nothing.
"""
from __future__ import annotations

from ..expr import Atom, Not, conjuncts
from ..task.model import DurativeAction, Task


def overlapping(task: Task) -> list[DurativeAction]:
    """The durative actions of ``task`` whose copies may overlap in time."""
    adders: dict[Atom, list[int]] = {}
    deleters: dict[Atom, list[int]] = {}
    for effect in task.effects():
        for atom in effect.add:
            adders.setdefault(atom, []).append(id(effect))
        for atom in effect.delete:
            deleters.setdefault(atom, []).append(id(effect))
    return [d for d in task.durative_actions if not _excludes_itself(d, adders, deleters)]


def _excludes_itself(d: DurativeAction, adders, deleters) -> bool:
    """Whether a copy of ``d`` in progress keeps another from starting: its start
    needs a literal that its start falsifies and that only its end makes true
    again (a start checks the state before the happenings of its instant, so
    not even a copy that ends then lets another start at that instant)."""
    start, end = d.start_effect, id(d.end_effect)
    for c in conjuncts(d.at_start):
        if isinstance(c, Atom) and c in start.delete and c not in start.add:
            restorers = adders.get(c, ())
        elif isinstance(c, Not) and isinstance(c.arg, Atom) and c.arg in start.add:
            restorers = deleters.get(c.arg, ())
        else:
            continue
        if all(e == end for e in restorers):
            return True
    return False
