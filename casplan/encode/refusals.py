"""Every construct of a task that the encoding refuses, not only the first.

``encode`` stops at the first refusal. To list them all (``casplan check``),
the task is encoded again without the operators of each refused schema (or
the invariant, or the goal, that the refusal is located at) until it encodes:
one encoding per refused construct, not per ground operator.
"""
from __future__ import annotations

from ..errors import UnsupportedError
from ..expr import TRUE
from ..record import replace
from ..task.model import Task
from .facts import Options, encode

MAX_REFUSALS = 50


def refusals(task: Task, options: Options = Options()) -> list[UnsupportedError]:
    """The refusals of ``task``'s encoding, each located, in the order met."""
    found: list[UnsupportedError] = []
    while len(found) < MAX_REFUSALS:
        try:
            encode(task, options)
            return found
        except UnsupportedError as error:
            found.append(error)
            task = _without(task, error.location)
            if task is None:
                return found
    return found


def _without(task: Task, location: str | None) -> Task | None:
    """``task`` without what is defined at ``location``; None when nothing is."""
    def kept(items, schema):
        return tuple(x for x in items if task.positions.get(schema(x)) != location)

    changes = {name: kept(getattr(task, name), lambda op: op.schema)
               for name in ("actions", "durative_actions", "processes", "events")}
    changes["invariants"] = kept(task.invariants, lambda inv: inv.name.split()[0])
    if location == task.problem_file:
        changes["goal"] = TRUE
    if all(len(changes[k]) == len(getattr(task, k)) for k in changes if k != "goal") \
            and "goal" not in changes:
        return None
    return replace(task, **changes)
