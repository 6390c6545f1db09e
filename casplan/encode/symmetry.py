"""Interchangeable objects, for breaking symmetries between answer sets.

Two objects are interchangeable when swapping their names maps the task onto
itself: the initial state, static facts, goal, invariants, timed literals,
metric and the set of ground operators (identical tanks of the generator). If
every adjacent swap in a sequence of objects is such an automorphism, any plan
can be renamed so that the objects are first used in that order, so the
encoding may require it (see ``precedes`` in base.lp) without losing plans.
"""
from __future__ import annotations

import re
from collections import defaultdict
from functools import lru_cache

from ..record import fields, is_record, replace
from ..task.expr import Atom, Fluent
from ..task.model import Task


def interchangeable(task: Task) -> list[tuple[str, ...]]:
    """Chains of at least two interchangeable objects, each in natural order."""
    mentions = _Mentions()
    items = [*task.init_true, *task.static_true, *task.init_values.items(),
             *task.static_values.items(), task.goal, *(i.condition for i in task.invariants),
             *task.timed_literals, task.metric, *task.operators()]
    present = set(items)
    touching: dict[str, list] = defaultdict(list)
    for item in items:
        for o in mentions(item):
            touching[o].append(item)
    groups: dict[tuple, list[str]] = defaultdict(list)
    for o, kind in task.objects.items():
        groups[(kind, len(touching[o]))].append(o)
    chains = []
    for members in groups.values():
        members.sort(key=_natural)
        chain = members[:1]
        for a, b in zip(members, members[1:]):
            swap = {a: b, b: a}
            if all(_rename(item, swap) in present for item in touching[a] + touching[b]):
                chain.append(b)
                continue
            if len(chain) > 1:
                chains.append(tuple(chain))
            chain = [b]
        if len(chain) > 1:
            chains.append(tuple(chain))
    return chains


def _natural(name: str) -> list:
    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name)]


def _rename(x, swap: dict[str, str]):
    """``x`` with the objects of ``swap`` exchanged (in atoms, fluents and ground
    operator names and arguments); ``x`` itself where it mentions none of them."""
    if isinstance(x, (Atom, Fluent)):
        args = tuple(swap.get(o, o) for o in x.args)
        return x if args == x.args else type(x)(x.name, args)
    if is_record(x):
        changes = {}
        for name in fields(x):
            value = getattr(x, name)
            if name == "args" and isinstance(value, tuple) and all(isinstance(v, str) for v in value):
                renamed = tuple(swap.get(o, o) for o in value)
                if renamed != value:
                    changes[name] = renamed
            elif name == "name" and hasattr(x, "schema"):
                schema, *args = value.split()
                renamed = " ".join([schema] + [swap.get(o, o) for o in args])
                if renamed != value:
                    changes[name] = renamed
            elif name not in ("schema", "name"):
                renamed = _rename(value, swap)
                if renamed is not value:
                    changes[name] = renamed
        return replace(x, **changes) if changes else x
    if isinstance(x, tuple):
        renamed = tuple(_rename(v, swap) for v in x)
        return x if all(a is b for a, b in zip(renamed, x)) else renamed
    return x


class _Mentions:
    """The objects a task item mentions anywhere (memoised over shared subtrees)."""

    def __call__(self, item) -> frozenset[str]:
        return self._walk(item)

    @lru_cache(maxsize=None)
    def _walk(self, x) -> frozenset[str]:
        if isinstance(x, (Atom, Fluent)):
            return frozenset(x.args)
        if is_record(x):
            out = frozenset(getattr(x, "args", ())) if hasattr(x, "schema") else frozenset()
            for name in fields(x):
                if name not in ("name", "schema", "args"):
                    out |= self._walk(getattr(x, name))
            return out
        if isinstance(x, tuple):
            return frozenset().union(*(self._walk(v) for v in x))
        return frozenset()
