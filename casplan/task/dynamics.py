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
linear rates with constant coefficients whose fluents drive only themselves
or turn in pairs, x' = c0 + c1*x or a velocity that rotates
(``linear_antiderivative``).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Iterable, Mapping, NamedTuple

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
# flows whose rates are linear with coefficients constant in the step

class LinearFlows(NamedTuple):
    """The closed forms of fluents that follow x' = A x + c with A and c
    constant in the step (``linear_flows``)."""
    values: dict[Fluent, Expr]      # each fluent at TIME, over the values at the start
    turn: Fraction                  # the fastest turn rate |b| of a rotating pair, or 0


# linear rates: k0 and the coefficients k (none of them 0) of the fluents they read
Forms = Mapping[Fluent, tuple[Expr, dict[Fluent, Expr]]]


def linear_flows(rates: Mapping[Fluent, Expr]) -> LinearFlows | None:
    """The exact flows of the changing fluents when their rates are linear in
    them with coefficients that read none of them, and the fluents fall into
    blocks that read only themselves, of two kinds; None otherwise:

    - x' = c0 + c1*x (a room that warms towards its supply air at a rate set
      by its air flow): with d = c0 + c1*x(0), x(t) = x(0) + d t exprel(c1 t)
      and its integral x(0) t + d t^2 exprel2(c1 t), so that a coefficient c1
      of 0 (a fan that is off) needs no case of its own;
    - p' = a p + b q, q' = -b p + a q with numbers a and b (a velocity that
      turns at the constant rate b while it grows or decays at rate a):
      p(t) = e^(at) (p(0) cos bt + q(0) sin bt), q(t) = e^(at) (q(0) cos bt -
      p(0) sin bt), integrated as ``_turning_integrals`` says.

    Fluents that no changing fluent's rate reads and whose own rate reads
    only block fluents (the position of a robot whose velocity turns) are
    their start value plus the integral of their rate. Sources that cancel
    (steering left and right at once) are added up first: their
    coefficients are 0."""
    changing = set(rates)
    reads = {f: fluents_of(rate) & changing for f, rate in rates.items()}
    read = set().union(*(r - {f} for f, r in reads.items()))
    if any(len(reads[f] - {f}) > 1 for f in read):
        return None     # the cheap test first: long rates are slow to take apart
    forms = _forms(rates, changing)
    if forms is None:
        return None
    blocks = {f: form for f, form in forms.items() if f in read or f in form[1]}
    solved = _blocks(blocks)
    if solved is None:
        return None
    values, integrals, turn = solved
    for f, (k0, ks) in forms.items():
        if f not in blocks:
            if not ks.keys() <= blocks.keys():
                return None
            values[f] = simplify(Op("+", (f, _integral(k0, ks, integrals))))
    return LinearFlows(values, turn)


def linear_antiderivative(rate: Expr, rates: Mapping[Fluent, Expr]) -> Expr | None:
    """The integral from 0 to ``TIME`` of ``rate`` when the changing fluents
    it reads are blocks of ``linear_flows`` (``rates``, theirs) and ``rate``
    is k0 + sum k*x over them with k0, k constant in the step, exact; None
    otherwise. A rate that is a one-fluent block's whole rate (its only
    source) contributes x(t) - x(0) = d t exprel(c1 t): the same value
    (exprel(z) = 1 + z exprel2(z)) without the difference of terms that
    cancel as c1 t grows, which interval bounds could not see through."""
    changing = set(rates)
    form, forms = _form(rate, changing), _forms(rates, changing)
    solved = _blocks(forms) if form is not None and forms is not None else None
    if solved is None:
        return None
    k0, ks = form
    if len(ks) == 1:
        (f, k), = ks.items()
        c0, own = forms[f]
        if own.keys() <= {f} and (k0, k) == (c0, own.get(f, ZERO)):
            return simplify(Op("*", (_drift(f, c0, k), TIME, _shape("exprel", k))))
    return simplify(_integral(k0, ks, solved[1]))


def _forms(rates: Mapping[Fluent, Expr], changing: set[Fluent]) -> dict | None:
    """The linear forms (``Forms``) of ``rates``, or None if one has none."""
    out = {}
    for f, rate in rates.items():
        out[f] = _form(rate, changing)
        if out[f] is None:
            return None
    return out


def _form(expr: Expr, changing: set[Fluent]) -> tuple[Expr, dict[Fluent, Expr]] | None:
    """``expr`` as k0 + sum k*x over the ``changing`` fluents, no k of 0
    (``_linear``), or None."""
    form = _linear(expr, changing)
    return None if form is None else (form[0], {g: k for g, k in form[1].items() if k != ZERO})


def _integral(k0: Expr, ks: Mapping[Fluent, Expr], integrals: Mapping[Fluent, Expr]) -> Expr:
    """The integral of k0 + sum k*x from 0 to TIME, from those of the x."""
    return Op("+", (Op("*", (k0, TIME)), *(Op("*", (k, integrals[g])) for g, k in ks.items())))


def _blocks(forms: Forms) -> tuple[dict[Fluent, Expr], dict[Fluent, Expr], Fraction] | None:
    """Values and integrals at TIME of the fluents of ``forms`` when they fall
    into the blocks of ``linear_flows``, and the fastest turn rate; None
    where they do not."""
    values: dict[Fluent, Expr] = {}
    integrals: dict[Fluent, Expr] = {}
    turn = Fraction(0)
    for f, (c0, ks) in forms.items():
        if f in values:
            continue
        if ks.keys() <= {f}:
            c1 = ks.get(f, ZERO)
            drift = _drift(f, c0, c1)
            values[f] = simplify(Op("+", (f, Op("*", (drift, TIME, _shape("exprel", c1))))))
            integrals[f] = simplify(Op("+", (Op("*", (f, TIME)),
                                             Op("*", (drift, TIME, TIME, _shape("exprel2", c1))))))
            continue
        pair = _pair(f, forms)
        if pair is None:
            return None
        q, a, b = pair
        values.update(_turning_values(f, q, a, b))
        integrals.update(_turning_integrals(f, q, a, b))
        turn = max(turn, abs(b))
    return values, integrals, turn


def _pair(p: Fluent, forms: Forms) -> tuple[Fluent, Fraction, Fraction] | None:
    """``(q, a, b)`` when p' = a p + b q and q' = -b p + a q, a and b numbers
    and b not 0, with no constant terms; None otherwise."""
    c0, ks = forms[p]
    others = ks.keys() - {p}
    if len(others) != 1 or c0 != ZERO:
        return None
    (q,) = others
    d0, ls = forms[q]
    if d0 != ZERO or ls.keys() - {q} != {p}:
        return None
    a, b, a2, minus_b = (ks.get(p, ZERO), ks[q], ls.get(q, ZERO), ls[p])
    if not all(isinstance(k, Num) for k in (a, b, a2, minus_b)):
        return None
    if a.value != a2.value or b.value != -minus_b.value:
        return None
    return q, a.value, b.value


def _turning_values(p: Fluent, q: Fluent, a: Fraction, b: Fraction) -> dict[Fluent, Expr]:
    """p and q at TIME: their start values turned by bt and scaled by e^(at)."""
    grow, cos, sin = _waves(a, b)
    return {p: simplify(Op("*", (grow, Op("+", (Op("*", (p, cos)), Op("*", (q, sin))))))),
            q: simplify(Op("*", (grow, Op("-", (Op("*", (q, cos)), Op("*", (p, sin)))))))}


def _turning_integrals(p: Fluent, q: Fluent, a: Fraction, b: Fraction) -> dict[Fluent, Expr]:
    """With C and S the integrals of e^(as) cos bs and e^(as) sin bs from 0
    to t, those of p and q are p(0) C + q(0) S and q(0) C - p(0) S. For
    a = 0, C = sin(bt)/b and S = (1 - cos bt)/b; otherwise C = (e^(at)
    (a cos bt + b sin bt) - a)/(a^2 + b^2) and S = (e^(at) (a sin bt -
    b cos bt) + b)/(a^2 + b^2). Both are bounded where the flow is, which
    interval bounds need (t sinc would grow with t)."""
    grow, cos, sin = _waves(a, b)
    if a == 0:
        c = Op("*", (Num(1 / b), sin))
        s = Op("*", (Num(1 / b), Op("-", (Num(Fraction(1)), cos))))
    else:
        norm = Num(1 / (a * a + b * b))
        c = Op("*", (norm, Op("-", (Op("*", (grow, Op("+", (Op("*", (Num(a), cos)),
                                                           Op("*", (Num(b), sin)))))), Num(a)))))
        s = Op("*", (norm, Op("+", (Op("*", (grow, Op("-", (Op("*", (Num(a), sin)),
                                                           Op("*", (Num(b), cos)))))), Num(b)))))
    return {p: simplify(Op("+", (Op("*", (p, c)), Op("*", (q, s))))),
            q: simplify(Op("-", (Op("*", (q, c)), Op("*", (p, s)))))}


def _waves(a: Fraction, b: Fraction) -> tuple[Expr, Expr, Expr]:
    """e^(a TIME), cos(b TIME) and sin(b TIME)."""
    bt = Op("*", (Num(b), TIME))
    grow = Op("exp", (Op("*", (Num(a), TIME)),)) if a else Num(Fraction(1))
    return grow, Op("cos", (bt,)), Op("sin", (bt,))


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
