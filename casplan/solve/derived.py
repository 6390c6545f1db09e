"""The constraints of a derived value (casplan/encode/derived.py) at one position.

``derive(aux(K),X)``: the variable X (``v_final(aux(K),T)``, ``v_at(aux(K),x)``,
...) equals expression K over the fluents of the same position, whose
variables are named like X with the fluent in place of ``aux(K)``. A
division, square root or absolute value becomes an auxiliary variable
(w*b = a; w^2 = a or a^2, w >= 0), a sin, cos, exp or log a call that only
the numerical solver evaluates (casplan.solve.polynomial.call).
"""
from __future__ import annotations

from fractions import Fraction

import clingo

from ..encode.derived import Derived
from . import polynomial as P
from .polynomial import RationalPoly
from .system import EQ, GE


def constraints(derived: Derived, position: clingo.Symbol) -> list[tuple[RationalPoly, str, str | None]]:
    """``(poly, op, variable it defines)`` of ``derived`` at ``position`` (the
    symbol of its variable there)."""
    rest = "".join("," + str(a) for a in position.arguments[1:])

    def name(term: str) -> str:
        return f"{position.name}({term}{rest})"

    target = name(str(derived))
    out: list[tuple[RationalPoly, str, str | None]] = []

    def auxiliary(op: str, args: list[RationalPoly]) -> RationalPoly:
        var = name(f"aux({derived.ident},{len(out)})")
        w = P.variable(var)
        if op == "/":
            out.append((P.add(P.mul(w, args[1]), args[0], Fraction(-1)), EQ, var))
        elif op in ("sqrt", "^", "abs"):       # ^ 0.5 (casplan/encode/derived.py)
            square = P.mul(args[0], args[0]) if op == "abs" else args[0]
            out.append((P.add(P.mul(w, w), square, Fraction(-1)), EQ, var))
            out.append((w, GE, None))
        else:
            out.append((P.add(w, args[0], Fraction(-1)), EQ, var))
            return P.call(op, var)
        return w

    values = {f: P.variable(name(term)) for f, term in derived.terms}
    value = P.of_expr(derived.expr, values, auxiliary)
    # the value itself may be substituted away (unlike an auxiliary, whose
    # equation is not solved for it)
    out.append((P.add(P.variable(target), value, Fraction(-1)), EQ, None))
    return out
