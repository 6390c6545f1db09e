"""Numerical solution of a residual that contains discretised flows.

Those constraints approximate the dynamics anyway (the validator has the last
word on the plan), so an exact solution is not needed, while the cost of Z3's
nlsat grows steeply with the number of variables in non-linear constraints,
and chained discretised steps have many. Here the variables that the
residual's kept equalities define (sub-step states, auxiliary quotients,
sines and exponentials, contributions) are computed forward from the others
("shooting"), which are mostly the end times of the steps, and a damped
Gauss-Newton method (Levenberg-Marquardt, with a finite-difference Jacobian)
moves those free variables until every equality holds to within 1e-9 (far
below the validator's slack of 1e-4) and every inequality holds. Inequalities
are aimed at with a margin relative to their bound: one-sided residuals that
are just met have no gradient, so the method stalls between them; and a
discretised flow that ends on a bound has no room left for its error (the
caller passes a larger margin then). The margin never takes more than a
quarter of the room between the bounds on one expression (``_margins``). A pair of opposite inequalities counts as an equality. It
starts from a solution of the linear constraints, and when it fails from
there, tries again with its iterates kept inside the linear inequalities over
the free variables that hold there (``_fenced``). The linear solution has
every step at its shortest, which can be a local minimum that no descent
leaves (a ship heading away from its goal must turn for minutes before going
on brings it closer: zermelo); so it then tries a start with random step
durations (``_restarts``). When all fail, nothing is proven: the caller only
skips the assignment for the current search.
"""
from __future__ import annotations

import math
import random
from fractions import Fraction
from operator import mul

from ..expr import apply_float, as_float
from . import polynomial as P
from .polynomial import RationalPoly
from .system import EQ, LE, bounded_expression

TOLERANCE = 1e-9
# the generated functions write constants with repr(), which gives inf and nan
_CONSTANTS = {"inf": math.inf, "nan": math.nan}
ITERATIONS = 60
# a descent whose cost fell by less than this share over the last PATIENCE
# iterations has stalled
PATIENCE = 10
STALL = 1e-2
# starts tried after the linear solution's, with random step durations: on
# zermelo and agile-robot one solved more problems than three, whose cost on
# the checks that fail anyway slowed the search down more than they gained
RESTARTS = 1


def solve(constraints, start: dict[str, Fraction], margin: float = 1e-6,
          restarts: int = RESTARTS) -> dict[str, Fraction] | None:
    """Values of every variable of ``constraints`` (as from a Residual) that
    satisfy them, or None; inequalities are aimed at ``margin`` times their
    bound (at least ``margin``) inside. From ``start``, and then from
    ``restarts`` random starts (``_restarts``)."""
    order = definition_order(constraints)
    if order is None:
        return None
    shooting = _Shooting(constraints, order, margin)
    x0 = [as_float(start.get(v, 0)) for v in shooting.free]   # inf beyond doubles
    r0 = shooting.residuals(x0)
    if r0 is None:
        return None
    x = shooting.descend_from(x0, r0)
    if x is None:
        for point in _restarts(shooting.free, x0, restarts):
            r = shooting.residuals(point)
            x = None if r is None else shooting.descend_from(point, r)
            if x is not None:
                break
    return None if x is None else shooting.values(x)


def _restarts(free: list[str], x0: list[float], count: int) -> list[list[float]]:
    """``count`` points like ``x0`` whose steps (the free end times
    ``tend(i)``) each last longer by a random 1 to 10^3.5 time units, drawn
    on a log scale: the durations of a plan span orders of magnitude that no
    one scale covers. The seed is fixed, so that a run repeats."""
    position = {v: i for i, v in enumerate(free)}
    steps = [position[v] for v in end_times(free)]
    if not steps:
        return []
    rng = random.Random(0)
    out = []
    for _ in range(count):
        x, later = list(x0), 0.0
        for i in steps:
            later += 10 ** rng.uniform(0, 3.5)
            x[i] = x0[i] + later
        out.append(x)
    return out


def end_times(variables) -> list[str]:
    """The end times ``tend(i)`` among ``variables``, in the order of their steps."""
    found = {x for x in variables if x.startswith("tend(") and x[5:-1].isdigit()}
    return sorted(found, key=lambda x: int(x[5:-1]))


class _Shooting:
    """The residual as one compiled function of the free variables: the
    defined ones (``order``) are computed forward from them, and the other
    constraints (``rest``) give the residuals."""

    def __init__(self, constraints, order: list[tuple[str, RationalPoly]], margin: float):
        self.order = order
        defined = {x for x, _ in order}
        self.rest = _equalities([(p, op) for p, op, _, x in constraints if x not in defined])
        self.free = sorted(set().union(*(P.variables(p) for p, _ in self.rest),
                                       *(P.variables(p) for _, p in order)) - defined)
        index = {x: i for i, x in enumerate(self.free + [x for x, _ in order])}
        self.ops = [op for _, op in self.rest]
        self.margins = _margins(self.rest, margin)
        self.no_margins = [0.0] * len(self.rest)
        self.evaluate = _compile_residuals([(index[x], _definition(x, p, index)) for x, p in order],
                                           [(_expression(p, index), op) for p, op in self.rest])

    def residuals(self, point: list[float], aim: bool = True) -> list[float] | None:
        """The residuals at ``point`` (None where they are not finite), aimed
        at the margins inside the inequalities unless ``aim`` is False."""
        try:
            out = self.evaluate(point + [0.0] * len(self.order),
                                self.margins if aim else self.no_margins)
        except (ZeroDivisionError, OverflowError, ValueError):
            return None
        return out if all(map(math.isfinite, out)) else None

    def accepted(self, point: list[float]) -> bool:
        """Equalities within the tolerance, inequalities with no violation at
        all: a bound missed by 1e-10 at the bottom of a fuel curve is a root
        that the validator finds, at the same checkpoint after every expansion."""
        final = self.residuals(point, aim=False)
        return final is not None and not any(abs(v) > TOLERANCE if op == EQ else v != 0.0
                                             for v, op in zip(final, self.ops))

    def descend_from(self, x: list[float], r: list[float]) -> list[float] | None:
        """A solution near ``x`` (residuals ``r``): free iterates first, then
        fenced ones (fenced iterates stall more often, but free ones can leave
        for a basin they never leave: a turn of negative duration)."""
        found = self.descend(x, r)
        if found is None:
            project = _fenced(self.rest, self.free, x)
            found = self.descend(x, r, project) if project else None
        return found

    def descend(self, x: list[float], r: list[float], project=None) -> list[float] | None:
        """Levenberg-Marquardt from ``x`` (residuals ``r``), every iterate moved
        by ``project`` (if given) into the fences. It aims at the margins: a
        point just on a bound (a fuel level of exactly 0 where its curve has its
        minimum) tips over in the validator's floats."""
        damping = 1e-3
        costs = []
        for _ in range(ITERATIONS):
            if max(map(abs, r), default=0.0) <= TOLERANCE:
                break
            cost = sum(map(mul, r, r))
            costs.append(cost)
            if len(costs) > PATIENCE and cost > (1 - STALL) * costs[-1 - PATIENCE]:
                break
            jacobian = self._jacobian(x, r)
            if jacobian is None:
                return None
            normal, gradient = _normal_equations(jacobian, r)
            if not any(gradient):
                break       # no direction lowers the cost: every step below would be 0
            while damping < 1e12:
                step = _lm_step(normal, gradient, damping)
                trial = [a + b for a, b in zip(x, step)]
                if project is not None:
                    trial = project(trial)
                rt = self.residuals(trial)
                if rt is not None and sum(map(mul, rt, rt)) < cost:
                    x, r = trial, rt
                    damping = max(damping / 4, 1e-12)
                    break
                damping *= 8
            else:
                break
        return x if self.accepted(x) else None

    def _jacobian(self, x: list[float], r: list[float]) -> list[list[float]] | None:
        """Finite differences at ``x``, by columns; None where a residual is not finite."""
        jacobian = []
        for j in range(len(x)):
            h = 1e-7 * max(1.0, abs(x[j]))
            rj = self.residuals(x[:j] + [x[j] + h] + x[j + 1:])
            if rj is None:
                return None
            jacobian.append([(a - b) / h for a, b in zip(rj, r)])
        return jacobian

    def values(self, x: list[float]) -> dict[str, Fraction] | None:
        """Every variable's value at the free variables' ``x``, or None if one is not finite."""
        env = x + [0.0] * len(self.order)
        self.evaluate(env, self.no_margins)             # fills in the defined variables
        if not all(map(math.isfinite, env)):
            return None
        names = self.free + [x for x, _ in self.order]
        return {name: Fraction(value) for name, value in zip(names, env)}


def _equalities(constraints: list[tuple[RationalPoly, str]]) -> list[tuple[RationalPoly, str]]:
    """Opposite inequalities (p >= 0 and p <= 0) merged into p = 0."""
    def key(p: RationalPoly, negated: bool) -> frozenset:
        return frozenset((m, -c) for m, c in p.items()) if negated else frozenset(p.items())
    # each inequality as q >= 0 (its own key) and as -q >= 0 (its opposite's)
    keys = [None if op == EQ else (key(p, op == LE), key(p, op != LE)) for p, op in constraints]
    ge = {k[0] for k in keys if k is not None}
    out, seen = [], set()
    for (p, op), k in zip(constraints, keys):
        if k is not None and k[1] in ge:
            if k[0] not in seen:
                seen.update(k)
                out.append((p, EQ))
        else:
            out.append((p, op))
    return out


def _margins(rest: list[tuple[RationalPoly, str]], margin: float) -> list[float]:
    """How far inside each constraint of ``rest`` to aim: ``margin`` times its
    bound (at least ``margin``), but at most a quarter of the room that the
    other bounds on the same expression leave. A condition's bound with its
    slack and its exact form next to it (demand - supply >= -1e-4 at the end
    of a step, <= 0 at the start of the next) leave 1e-4, and aims wider than
    that pull the method off the equality between them."""
    low: dict[frozenset, float] = {}
    high: dict[frozenset, float] = {}
    keys = []
    for p, op in rest:
        k, lead, bound, below, above = bounded_expression(p, op)
        keys.append((k, lead))
        if below:
            low[k] = max(low.get(k, -math.inf), as_float(bound))
        if above:
            high[k] = min(high.get(k, math.inf), as_float(bound))
    out = []
    for (p, op), (k, lead) in zip(rest, keys):
        room = max(0.0, high.get(k, math.inf) - low.get(k, -math.inf)) * abs(as_float(lead))
        out.append(min(margin * max(1.0, abs(as_float(p.get(P.ONE, 0)))), room / 4))
    return out


def _fenced(rest: list[tuple[RationalPoly, str]], free: list[str], x: list[float]):
    """A projection onto the fences at ``x``, or None if there are none. The
    fences are the inequalities of ``rest`` that are linear in the free
    variables alone and hold at ``x``: mostly the order of the steps' end
    times, which a Gauss-Newton step far from the solution trades for a
    position (a heading turned back by a negative duration). The projection
    moves a point back onto each fence it crossed (alternating projections, a
    few sweeps: the fences form a convex set, which holds ``x``); it is
    compiled, as it runs at every trial step."""
    position = {v: i for i, v in enumerate(free)}
    lines = ["def project(x):", "    for _ in range(50):", "        crossed = False"]
    for p, op in rest:
        if op == EQ or P.degree(p) > 1 or not P.variables(p) <= position.keys():
            continue
        sign = -1.0 if op == LE else 1.0          # a . x + c >= 0
        a = sorted((position[mono[0][0]], sign * as_float(c)) for mono, c in p.items()
                   if mono and c)
        c = sign * as_float(p.get(P.ONE, 0))
        if not a or sum(u * x[j] for j, u in a) + c < 0:
            continue
        lines += [f"        g = {' + '.join(f'{u!r} * x[{j}]' for j, u in a)} + {c!r}",
                  "        if g < 0:",
                  "            crossed = True",
                  f"            k = -g / {sum(u * u for _, u in a)!r} * (1 + 1e-12)"]
        lines += [f"            x[{j}] += k * {u!r}" for j, u in a]
    if len(lines) == 3:
        return None
    lines += ["        if not crossed:", "            break", "    return x"]
    namespace = dict(_CONSTANTS)
    exec("\n".join(lines), namespace)
    return namespace["project"]


def definition_order(constraints) -> list[tuple[str, RationalPoly]] | None:
    """The kept definitions in an order in which each reads only variables
    defined before it (or free ones); None if they are circular. A call
    (casplan/solve/polynomial.py) is defined by the variable it reads."""
    definitions = {x: p for p, _, _, x in constraints if x is not None}
    for p, *_ in constraints:
        for y in P.variables(p):
            if P.called(y):
                definitions[y] = P.variable(P.called(y)[1])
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


def _expression(p: RationalPoly, index: dict[str, int]) -> str:
    """Python source of ``p``'s value over the point ``e``."""
    terms = []
    for mono, c in p.items():
        factors = [repr(as_float(c))] + [f"e[{index[x]}]" + (f"**{n}" if n > 1 else "") for x, n in mono]
        terms.append("*".join(factors))
    if len(terms) > 200:            # a long chain of + nests too deep for the compiler
        return "sum((" + ", ".join(terms) + ",))"
    return "(" + (" + ".join(terms) or "0.0") + ")"


def _definition(x: str, p: RationalPoly, index: dict[str, int]) -> str:
    """Python source of ``x`` from ``p = 0``: linear in x (c*x + r = 0, c
    possibly a polynomial) or a square (x^2 + r = 0, the non-negative root); a
    call from the variable ``p`` it reads."""
    if P.called(x):
        op, i = P.called(x)[0], index[P.called(x)[1]]
        return f"apply_float({op!r}, [e[{i}]])"
    rest, linear, higher = P.by_power(p, x)
    if higher:
        return f"sqrt(max(0.0, -{_expression(rest, index)}))"
    return f"-{_expression(rest, index)} / {_expression(linear, index)}"


def _compile_residuals(definitions: list[tuple[int, str]], checks: list[tuple[str, str]]):
    """One function ``(e, margins) -> residuals``: it fills in the defined
    variables of the point ``e`` in order, then gives each check's value, an
    inequality's only where it misses its bound moved ``margins[k]`` inside.
    One compiled function rather than one lambda per expression, since the
    finite differences evaluate it once per free variable and iteration."""
    lines = ["def residuals(e, m):"]
    lines += [f"    e[{i}] = {source}" for i, source in definitions]
    out = []
    for k, (source, op) in enumerate(checks):
        lines.append(f"    v{k} = {source}")
        out.append(f"v{k}" if op == EQ else f"max(0.0, v{k} + m[{k}])" if op == LE
                   else f"min(0.0, v{k} - m[{k}])")
    lines.append(f"    return [{', '.join(out)}]")
    namespace = {**_CONSTANTS, "apply_float": apply_float, "sqrt": math.sqrt}
    exec("\n".join(lines), namespace)
    return namespace["residuals"]


def _normal_equations(jacobian: list[list[float]], r: list[float]) \
        -> tuple[list[list[float]], list[float]]:
    """J^T J and -J^T r (J given by columns), once for every damping tried."""
    n = len(jacobian)
    return ([[sum(map(mul, jacobian[i], jacobian[j])) for j in range(n)] for i in range(n)],
            [-sum(map(mul, jacobian[i], r)) for i in range(n)])


def _lm_step(normal: list[list[float]], gradient: list[float], damping: float) -> list[float]:
    """Solve (J^T J + damping * diag) dx = -J^T r, from ``_normal_equations``."""
    n = len(normal)
    a = [row[:] for row in normal]
    b = gradient[:]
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
