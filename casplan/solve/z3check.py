"""Z3's non-linear real arithmetic on the residual of a constraint system.

An unsatisfiable residual is asked again with an indicator for each
constraint, for an unsat core: the union of the reasons of the constraints in
it is what the nogood forbids. The solver is ``QF_NRA`` (nlsat), which,
unlike Z3's default, decides these problems reliably and keeps the indicators
for cores. The constraints are parsed from
SMT-LIB text: building large polynomials through Z3's Python objects costs
more than solving them.
"""
from __future__ import annotations

import threading
from fractions import Fraction

import z3

from . import polynomial as P
from .polynomial import RationalPoly
from .system import EQ, LE, all_reasons, pivot_order


CORE_TIMEOUT_MS = 250
# Z3's Python objects share one context, which is not safe to use from two
# threads at once (clingo's parallel search, plan --threads: a segmentation fault)
_CONTEXT = threading.Lock()


def solve(constraints: list[tuple[RationalPoly, str, int, str | None]], timeout_ms: int):
    """('sat', values of the variables), or ('unsat' | 'unknown', reasons)."""
    with _CONTEXT:
        return _solve(constraints, timeout_ms)


def _solve(constraints, timeout_ms: int):
    every = all_reasons(constraints)
    constraints = _distinct(constraints)
    # nlsat's time depends on the order of the variables: times first, as
    # the steps follow each other, then the values that follow from them
    names = sorted(set().union(*(P.variables(p) for p, *_ in constraints)), key=pivot_order)
    lines = [f"(declare-fun |{x}| () Real)" for x in names]
    for p, op, _, _ in constraints:
        relation = "=" if op == EQ else "<=" if op == LE else ">="
        lines.append(f"(assert ({relation} {_smt(p)} 0))")
    formulas = z3.parse_smt2_string("\n".join(lines))
    solver = z3.SolverFor("QF_NRA")
    solver.set("timeout", max(1, timeout_ms))
    solver.add(formulas)
    outcome = solver.check()
    if outcome == z3.sat:
        model = solver.model()
        wanted = set(names)
        values = {d.name(): _fraction(model[d]) for d in model.decls() if d.name() in wanted}
        return "sat", {x: values.get(x, Fraction(0)) for x in names}
    if outcome != z3.unsat:
        return "unknown", every
    return "unsat", _core(formulas, constraints, min(timeout_ms, CORE_TIMEOUT_MS))


def _distinct(constraints):
    """Each constraint once (the same bound holds in every step of an action),
    with its fewest reasons: duplicates can make nlsat give up on a system it
    decides at once without them."""
    kept: dict[tuple, tuple] = {}
    for c in constraints:
        key = (frozenset(c[0].items()), c[1])
        if key not in kept or c[2].bit_count() < kept[key][2].bit_count():
            kept[key] = c
    return list(kept.values())


def _core(formulas, constraints, timeout_ms: int) -> int:
    """The reasons of an unsat core of a system known to be unsatisfiable, or
    of all of it. The verdict comes without indicators first: with one
    indicator per constraint nlsat can give up on small systems that it
    refutes quickly without them, so the core gets a short budget of its own
    and falls back to all the reasons."""
    solver = z3.SolverFor("QF_NRA")
    solver.set("timeout", max(1, timeout_ms))
    for k, formula in enumerate(formulas):
        solver.assert_and_track(formula, z3.Bool(f"c{k}"))
    if solver.check() != z3.unsat:
        return all_reasons(constraints)
    reasons = 0
    for name in solver.unsat_core():
        reasons |= constraints[int(str(name)[1:])][2]
    return reasons


def _smt(p: RationalPoly) -> str:
    terms = []
    for mono, c in p.items():
        n = str(c.numerator) if c >= 0 else f"(- {-c.numerator})"
        factors = [n if c.denominator == 1 else f"(/ {n} {c.denominator})"]
        factors += [f"|{x}|" for x, n in mono for _ in range(n)]
        terms.append(factors[0] if len(factors) == 1 else f"(* {' '.join(factors)})")
    if not terms:
        return "0"
    return terms[0] if len(terms) == 1 else f"(+ {' '.join(terms)})"


def _fraction(v) -> Fraction:
    """An exact rational, or an irrational algebraic number to 1e-15."""
    if z3.is_algebraic_value(v):
        v = v.approx(15)
    return Fraction(v.numerator_as_long(), v.denominator_as_long())

