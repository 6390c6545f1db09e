"""Evaluating ground conditions and expressions in a state, the way VAL does.

Two VAL behaviours matter for agreeing with it: numeric comparisons hold within
a fixed absolute slack of 1e-4 (``Comparison::evaluateAtPointError``; under
``--semantics exact``, ``exact_compare`` replaces it), and
arithmetic is IEEE floating point, so a division by zero gives an infinity
instead of stopping the validation. Reading a fluent the problem never
initialised is an error (``Undefined``), as in VAL.
"""
from __future__ import annotations

import math
from typing import Callable, Mapping

from ..semantics import EXACT_TOLERANCE, VAL, Semantics
from ..expr import (And, Atom, Compare, Condition, Expr, Fluent, Not, Op, Or,
                         apply_float, compare_values, evaluate)

SLACK = float(VAL.slack)      # 1e-4
Comparer = Callable[[Compare, float, float], bool]


class Undefined(Exception):
    """A condition or effect read a fluent that has no value."""

    def __init__(self, fluent):
        super().__init__(str(fluent))
        self.fluent = fluent


def value(expr: Expr, values: Mapping[Fluent, float], duration: float | None = None) -> float:
    """Float value of ``expr``; ``Undefined`` names a fluent without a value."""
    try:
        return evaluate(expr, values, duration)
    except KeyError as missing:
        raise Undefined(missing.args[0]) from None
    except (ZeroDivisionError, ValueError, OverflowError):
        return _ieee_value(expr, values, duration)


def _ieee_value(expr: Expr, values, duration) -> float:
    """Slow path of ``value`` once a float operation raised: redo it node by node
    with IEEE results (x/0 = inf, sqrt(-1) = nan) instead of exceptions."""
    if not isinstance(expr, Op):
        return value(expr, values, duration)
    args = [_ieee_value(a, values, duration) for a in expr.args]
    if expr.op == "/":
        return ieee_divide(*args)
    try:
        return apply_float(expr.op, args)
    except OverflowError:
        return math.inf
    except (ValueError, ZeroDivisionError):
        return math.nan


def val_compare(c: Compare, left: float, right: float) -> bool:
    """A comparison at a point, within VAL's slack."""
    return compare_values(c.op, left, right, SLACK)


def exact_compare(c: Compare, left: float, right: float) -> bool:
    """A comparison at a point with no slack: values within the rounding of
    floating point of each other are equal (so ``<`` and ``>`` are false there)."""
    rounding = EXACT_TOLERANCE * max(1.0, abs(left), abs(right))
    if not math.isfinite(rounding):
        rounding = 0.0
    op = c.op
    if op in ("<", ">"):
        return compare_values(op, left, right, -rounding)
    return compare_values(op, left, right, rounding)


def comparer(semantics: Semantics) -> Comparer:
    """How ``semantics`` decides a comparison at a point: with VAL's slack, or
    exactly (the two semantics of casplan/semantics.py)."""
    return val_compare if semantics.slack else exact_compare


def ieee_divide(a: float, b: float) -> float:
    """``a / b`` with IEEE results for b = 0 (VAL computes with C doubles)."""
    if b != 0:
        return a / b
    if a == 0 or math.isnan(a):
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def holds(cond: Condition, atoms, values: Mapping[Fluent, float],
          duration: float | None = None, compare: Comparer = val_compare) -> bool:
    """Truth of a ground condition; ``Undefined`` if it reads an undefined fluent.
    ``compare`` decides a comparison from the values of its two sides."""
    if isinstance(cond, Atom):
        return cond in atoms
    if isinstance(cond, Compare):
        return compare(cond, value(cond.left, values, duration), value(cond.right, values, duration))
    if isinstance(cond, And):
        return all(holds(c, atoms, values, duration, compare) for c in cond.args)
    if isinstance(cond, Or):
        return any(holds(c, atoms, values, duration, compare) for c in cond.args)
    if isinstance(cond, Not):
        return not holds(cond.arg, atoms, values, duration, compare)
    raise TypeError(f"not a ground condition: {cond}")


def holds_if_defined(cond: Condition, atoms, values, compare: Comparer = val_compare) -> bool:
    """Truth of an event's or process's precondition; one that reads an undefined
    fluent is simply not triggered (as in VAL)."""
    try:
        return holds(cond, atoms, values, compare=compare)
    except Undefined:
        return False


def violated_part(cond: Condition, atoms, values, duration: float | None = None,
                  compare: Comparer = val_compare) -> Condition:
    """The first conjunct of a false condition that is false: what to show the user."""
    if isinstance(cond, And):
        for c in cond.args:
            if not holds(c, atoms, values, duration, compare):
                return violated_part(c, atoms, values, duration, compare)
    return cond
