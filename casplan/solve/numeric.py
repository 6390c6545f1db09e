"""Numerical solution of a residual that contains discretised flows.

Those constraints approximate the dynamics anyway (the validator has the last
word on the plan), so an exact solution is not needed, while Z3's nlsat, whose
cost grows steeply with the number of variables in non-linear constraints,
often cannot decide a few chained discretised steps within seconds. Here the
variables that the residual's kept equalities define (sub-step states,
auxiliary quotients, contributions) are computed forward from the others
("shooting"), which are mostly the end times of the steps, and a damped
Gauss-Newton method (Levenberg-Marquardt, with a finite-difference Jacobian)
moves those free variables until every equality holds to within 1e-9 (far
below the validator's slack of 1e-4) and every inequality holds. Inequalities
are aimed at with a margin relative to their bound: one-sided residuals that are just met
have no gradient, so the method stalls between them; and a discretised flow
that ends on a bound has no room left for its error (the caller passes a
larger margin then). A pair of opposite inequalities counts as an equality.
It starts from a solution of the linear constraints. When it fails, nothing is proven: the caller only
skips the assignment for the current search.
"""
from __future__ import annotations

import math
from fractions import Fraction

from . import polynomial as P
from .polynomial import Poly
from .system import EQ, LE

TOLERANCE = 1e-9
ITERATIONS = 60


def solve(constraints, start: dict[str, Fraction], margin: float = 1e-6) -> dict[str, Fraction] | None:
    """Values of every variable of ``constraints`` (as from a Residual) that
    satisfy them, or None; inequalities are aimed at ``margin`` times their
    bound (at least ``margin``) inside."""
    order = _forward(constraints)
    if order is None:
        return None
    defined = {x for x, _ in order}
    rest = _equalities([(p, op) for p, op, _, x in constraints if x not in defined])
    free = sorted(set().union(*(P.variables(p) for p, _ in rest), *(P.variables(p) for _, p in order))
                  - defined)
    index = {x: i for i, x in enumerate(free + [x for x, _ in order])}
    steps = [(index[x], _compile_definition(x, p, index)) for x, p in order]
    checks = [(_compile(p, index), op, margin * max(1.0, abs(float(p.get(P.ONE, 0)))))
              for p, op in rest]

    def residuals(point: list[float], aim: bool = True) -> list[float] | None:
        env = point + [0.0] * len(steps)
        try:
            for i, f in steps:
                env[i] = f(env)
            out = []
            for f, op, inside in checks:
                v = f(env)
                inside = inside if aim else 0.0
                out.append(v if op == EQ else max(0.0, v + inside) if op == LE else min(0.0, v - inside))
        except (ZeroDivisionError, OverflowError, ValueError):
            return None
        if any(math.isnan(v) or math.isinf(v) for v in out):
            return None
        return out

    def accepted(point: list[float]) -> bool:
        """Equalities within the tolerance, inequalities with no violation at
        all: a bound missed by 1e-10 at the bottom of a fuel curve is a root
        that the validator finds, at the same checkpoint after every expansion."""
        final = residuals(point, aim=False)
        return final is not None and not any(abs(v) > TOLERANCE if op == EQ else v != 0.0
                                             for v, (_, op, _) in zip(final, checks))

    x = [float(start.get(v, 0)) for v in free]
    r = residuals(x)
    if r is None:
        return None
    damping = 1e-3
    # on to the margins: a point just on a bound (a fuel level of exactly 0
    # where its curve has its minimum) tips over in the validator's floats
    for _ in range(ITERATIONS):
        if max(map(abs, r), default=0.0) <= TOLERANCE:
            break
        jacobian = []
        for j in range(len(x)):
            h = 1e-7 * max(1.0, abs(x[j]))
            moved = x[:j] + [x[j] + h] + x[j + 1:]
            rj = residuals(moved)
            if rj is None:
                return None
            jacobian.append([(a - b) / h for a, b in zip(rj, r)])
        cost = sum(v * v for v in r)
        while damping < 1e12:
            step = _lm_step(jacobian, r, damping)
            trial = [a + b for a, b in zip(x, step)]
            rt = residuals(trial)
            if rt is not None and sum(v * v for v in rt) < cost:
                x, r = trial, rt
                damping = max(damping / 4, 1e-12)
                break
            damping *= 8
        else:
            break
    if not accepted(x):
        return None
    env = x + [0.0] * len(steps)
    for i, f in steps:
        env[i] = f(env)
    names = free + [x for x, _ in order]
    return {name: Fraction(value) for name, value in zip(names, env)}


def _equalities(constraints: list[tuple[Poly, str]]) -> list[tuple[Poly, str]]:
    """Opposite inequalities (p >= 0 and p <= 0) merged into p = 0."""
    def key(p: Poly, sign: int):
        return frozenset((m, sign * c) for m, c in p.items())
    ge = {key(p, 1 if op != LE else -1) for p, op in constraints if op != EQ}
    out, seen = [], set()
    for p, op in constraints:
        k = key(p, 1 if op != LE else -1)
        if op != EQ and key(p, -1 if op != LE else 1) in ge:
            if k not in seen:
                seen.update({k, key(p, -1 if op != LE else 1)})
                out.append((p, EQ))
        else:
            out.append((p, op))
    return out


def _forward(constraints) -> list[tuple[str, Poly]] | None:
    """The kept definitions in an order in which each reads only variables
    defined before it (or free ones); None if they are circular."""
    definitions = {x: p for p, _, _, x in constraints if x is not None}
    order, done, visiting = [], set(), set()

    def visit(x: str) -> bool:
        if x in done:
            return True
        if x in visiting:
            return False
        visiting.add(x)
        for y in P.variables(definitions[x]) - {x}:
            if y in definitions and not visit(y):
                return False
        visiting.discard(x)
        done.add(x)
        order.append((x, definitions[x]))
        return True

    return order if all(visit(x) for x in definitions) else None


def _compile(p: Poly, index: dict[str, int]):
    terms = []
    for mono, c in p.items():
        factors = [repr(float(c))] + [f"e[{index[x]}]" + (f"**{n}" if n > 1 else "") for x, n in mono]
        terms.append("*".join(factors))
    if len(terms) > 200:            # a long chain of + nests too deep for the compiler
        return eval("lambda e: sum((" + ", ".join(terms) + ",))")
    return eval("lambda e: " + (" + ".join(terms) or "0.0"))


def _compile_definition(x: str, p: Poly, index: dict[str, int]):
    """``x`` from ``p = 0``: linear in x (c*x + r = 0, c possibly a polynomial)
    or a square (x^2 + r = 0, the non-negative root)."""
    linear, square, rest = {}, False, {}
    for mono, c in p.items():
        power = dict(mono).get(x, 0)
        if power == 0:
            rest[mono] = c
        elif power == 1:
            linear[tuple(item for item in mono if item[0] != x)] = c
        else:
            square = True
    r = _compile(rest, index)
    if square:
        return lambda e: math.sqrt(max(0.0, -r(e)))
    c = _compile(linear, index)
    return lambda e: -r(e) / c(e)


def _lm_step(jacobian: list[list[float]], r: list[float], damping: float) -> list[float]:
    """Solve (J^T J + damping * diag) dx = -J^T r (J given by columns)."""
    n = len(jacobian)
    a = [[sum(p * q for p, q in zip(jacobian[i], jacobian[j])) for j in range(n)] for i in range(n)]
    b = [-sum(p * q for p, q in zip(jacobian[i], r)) for i in range(n)]
    for i in range(n):
        a[i][i] += damping * max(a[i][i], 1e-12)
    for col in range(n):                       # Gaussian elimination, partial pivoting
        pivot = max(range(col, n), key=lambda k: abs(a[k][col]))
        a[col], a[pivot] = a[pivot], a[col]
        b[col], b[pivot] = b[pivot], b[col]
        if abs(a[col][col]) < 1e-300:
            continue
        for k in range(col + 1, n):
            f = a[k][col] / a[col][col]
            if f:
                for j in range(col, n):
                    a[k][j] -= f * a[col][j]
                b[k] -= f * b[col]
    x = [0.0] * n
    for i in reversed(range(n)):
        if abs(a[i][i]) >= 1e-300:
            x[i] = (b[i] - sum(a[i][j] * x[j] for j in range(i + 1, n))) / a[i][i]
    return x
