"""Z3's non-linear real arithmetic on the residual of a constraint system.

Each residual constraint is asserted with its own indicator, so that an
unsatisfiable residual comes back with an unsat core: the union of the
reasons of the constraints in it is what the nogood forbids. The solver is
``QF_NRA`` (nlsat), which, unlike Z3's default, decides these problems
reliably and keeps assumptions for cores.
"""
from __future__ import annotations

from fractions import Fraction

import z3

from . import polynomial as P
from .polynomial import Poly
from .system import EQ, LE, pivot_order


def solve(constraints: list[tuple[Poly, str, int, str | None]], timeout_ms: int):
    """('sat', values of the variables), or ('unsat' | 'unknown', reasons)."""
    solver = z3.SolverFor("QF_NRA")
    solver.set("timeout", max(1, timeout_ms))
    # nlsat's time depends on the order of the variables: times first, as
    # the steps follow each other, then the values that follow from them
    names = {x: z3.Real(x) for x in sorted(set().union(*(P.variables(p) for p, *_ in constraints)),
                                          key=pivot_order)}
    trackers = {}
    every = 0
    for k, (p, op, reasons, _) in enumerate(constraints):
        left = _term(p, names)
        tracker = z3.Bool(f"c{k}")
        trackers[tracker.get_id()] = reasons
        every |= reasons
        solver.assert_and_track(left == 0 if op == EQ else left <= 0 if op == LE else left >= 0,
                                tracker)
    outcome = solver.check()
    if outcome == z3.sat:
        model = solver.model()
        return "sat", {x: _fraction(model.eval(v, model_completion=True)) for x, v in names.items()}
    if outcome == z3.unsat:
        reasons = 0
        for b in solver.unsat_core():
            reasons |= trackers[b.get_id()]
        return "unsat", reasons
    return "unknown", every


def _term(p: Poly, names: dict[str, z3.ArithRef]) -> z3.ArithRef:
    parts = []
    for mono, c in p.items():
        factors = [z3.RealVal(f"{c.numerator}/{c.denominator}")]
        for x, n in mono:
            factors.extend([names[x]] * n)
        parts.append(factors[0] if len(factors) == 1 else z3.Product(factors))
    return z3.Sum(parts) if parts else z3.RealVal(0)


def _fraction(v) -> Fraction:
    """An exact rational, or an irrational algebraic number to 1e-15."""
    if z3.is_algebraic_value(v):
        v = v.approx(15)
    return Fraction(v.numerator_as_long(), v.denominator_as_long())
