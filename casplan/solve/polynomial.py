"""Exact multivariate polynomials over named real variables.

The constraint systems of the non-linear theory are polynomials in the
numeric variables of the encoding (``tend(3)``, ``v_initial(d,2)``, ...) with
rational coefficients. A polynomial is a dict from monomials to coefficients;
a monomial is a sorted tuple of (variable, power). Values are never mutated
after they are built, so they can be cached and shared.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Callable, Mapping

from ..expr import Expr, Fluent, Num, evaluate as evaluate_expr, fluents_of, simplify

Mono = tuple[tuple[str, int], ...]
RationalPoly = dict[Mono, Fraction]

ONE: Mono = ()


def constant(value) -> RationalPoly:
    value = Fraction(value)
    return {ONE: value} if value else {}


def variable(name: str) -> RationalPoly:
    return {((name, 1),): Fraction(1)}


def linear(coeffs: Mapping[str, Fraction], const: Fraction = Fraction(0)) -> RationalPoly:
    out: RationalPoly = {((x, 1),): Fraction(c) for x, c in coeffs.items() if c}
    if const:
        out[ONE] = Fraction(const)
    return out


def add(p: RationalPoly, q: RationalPoly, k: Fraction = Fraction(1)) -> RationalPoly:
    """p + k*q."""
    out = dict(p)
    _accumulate(out, q, k)
    return out


def _accumulate(out: RationalPoly, q: RationalPoly, k: Fraction = Fraction(1)) -> None:
    for m, c in q.items():
        _add_term(out, m, k * c)


def _add_term(out: RationalPoly, m: Mono, c: Fraction) -> None:
    """Add ``c`` times the monomial ``m`` to ``out``, keeping no zero coefficient."""
    v = out.get(m)
    v = c if v is None else v + c      # 0 + c, a new Fraction, took a third of reduce's time
    if v:
        out[m] = v
    else:
        out.pop(m, None)


def scale(p: RationalPoly, k: Fraction) -> RationalPoly:
    return {m: k * c for m, c in p.items()} if k else {}


def _mono_mul(a: Mono, b: Mono) -> Mono:
    if not a:
        return b
    if not b:
        return a
    powers = dict(a)
    for x, n in b:
        powers[x] = powers.get(x, 0) + n
    return tuple(sorted(powers.items()))


def mul(p: RationalPoly, q: RationalPoly) -> RationalPoly:
    out: RationalPoly = {}
    for m1, c1 in p.items():
        for m2, c2 in q.items():
            _add_term(out, _mono_mul(m1, m2), c1 * c2)
    return out


def power(p: RationalPoly, n: int) -> RationalPoly:
    out = p if n else constant(1)
    for _ in range(n - 1):
        out = mul(out, p)
    return out


def variables(p: RationalPoly) -> set[str]:
    return {x for m in p for x, _ in m}


def degree(p: RationalPoly) -> float:
    """The total degree; infinite with a call, which is no polynomial."""
    if any(x.startswith("call(") for m in p for x, _ in m):
        return float("inf")
    return max((sum(n for _, n in m) for m in p), default=0)


def call(op: str, x: str) -> RationalPoly:
    """``op(x)`` (sin, cos, exp, ... of the variable x) as a variable of its own,
    which the numerical solver (casplan/solve/numeric.py) computes from x and
    which no other solver is given (the contexts that have calls are approximate)."""
    return variable(f"call({op},{x})")


def called(name: str) -> tuple[str, str] | None:
    """(op, x) of a call's variable, else None."""
    if not name.startswith("call("):
        return None
    op, _, x = name[5:-1].partition(",")
    return op, x


def substitute(p: RationalPoly, x: str, q: RationalPoly) -> RationalPoly:
    """``p`` with the variable ``x`` replaced by ``q``."""
    return substitute_all(p, {x: q})


def substitute_all(p: RationalPoly, values: Mapping[str, RationalPoly]) -> RationalPoly:
    """``p`` with every variable x of ``values`` replaced by ``values[x]``, in
    one pass (so no value may contain a variable of ``values``): one
    substitution after the other copied the whole polynomial each time. A
    value that is a number (mostly: a start value) scales the term, or drops
    it where it is 0, without a product of polynomials."""
    out: RationalPoly = {}
    powers: dict[tuple[str, int], RationalPoly] = {}
    for m, c in p.items():
        factors = [item for item in m if item[0] in values]
        if not factors:
            _add_term(out, m, c)
            continue
        polys = []
        for item in factors:
            q = powers.get(item)
            if q is None:
                q = powers[item] = power(values[item[0]], item[1])
            if not q:
                break                   # a factor 0
            k = q.get(ONE) if len(q) == 1 else None
            if k is None:
                polys.append(q)
            elif k != 1:
                c = c * k
        else:
            rest = tuple(item for item in m if item[0] not in values)
            if not polys:
                _add_term(out, rest, c)
                continue
            product = {rest: c}
            for q in polys[:-1]:
                product = mul(product, q)
            for m1, c1 in product.items():
                for m2, c2 in polys[-1].items():
                    _add_term(out, _mono_mul(m1, m2), c1 * c2)
    return out


def by_power(p: RationalPoly, x: str) -> tuple[RationalPoly, RationalPoly, RationalPoly]:
    """``p`` as ``rest + x * linear + higher``: the terms without ``x``, the
    coefficients (themselves polynomials) of ``x``, and the terms of higher powers."""
    rest: RationalPoly = {}
    linear: RationalPoly = {}
    higher: RationalPoly = {}
    for mono, c in p.items():
        power = dict(mono).get(x, 0)
        if power == 0:
            rest[mono] = c
        elif power == 1:
            linear[tuple(item for item in mono if item[0] != x)] = c
        else:
            higher[mono] = c
    return rest, linear, higher


def solvable_for(p: RationalPoly, x: str) -> Fraction | None:
    """The coefficient of ``x`` when ``p`` is linear in ``x`` with a constant
    coefficient (so ``p = 0`` can be solved for it), else None."""
    coeff = None
    for m in p:
        for y, n in m:
            if y == x:
                if n != 1 or len(m) != 1:
                    return None
                coeff = p[m]
    return coeff


def evaluate(p: RationalPoly, values: Mapping[str, Fraction]) -> Fraction:
    total = Fraction(0)
    for m, c in p.items():
        term = c
        for x, n in m:
            term *= values.get(x, Fraction(0)) ** n
        total += term
    return total


def of_expr(e: Expr, values: Mapping[Fluent, RationalPoly],
            auxiliary: Callable[[str, list[RationalPoly]], RationalPoly] | None = None) -> RationalPoly:
    """A task expression over the fluents ``values``. Operators that are not
    polynomial (division by a variable, square root) go to ``auxiliary``,
    which stands for them by a new variable; without it they are a ValueError."""
    if isinstance(e, Fluent):
        return values[e]
    if not fluents_of(e):
        e = simplify(e)
        return constant(e.value if isinstance(e, Num) else Fraction(evaluate_expr(e, {})))
    args = [of_expr(a, values, auxiliary) for a in e.args]
    if e.op in ("+", "-", "neg"):
        out: RationalPoly = {}
        for i, a in enumerate(args):
            negative = e.op == "neg" or (e.op == "-" and (i > 0 or len(args) == 1))
            out = add(out, a, Fraction(-1 if negative else 1))
        return out
    if e.op == "*":
        out = constant(1)
        for a in args:
            out = mul(out, a)
        return out
    if len(args) == 2 and not variables(args[1]):
        k = args[1].get(ONE, Fraction(0))
        if e.op == "/" and k:
            return scale(args[0], 1 / k)
        if e.op == "^" and k.denominator == 1 and k >= 0:
            return power(args[0], int(k))
    if auxiliary is None:
        raise ValueError(f"not a polynomial: {e}")
    return auxiliary(e.op, args)


def of_flow(flow, t: RationalPoly, values: Mapping[Fluent, RationalPoly]) -> RationalPoly:
    """A closed-form flow (``casplan.task.dynamics``: coefficients of t**0, t**1,
    ... over the start values) at the time ``t``."""
    out: RationalPoly = {}
    for coeff in reversed(flow):
        out = add(mul(out, t), of_expr(coeff, values))
    return out
