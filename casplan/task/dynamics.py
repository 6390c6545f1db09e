"""Closed-form flows: the exact value of every fluent within one step.

Within a step the set of active sources is fixed, so the numeric fluents follow
the ODE system x' = sum of the active rates. When that system is triangular
(no fluent's rate depends, directly or through others, on the fluent itself)
and every rate is a polynomial, each fluent is a polynomial in the time t since
the step began, whose coefficients are expressions in the fluents' values at
the start of the step: x(t) = x(0) + integral of its rate. That polynomial is
exact, so an encoding built on it has no discretisation error. Two more
cases have exact integrals with functions that only the numerical method
evaluates: sin, cos and exp of arguments linear in t (``antiderivative``), and
rates affine in their own fluent, x' = c0 + c1*x (``affine_antiderivative``).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Iterable, Mapping

from ..expr import ZERO, DurationVar, Expr, Fluent, Num, Op, degree, fluents_of, simplify
from .model import Rate

# A polynomial in the elapsed time t: the coefficients of t**0, t**1, ...,
# expressions in the fluents' values at the start of the step
ExprPoly = tuple[Expr, ...]


def _trim(p: list[Expr]) -> ExprPoly:
    out = [simplify(c) for c in p]
    while out and out[-1] == ZERO:
        out.pop()
    return tuple(out)


def _add(p: ExprPoly, q: ExprPoly) -> ExprPoly:
    n = max(len(p), len(q))
    return _trim([Op("+", tuple(x[i] for x in (p, q) if i < len(x))) for i in range(n)])


def _scale(p: ExprPoly, k: Expr) -> ExprPoly:
    return _trim([Op("*", (k, c)) for c in p])


def _mul(p: ExprPoly, q: ExprPoly) -> ExprPoly:
    if not p or not q:
        return ()
    terms: list[list[Expr]] = [[] for _ in range(len(p) + len(q) - 1)]
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            terms[i + j].append(Op("*", (a, b)))
    return _trim([Op("+", tuple(t)) for t in terms])


def _integrate(p: ExprPoly) -> ExprPoly:
    """The antiderivative that is 0 at t = 0."""
    return _trim([ZERO] + [Op("*", (Num(Fraction(1, i + 1)), c)) for i, c in enumerate(p)])


def _constant(p: ExprPoly) -> Expr | None:
    if len(p) > 1:
        return None
    return p[0] if p else ZERO


def _as_poly(expr: Expr, flows: Mapping[Fluent, ExprPoly]) -> ExprPoly | None:
    """``expr`` along the flows as a polynomial in t, or None if it is not one."""
    if isinstance(expr, (Num, DurationVar)):
        return _trim([expr])
    if isinstance(expr, Fluent):
        return flows.get(expr, (expr,))
    parts = [_as_poly(a, flows) for a in expr.args]
    if any(p is None for p in parts):
        return None
    op = expr.op
    if op == "+":
        out: ExprPoly = ()
        for p in parts:
            out = _add(out, p)
        return out
    if op == "neg":
        return _scale(parts[0], Num(Fraction(-1)))
    if op == "-":
        out = parts[0]
        for p in parts[1:]:
            out = _add(out, _scale(p, Num(Fraction(-1))))
        return out
    if op == "*":
        out = (Num(Fraction(1)),)
        for p in parts:
            out = _mul(out, p)
        return out
    if op == "/":
        divisor = _constant(parts[1])
        if divisor is None:
            return None
        return _scale(parts[0], Op("/", (Num(Fraction(1)), divisor)))
    if op == "^":
        exponent = _constant(parts[1])
        if _constant(parts[0]) is not None:
            return None if exponent is None else _trim([Op("^", (_constant(parts[0]), exponent))])
        exponent = simplify(exponent) if exponent is not None else None
        if not (isinstance(exponent, Num) and exponent.value.denominator == 1 and exponent.value >= 0):
            return None
        out = (Num(Fraction(1)),)
        for _ in range(int(exponent.value)):
            out = _mul(out, parts[0])
        return out
    args = [_constant(p) for p in parts]
    if any(a is None for a in args):
        return None
    return _trim([Op(op, tuple(args))])


def total_rates(rates: Iterable[Rate]) -> dict[Fluent, Expr]:
    """The derivative of each fluent when the given rates (of the active sources) apply."""
    per_fluent: dict[Fluent, list[Expr]] = {}
    for r in rates:
        per_fluent.setdefault(r.fluent, []).append(r.rate)
    return {f: simplify(Op("+", tuple(rs))) for f, rs in per_fluent.items()}


def closed_form(rates: Mapping[Fluent, Expr]) -> dict[Fluent, ExprPoly] | None:
    """The polynomial flow of every changing fluent for the given total rates,
    or None when the system is not triangular-polynomial (then it has to be
    integrated numerically or discretised)."""
    changing = set(rates)
    order: list[Fluent] = []
    state: dict[Fluent, int] = {}          # 1 = being visited, 2 = done

    def visit(f: Fluent) -> bool:
        if state.get(f) == 2:
            return True
        if state.get(f) == 1:
            return False                    # a cycle: f's rate depends on f
        state[f] = 1
        for g in fluents_of(rates[f]) & changing:
            if not visit(g):
                return False
        state[f] = 2
        order.append(f)
        return True

    if not all(visit(f) for f in sorted(changing, key=str)):
        return None
    flows: dict[Fluent, ExprPoly] = {}
    for f in order:
        rate = _as_poly(rates[f], flows)
        if rate is None:
            return None
        flows[f] = _add((f,), _integrate(rate))
    return flows


def integral(rate: Expr, flows: Mapping[Fluent, ExprPoly]) -> ExprPoly | None:
    """The integral from 0 to t of ``rate`` along ``flows``: what one source with
    that rate contributes to its fluent within a step (None if not a polynomial)."""
    p = _as_poly(rate, flows)
    return None if p is None else _integrate(p)


def evaluate_poly(p: ExprPoly, t: Expr) -> Expr:
    """The flow's value at time ``t`` (an expression, e.g. the step's duration)."""
    terms = [c if i == 0 else Op("*", (c, Op("^", (t, Num(Fraction(i)))))) for i, c in enumerate(p)]
    return simplify(Op("+", tuple(terms))) if terms else ZERO


# --------------------------------------------------------------------------
# integrals with sin, cos and exp

TIME = Fluent("#t")          # the elapsed time in an antiderivative

# A rate along polynomial flows as a polynomial in t plus waves: k * f(a + b*t)
# for f in sin, cos, exp, with k, a, b expressions in the start values
Wave = tuple[Expr, str, Expr, Expr]
Series = tuple[ExprPoly, tuple[Wave, ...]]
WAVES = ("sin", "cos", "exp")


def antiderivative(rate: Expr, flows: Mapping[Fluent, ExprPoly]) -> Expr | None:
    """The integral from 0 to ``TIME`` of ``rate`` along ``flows``, exact, when
    the rate is a polynomial in t plus constant multiples of sin, cos or exp of
    arguments linear in t (a heading that turns at a constant rate, a decay
    read off a clock); None otherwise. The integral of a wave is written with
    sinc and exprel, so that a turn rate of 0 needs no case of its own:
    int_0^t cos(a + b s) ds = t cos(a + b t/2) sinc(b t/2), sin alike, and
    int_0^t exp(a + b s) ds = t exp(a) exprel(b t)."""
    series = _series(rate, flows)
    if series is None:
        return None
    poly, waves = series
    terms = [evaluate_poly(_integrate(poly), TIME)]
    for k, f, a, b in waves:
        if f == "exp":
            shape = Op("*", (Op("exp", (a,)), Op("exprel", (Op("*", (b, TIME)),))))
        else:
            half = Op("*", (Num(Fraction(1, 2)), b, TIME))
            shape = Op("*", (Op(f, (Op("+", (a, half)),)), Op("sinc", (half,))))
        terms.append(Op("*", (k, TIME, shape)))
    return simplify(Op("+", tuple(terms)))


def _series(expr: Expr, flows: Mapping[Fluent, ExprPoly]) -> Series | None:
    """``expr`` along the flows as a Series, or None if it is not one."""
    if not (isinstance(expr, Op) and expr.op in ("+", "-", "neg", "*", "/") + WAVES):
        p = _as_poly(expr, flows)
        return None if p is None else (p, ())
    parts = [_series(a, flows) for a in expr.args]
    if any(p is None for p in parts):
        return None
    op = expr.op
    if op in WAVES:
        ((p, waves),) = parts
        if waves or len(p) > 2:
            return None
        if len(p) <= 1:
            return _trim([Op(op, (_constant(p),))]), ()
        return (), ((Num(Fraction(1)), op, p[0], p[1]),)
    if op == "*":
        out: Series = ((Num(Fraction(1)),), ())
        for p in parts:
            if _scalar(out) is not None:
                out = _scale_series(p, _scalar(out))
            elif _scalar(p) is not None:
                out = _scale_series(out, _scalar(p))
            elif not out[1] and not p[1]:
                out = _mul(out[0], p[0]), ()
            else:
                return None          # a wave times t, or two waves
        return out
    if op == "/":
        divisor = _scalar(parts[1])
        if divisor is None:
            return None
        return _scale_series(parts[0], Op("/", (Num(Fraction(1)), divisor)))
    signs = [-1 if op == "neg" or (op == "-" and (i > 0 or len(parts) == 1)) else 1
             for i in range(len(parts))]
    poly: ExprPoly = ()
    waves: tuple[Wave, ...] = ()
    for sign, p in zip(signs, parts):
        p = _scale_series(p, Num(Fraction(sign))) if sign < 0 else p
        poly, waves = _add(poly, p[0]), waves + p[1]
    return poly, waves


def _scalar(series: Series) -> Expr | None:
    """The value of a series that does not change with t, or None."""
    poly, waves = series
    return None if waves else _constant(poly)


def _scale_series(series: Series, k: Expr) -> Series:
    poly, waves = series
    return _scale(poly, k), tuple((simplify(Op("*", (k, c))), f, a, b) for c, f, a, b in waves)


# --------------------------------------------------------------------------
# flows whose rate is affine in their own fluent

def affine_rates(rates: Mapping[Fluent, Expr]) -> dict[Fluent, tuple[Expr, Expr]] | None:
    """``(c0, c1)`` of every changing fluent x whose total rate is c0 + c1*x,
    c0 and c1 reading no changing fluent (a room that warms towards its
    supply air at a rate set by its air flow), or None when some rate is not
    of that form (two fluents that drive each other, a rate in x^2)."""
    changing = set(rates)
    if any(fluents_of(rate) & changing - {f} for f, rate in rates.items()):
        return None     # the cheap test first: long rates are slow to take apart
    out = {}
    for f, rate in rates.items():
        form = _linear(rate, changing)     # reads no other changing fluent: tested above
        if form is None:
            return None
        out[f] = form[0], form[1].get(f, ZERO)
    return out


def affine_antiderivative(rate: Expr, rates: Mapping[Fluent, Expr]) -> Expr | None:
    """The integral from 0 to ``TIME`` of ``rate`` when every changing fluent
    follows x' = c0 + c1*x (``affine_rates``) and ``rate`` is k0 + sum k*x
    over them with k0, k constant in the step, exact; None otherwise. With
    d = c0 + c1*x(0), x(t) = x(0) + d t exprel(c1 t) and the integral of x
    is x(0) t + d t^2 exprel2(c1 t), so a coefficient c1 of 0 (a fan that is
    off) needs no case of its own. A rate that is x's whole rate (its only
    source) contributes x(t) - x(0) = d t exprel(c1 t): the same value
    (exprel(z) = 1 + z exprel2(z)) without the difference of terms that
    cancel as c1 t grows, which interval bounds could not see through."""
    affine = affine_rates(rates)
    form = _linear(rate, set(rates))
    if affine is None or form is None:
        return None
    k0, ks = form
    if len(ks) == 1 and (k0, *ks.values()) == affine[next(iter(ks))]:
        f = next(iter(ks))
        return simplify(Op("*", (_drift(f, *affine[f]), TIME, _shape("exprel", affine[f][1]))))
    terms = [Op("*", (k0, TIME))]
    for f, k in ks.items():
        drift = _drift(f, *affine[f])
        shape = _shape("exprel2", affine[f][1])
        terms.append(Op("*", (k, Op("+", (Op("*", (f, TIME)), Op("*", (drift, TIME, TIME, shape)))))))
    return simplify(Op("+", tuple(terms)))


def _drift(f: Fluent, c0: Expr, c1: Expr) -> Expr:
    """The rate of ``f`` at the start of the step: c0 + c1 * f."""
    return Op("+", (c0, Op("*", (c1, f))))


def _shape(function: str, c1: Expr) -> Expr:
    """exprel or exprel2 of c1 * TIME."""
    return Op(function, (Op("*", (c1, TIME)),))


def _linear(expr: Expr, changing: set[Fluent]) -> tuple[Expr, dict[Fluent, Expr]] | None:
    """``expr`` as k0 + sum k*x over the fluents x in ``changing`` that it reads,
    k0 and k reading none of them; None if it is not of that form. The
    degree comes first: expanding a high power of a long expression into
    coefficients only to find it is not linear (or not a polynomial) can
    take minutes."""
    order = degree(expr, changing.__contains__)
    if order is None or order > 1:
        return None
    coefficients = {}
    for f in sorted(fluents_of(expr) & changing, key=str):
        p = _as_poly(expr, {f: (ZERO, Num(Fraction(1)))})
        if p is None or len(p) > 2 or (len(p) == 2 and fluents_of(p[1]) & changing):
            return None
        if len(p) == 2:
            coefficients[f] = p[1]
    k0 = _as_poly(expr, {f: () for f in changing})
    if k0 is None or len(k0) > 1:
        return None
    return (k0[0] if k0 else ZERO), coefficients
