"""Interchangeable objects, for breaking symmetries between answer sets.

Two objects are interchangeable when swapping them maps the whole ground task
onto itself. To decide that, the task is first written as a multiset of
canonical items, one per object, fact, value, operator, invariant, timed
literal, the goal and the metric (every field of the Task but its file names,
positions and lazy grounder): nested tuples and frozensets in which
conjunctions and disjunctions are sets of their conjuncts (in any order and
nesting), sums and products multisets of terms, effects sets of added and
deleted facts and multisets of numeric changes, and every object an ``_Obj``. A swap acts on that form alone and in the same way
everywhere, so no part of the task can escape the comparison; where the form
meets a record it does not know, or a name that may hide an object in a field
it cannot read, it finds no symmetry at all rather than guess.

Swappability is an equivalence (if (a b) and (a c) map the task onto itself,
so does (b c) = (a b)(a c)(a b)), and the swaps within one class generate
every permutation of it. So any plan can be renamed so that the objects of a
class are first used in their natural order, and the encoding may require it
(``precedes`` in base.lp) without losing plans.
"""
from __future__ import annotations

import re
from collections import Counter, defaultdict
from fractions import Fraction

from ..record import fields, is_record, record
from ..expr import And, Atom, Compare, Fluent, Not, Num, Op, Or
from ..task.model import Action, DurativeAction, Effect, Event, Invariant, Process, Task

# Task fields that say nothing about what a plan can do
_NOT_THE_TASK = frozenset({"domain_name", "problem_name", "domain_file", "problem_file",
                           "instantiate", "positions"})
_OPERATORS = (Action, DurativeAction, Process, Event)
_OPERATOR_FIELDS = frozenset({"actions", "durative_actions", "processes", "events"})
# record fields, by class, that hold a name which is never an object's
_NAMES = {"Fluent": ("name",), "Atom": ("name",), "Op": ("op",), "Compare": ("op",),
          "Assignment": ("op",), "DurationConstraint": ("op",), "Metric": ("direction",)}


# the fields of the records read one by one below (the others are read field by field)
_READ = {Atom: ("name", "args"), Fluent: ("name", "args"), Num: ("value",), And: ("args",),
         Or: ("args",), Not: ("arg",), Compare: ("op", "left", "right"), Op: ("op", "args"),
         Effect: ("add", "delete", "numeric"), Invariant: ("name", "condition")}


class _Unreadable(Exception):
    """The task holds something the canonical form cannot vouch for."""


@record(frozen=True, slots=True)
class _Obj:
    """An object in a canonical form: the only thing a swap changes."""
    name: str


_ANY = _Obj("")


def interchangeable(task: Task) -> list[tuple[str, ...]]:
    """The classes of at least two interchangeable objects, each in natural order."""
    items: Counter = Counter()
    by_object: dict[str, list] = defaultdict(list)
    try:
        for item, mentioned in _Canon(task).items():
            if not items[item]:
                for o in mentioned:
                    by_object[o].append(item)
            items[item] += 1
    except _Unreadable:
        return []
    # a swap maps the items of one object onto those of the other, so both
    # have as many items of each kind: a cheap first test
    kinds = {i: i[:1] + i[1][:2] if i[0] in _OPERATOR_FIELDS else hash(_shape(i)) for i in items}
    candidates: dict[frozenset, list[str]] = defaultdict(list)
    for o in sorted(task.objects, key=_natural):
        candidates[_multiset(kinds[i] for i in by_object[o])].append(o)
    classes = []
    for members in candidates.values():
        found: list[list[str]] = []
        for o in members:
            for c in found:
                if _swaps(items, by_object, c[0], o):
                    c.append(o)
                    break
            else:
                found.append([o])
        classes.extend(tuple(c) for c in found if len(c) > 1)
    return sorted(classes, key=lambda c: _natural(c[0]))


def _swaps(items: Counter, by_object: dict, a: str, b: str) -> bool:
    """Whether swapping ``a`` and ``b`` maps the items onto themselves. Only
    items that mention one of them change, into items that mention one of
    them, so it suffices that each of those maps to one as frequent."""
    swap = {_Obj(a): _Obj(b), _Obj(b): _Obj(a)}
    touched = set(by_object[a]) | set(by_object[b])
    return all(items.get(_renamed(i, swap)) == items[i] for i in touched)


def _renamed(x, swap: dict):
    if isinstance(x, _Obj):
        return swap.get(x, x)
    if isinstance(x, tuple):
        return tuple(_renamed(v, swap) for v in x)
    if isinstance(x, frozenset):
        return frozenset(_renamed(v, swap) for v in x)
    return x


def _shape(x):
    """``x`` with every object the same."""
    if isinstance(x, _Obj):
        return _ANY
    if isinstance(x, tuple):
        return tuple(map(_shape, x))
    if isinstance(x, frozenset):
        return _multiset(map(_shape, x))
    return x


def _multiset(xs) -> frozenset:
    """The elements with their multiplicities (a frozenset of (element, count))."""
    counts: dict = {}
    for x in xs:
        counts[x] = counts.get(x, 0) + 1
    return frozenset(counts.items())


def _natural(name: str) -> list:
    return [(0, int(p)) if p.isdigit() else (1, p) for p in re.split(r"(\d+)", name)]


class _Canon:
    """The canonical items of a task, each with the objects it mentions
    (memoised over shared subtrees)."""

    def __init__(self, task: Task):
        self.task = task
        self.memo: dict[int, tuple] = {}
        self.mentioned: set[str] = set()     # by what is being written

    def items(self):
        task = self.task
        for name in fields(task):
            if name in _NOT_THE_TASK:
                continue
            value = getattr(task, name)
            if name == "objects":
                yield from (((name, _Obj(o), kind), {o}) for o, kind in value.items())
                continue
            if isinstance(value, dict):
                parts = [(k, v) for k, v in value.items()]
            elif isinstance(value, (tuple, frozenset)):
                parts = [(v,) for v in value]
            else:
                parts = [(value,)]
            for part in parts:
                self.mentioned = set()
                yield (name, *map(self, part)), self.mentioned

    def __call__(self, x):
        if isinstance(x, (int, float, type(None))):
            return x
        if isinstance(x, Fraction):
            return x.numerator, x.denominator
        if isinstance(x, str):
            return self.word(x)
        if isinstance(x, tuple):
            return tuple(map(self, x))
        if isinstance(x, frozenset):
            return frozenset(map(self, x))
        if not is_record(x):
            raise _Unreadable(type(x).__name__)
        known = self.memo.get(id(x))
        if known is None or known[0] is not x:
            outer, self.mentioned = self.mentioned, set()
            known = self.memo[id(x)] = (x, self.record(x), self.mentioned)
            self.mentioned = outer
        self.mentioned |= known[2]
        return known[1]

    def objects(self, names) -> tuple:
        self.mentioned.update(names)
        return tuple(map(_Obj, names))

    def word(self, text: str) -> str:
        """A string outside the fields this form reads: kept if it names no object."""
        if any(w in self.task.objects for w in re.findall(r"[^\s()]+", text)):
            raise _Unreadable(text)
        return text

    def record(self, x):
        if _READ.get(type(x), fields(x)) != fields(x):     # a field added since
            raise _Unreadable(type(x).__name__)
        if isinstance(x, (Atom, Fluent)):
            return type(x).__name__, x.name, self.objects(x.args)
        if isinstance(x, Num):
            return self(x.value)
        if isinstance(x, (And, Or)):
            return self.junction(x)
        if isinstance(x, Not):
            return "not", self(x.arg)
        if isinstance(x, Compare):
            left, op, right = (x.right, {">": "<", ">=": "<="}[x.op], x.left) \
                if x.op in (">", ">=") else (x.left, x.op, x.right)
            return "compare", op, self(left), self(right)
        if isinstance(x, Op) and x.op in ("+", "*"):
            return x.op, _multiset(map(self, _flat(x, lambda t: isinstance(t, Op) and t.op == x.op)))
        if isinstance(x, Effect):      # two equal numeric changes make twice the change
            return "effect", frozenset(map(self, x.add)), frozenset(map(self, x.delete)), \
                _multiset(map(self, x.numeric))
        if isinstance(x, _OPERATORS):
            if x.name.split() != [x.schema, *x.args]:
                raise _Unreadable(x.name)
            return (type(x).__name__, x.schema, self.objects(x.args),
                    *(self.unordered(f, getattr(x, f)) for f in fields(x)
                      if f not in ("name", "schema", "args")))
        if isinstance(x, Invariant):
            constraint, *args = x.name.split()
            return "invariant", constraint, self.objects(args), self(x.condition)
        names = _NAMES.get(type(x).__name__, ())
        return (type(x).__name__, *(getattr(x, f) if f in names else self(getattr(x, f))
                                    for f in fields(x)))

    def unordered(self, name: str, value):
        """An operator's field; its duration constraints as a set, its rates as
        a multiset (several on one fluent add up)."""
        if name == "duration":
            return frozenset(map(self, value))
        if name == "rates":
            return _multiset(map(self, value))
        return self(value)

    def junction(self, x):
        """A conjunction (disjunction) as the set of its conjuncts (disjuncts),
        nested ones included; one of them stands for itself."""
        parts = frozenset(map(self, _flat(x, lambda t: type(t) is type(x))))
        if len(parts) == 1:
            return next(iter(parts))
        return type(x).__name__, parts


def _flat(x, inner) -> list:
    """The arguments of ``x``, those of nested ``inner`` nodes spliced in."""
    out = []
    for a in x.args:
        out.extend(_flat(a, inner) if inner(a) else [a])
    return out
