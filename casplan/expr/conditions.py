"""Logical conditions: Boolean atoms, comparisons and their connectives.

The same classes serve the lifted domain (arguments may be variables such as
``?g``) and the ground task, where ``Equal`` and ``Quantified`` are gone.
"""
from __future__ import annotations

from typing import Iterable, Iterator, Union

from ..record import record
from .numeric import Expr, Op, simplify


@record(frozen=True, slots=True)
class Atom:
    """A Boolean fluent ``(predicate arg ...)``, or a static fact."""
    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name,) + self.args) + ")"


@record(frozen=True, slots=True)
class Not:
    arg: "Condition"

    def __str__(self) -> str:
        return f"(not {self.arg})"


@record(frozen=True, slots=True)
class And:
    args: tuple["Condition", ...]

    def __str__(self) -> str:
        return "(and " + " ".join(map(str, self.args)) + ")" if self.args else "(and)"


@record(frozen=True, slots=True)
class Or:
    args: tuple["Condition", ...]

    def __str__(self) -> str:
        return "(or " + " ".join(map(str, self.args)) + ")" if self.args else "(or)"


COMPARISONS = ("<", "<=", "=", ">=", ">")
NEGATED = {"<": ">=", "<=": ">", "=": "!=", ">=": "<", ">": "<=", "!=": "="}


@record(frozen=True, slots=True)
class Compare:
    """A numeric comparison ``(op left right)``."""
    op: str
    left: Expr
    right: Expr

    def __str__(self) -> str:
        return f"({self.op} {self.left} {self.right})"

    def difference(self) -> Expr:
        """``left - right``: the condition is ``difference() op 0``."""
        return simplify(Op("-", (self.left, self.right)))


@record(frozen=True, slots=True)
class Equal:
    """Object equality ``(= ?x ?y)``; disappears when grounded."""
    left: str
    right: str

    def __str__(self) -> str:
        return f"(= {self.left} {self.right})"


@record(frozen=True, slots=True)
class Quantified:
    """``exists`` / ``forall`` over typed variables; expanded when grounded."""
    kind: str
    params: tuple[tuple[str, str], ...]
    body: "Condition"

    def __str__(self) -> str:
        ps = " ".join(f"{v} - {t}" for v, t in self.params)
        return f"({self.kind} ({ps}) {self.body})"


@record(frozen=True)
class DurationConstraint:
    """``(op ?duration value)`` of a durative action, with op in ``= <= >= < >``
    and ``value`` over the state at the start of the action."""
    op: str
    value: Expr

    def __str__(self) -> str:
        return f"({self.op} ?duration {self.value})"


Condition = Union[Atom, Not, And, Or, Compare, Equal, Quantified]

TRUE = And(())
FALSE = Or(())


def conjuncts(cond: Condition) -> Iterator[Condition]:
    if isinstance(cond, And):
        for a in cond.args:
            yield from conjuncts(a)
    else:
        yield cond


def make_and(parts: Iterable[Condition]) -> Condition:
    flat: list[Condition] = []
    for p in parts:
        if p == FALSE:
            return FALSE
        for q in conjuncts(p):
            if q not in flat:
                flat.append(q)
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def make_or(parts: Iterable[Condition]) -> Condition:
    flat: list[Condition] = []
    for p in parts:
        if p == TRUE:
            return TRUE
        for q in (p.args if isinstance(p, Or) else (p,)):
            if q not in flat:
                flat.append(q)
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def compare_values(op: str, left: float, right: float, slack: float = 0.0) -> bool:
    """Comparison with an absolute slack, as VAL does (it uses 1e-4)."""
    if op == "<":
        return left < right + slack
    if op == "<=":
        return left <= right + slack
    if op == ">":
        return left > right - slack
    if op == ">=":
        return left >= right - slack
    if op == "=":
        return abs(left - right) <= slack
    if op == "!=":
        return abs(left - right) > slack
    raise ValueError(op)


def atoms_of(cond: Condition) -> Iterator[tuple[Atom, bool]]:
    """Boolean literals of a condition with their polarity (True = positive)."""
    def walk(c: Condition, positive: bool):
        if isinstance(c, Atom):
            yield c, positive
        elif isinstance(c, Not):
            yield from walk(c.arg, not positive)
        elif isinstance(c, (And, Or)):
            for a in c.args:
                yield from walk(a, positive)
        elif isinstance(c, Quantified):
            yield from walk(c.body, positive)
    yield from walk(cond, True)


def comparisons_of(cond: Condition) -> Iterator[Compare]:
    if isinstance(cond, Compare):
        yield cond
    elif isinstance(cond, Not):
        yield from comparisons_of(cond.arg)
    elif isinstance(cond, (And, Or)):
        for a in cond.args:
            yield from comparisons_of(a)
    elif isinstance(cond, Quantified):
        yield from comparisons_of(cond.body)


def push_negation(cond: Condition, negate: bool = False) -> Condition:
    """Negation normal form: ``not`` only on atoms; negated comparisons flipped."""
    if isinstance(cond, Not):
        return push_negation(cond.arg, not negate)
    if isinstance(cond, And):
        parts = [push_negation(a, negate) for a in cond.args]
        return make_or(parts) if negate else make_and(parts)
    if isinstance(cond, Or):
        parts = [push_negation(a, negate) for a in cond.args]
        return make_and(parts) if negate else make_or(parts)
    if isinstance(cond, Compare) and negate:
        return Compare(NEGATED[cond.op], cond.left, cond.right)
    if isinstance(cond, Quantified):
        kind = {"exists": "forall", "forall": "exists"}[cond.kind] if negate else cond.kind
        return Quantified(kind, cond.params, push_negation(cond.body, negate))
    return Not(cond) if negate else cond
