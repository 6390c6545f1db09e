"""Evaluating ground conditions and expressions in a state, the way VAL does.

Two VAL behaviours matter for agreeing with it: numeric comparisons hold within
a fixed absolute slack of 1e-4 (``Comparison::evaluateAtPointError``), and
arithmetic is IEEE floating point, so a division by zero gives an infinity
instead of stopping the validation. Reading a fluent the problem never
initialised is an error (``Undefined``), as in VAL.
"""
from __future__ import annotations

import math
from typing import Mapping

from ..task.expr import (And, Atom, Compare, Condition, Expr, Fluent, Not, Op, Or,
                         _apply_float, compare_values, evaluate)

SLACK = 1e-4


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
    if expr.op == "/" and args[1] == 0:
        if args[0] == 0 or math.isnan(args[0]):
            return math.nan
        return math.copysign(math.inf, args[0]) * math.copysign(1.0, args[1])
    try:
        return _apply_float(expr.op, args)
    except OverflowError:
        return math.inf
    except (ValueError, ZeroDivisionError):
        return math.nan


def holds(cond: Condition, atoms, values: Mapping[Fluent, float],
          duration: float | None = None) -> bool:
    """Truth of a ground condition; ``Undefined`` if it reads an undefined fluent."""
    if isinstance(cond, Atom):
        return cond in atoms
    if isinstance(cond, Compare):
        return compare_values(cond.op, value(cond.left, values, duration),
                              value(cond.right, values, duration), SLACK)
    if isinstance(cond, And):
        return all(holds(c, atoms, values, duration) for c in cond.args)
    if isinstance(cond, Or):
        return any(holds(c, atoms, values, duration) for c in cond.args)
    if isinstance(cond, Not):
        return not holds(cond.arg, atoms, values, duration)
    raise TypeError(f"not a ground condition: {cond}")


def holds_if_defined(cond: Condition, atoms, values) -> bool:
    """Truth of an event's or process's precondition; one that reads an undefined
    fluent is simply not triggered (as in VAL)."""
    try:
        return holds(cond, atoms, values)
    except Undefined:
        return False


def violated_part(cond: Condition, atoms, values, duration: float | None = None) -> Condition:
    """The first conjunct of a false condition that is false: what to show the user."""
    if isinstance(cond, And):
        for c in cond.args:
            if not holds(c, atoms, values, duration):
                return violated_part(c, atoms, values, duration)
    return cond
