"""Events that no valid plan lets fire.

At an instant, events fire in cascade until none is enabled, and an event that
would fire a second time at one instant makes the plan invalid (VAL's rule, as
in casplan/validate/simulate.py). Right after event E fires, the atoms it adds
or deletes and the fluents it assigns constants have known values (another
event of the same round writing them would interfere with E, which is invalid
too). When the condition of an event E2 reads only such values and holds on
them, within the validator's slack, E2 fires next; a cycle of such events ends
with one of them firing twice. Forbidding these events (such as a pair that
wraps an angle from 0 to 360 and back again, each enabled at the other's value
within the slack) spares the search the cascades that cannot end.
"""
from __future__ import annotations

from fractions import Fraction

from ..expr import (And, Atom, Compare, Condition, Fluent, Not, Or, atoms_of,
                         compare_values, evaluate, fluents_of, linear_form)
from ..task.model import Effect, Event, Task


def refiring(task: Task, slack: Fraction) -> list[Event]:
    """The events on a cycle of events that each certainly enable the next."""
    events = task.events
    readers: dict[object, set[int]] = {}
    for i, e in enumerate(events):
        for x in {a for a, _ in atoms_of(e.precondition)} | _fluents_read(e.precondition):
            readers.setdefault(x, set()).add(i)
    successors = []
    for e in events:
        atoms, values = _after(e.effect)
        touched = set().union(*(readers.get(x, ()) for x in (*atoms, *values)))
        successors.append([j for j in touched
                           if _truth(events[j].precondition, atoms, values, float(slack)) is True])
    return [e for i, e in enumerate(events) if _reaches(successors, i)]


def _after(effect: Effect) -> tuple[dict[Atom, bool], dict[Fluent, float]]:
    """The atoms and fluents whose values an effect determines."""
    atoms = {a: False for a in effect.delete} | {a: True for a in effect.add}
    values = {}
    for a in effect.numeric:
        form = linear_form(a.value) if a.op == "assign" else None
        if form is not None and not form[0]:
            values[a.fluent] = float(form[1])
    return atoms, values


def _fluents_read(cond: Condition) -> set[Fluent]:
    if isinstance(cond, Compare):
        return fluents_of(cond.left) | fluents_of(cond.right)
    if isinstance(cond, (And, Or)):
        return set().union(*map(_fluents_read, cond.args))
    if isinstance(cond, Not):
        return _fluents_read(cond.arg)
    return set()


def _truth(cond: Condition, atoms: dict[Atom, bool], values: dict[Fluent, float],
           slack: float) -> bool | None:
    """The truth of ``cond`` on the known values (None: it reads an unknown one)."""
    if isinstance(cond, Atom):
        return atoms.get(cond)
    if isinstance(cond, Not):
        inner = _truth(cond.arg, atoms, values, slack)
        return None if inner is None else not inner
    if isinstance(cond, (And, Or)):
        parts = [_truth(c, atoms, values, slack) for c in cond.args]
        decisive = isinstance(cond, Or)        # a true disjunct, a false conjunct
        if decisive in parts:
            return decisive
        return None if None in parts else not decisive
    if isinstance(cond, Compare) and _fluents_read(cond) <= values.keys():
        return compare_values(cond.op, evaluate(cond.left, values), evaluate(cond.right, values), slack)
    return None


def _reaches(successors: list[list[int]], start: int) -> bool:
    """Whether a path of one or more edges leads from ``start`` back to it."""
    seen: set[int] = set()
    pending = list(successors[start])
    while pending:
        i = pending.pop()
        if i == start:
            return True
        if i not in seen:
            seen.add(i)
            pending.extend(successors[i])
    return False
