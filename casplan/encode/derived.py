"""Non-linear expressions of conditions, effects and durations as derived values.

A comparison, an instantaneous effect or a duration bound whose expression is
not linear in the fluents still fits the linear encoding once that expression
is a variable of its own: ``aux(K)`` stands for expression K, and wherever a
linear constraint reads it at a position (the start or end of a step, after
its happenings, a checkpoint inside it) base.lp switches on
``derive(aux(K),X,T)`` for the variable X of that position. The non-linear
theory (casplan/solve/nonlinear.py, casplan/solve/derived.py) then requires X
to equal the expression over the fluents of the same position: a polynomial
exactly, a division, square root or absolute value through an auxiliary
variable of its own, so that Z3 decides those as well; sin, cos, exp and log
numerically (the plan is validated anyway).
"""
from __future__ import annotations

from fractions import Fraction

from ..errors import UnsupportedError
from ..record import record
from ..expr import DurationVar, Expr, Fluent, Num, Op, fluents_of

# the operators a derived value can state (casplan/solve/derived.py)
POLYNOMIAL = ("+", "-", "neg", "*")
AUXILIARY = ("/", "sqrt", "abs")
NUMERIC = ("sin", "cos", "exp", "log")


@record(frozen=True)
class Derived:
    """Expression ``expr`` as the variable ``aux(ident)``; ``terms``: the ASP
    term of each fluent it reads."""
    ident: int
    expr: Expr
    terms: tuple[tuple[Fluent, str], ...]

    def __str__(self) -> str:
        return f"aux({self.ident})"

    @property
    def numeric(self) -> bool:
        """Whether only a numerical method can evaluate it (sin, cos, ...)."""
        return _uses(self.expr, NUMERIC)


def unsupported(expr: Expr) -> str | None:
    """Why ``expr`` cannot be a derived value, or None."""
    if isinstance(expr, DurationVar):
        return "?duration in a non-linear expression"
    if not isinstance(expr, Op):
        return None
    if expr.op == "^":
        k = expr.args[1]
        if not (isinstance(k, Num) and (k.value.denominator == 1 and k.value >= 0
                                        or k.value == Fraction(1, 2))):
            return f"the power {expr}, whose exponent is not a natural number or 0.5"
    elif expr.op not in POLYNOMIAL + AUXILIARY + NUMERIC:
        return f"the function {expr.op} (in {expr})"
    return next(filter(None, map(unsupported, expr.args)), None)


def _uses(expr: Expr, ops: tuple[str, ...]) -> bool:
    return isinstance(expr, Op) and (expr.op in ops or any(_uses(a, ops) for a in expr.args))


class DerivedValues:
    """The derived values of a task, numbered as they are met; their facts
    ``derived(aux(K))`` and ``reads(aux(K),N)`` go to ``lines``."""

    def __init__(self, fluent_term, lines: list[str]):
        self.fluent_term = fluent_term
        self.lines = lines
        self.known: dict[Expr, Derived] = {}
        self.by_ident: dict[int, Derived] = {}

    def __call__(self, expr: Expr, what: str) -> Derived:
        """The derived value of ``expr`` (of ``what``, for a refusal)."""
        found = self.known.get(expr)
        if found is not None:
            return found
        why = unsupported(expr)
        if why is not None:
            raise UnsupportedError(f"{what} uses {why}; non-linear expressions may use + - * /, "
                                   "natural powers, sqrt, abs, sin, cos, exp and log")
        fluents = sorted(fluents_of(expr), key=str)
        found = Derived(len(self.known), expr,
                        tuple((f, self.fluent_term(f)) for f in fluents))
        self.known[expr] = self.by_ident[found.ident] = found
        self.lines.append(f"derived({found}).")
        self.lines.extend(f"reads({found},{term})." for _, term in found.terms)
        return found


# The fluent-like name of a durative action's duration in its at-end effects
# (no PDDL name starts with "?")
ELAPSED = "?duration"


def substitute_duration(expr: Expr, by: Expr) -> Expr:
    """``expr`` with ``?duration`` replaced by ``by``."""
    if isinstance(expr, DurationVar):
        return by
    if isinstance(expr, Op):
        return Op(expr.op, tuple(substitute_duration(a, by) for a in expr.args))
    return expr
