"""Interval arithmetic on a residual: a cheap proof that it has no solution,
and of which of its constraints.

When the numerical method (casplan/solve/numeric.py) fails, nothing is
proven, and the nogood forbids the whole assignment; a descent that fails
costs a hundred times an evaluation. Most of the assignments that fail are
hopeless for a plain reason (a speed that starts at 0 with nothing to raise
it stays 0 through every sub-step, so no distance comes of it), which bounds
show: bounds on the free variables from their linear constraints, then on
each defined variable, in the order in which the numerical method computes
them, from the bounds of what it reads. A constraint whose bounds exclude it
is false everywhere, and the reasons of the constraints that its bounds came
from are a conflict: mostly a few steps of the plan, not all of them, so the
search learns to avoid what caused it. Every operation rounds outward, so a
refutation holds for the real numbers.

The end times ``tend(k)`` are bounded only by each other, and bounds on a
duration ``tend(k) - tend(j)`` from theirs would be useless; so the end times
are written as sums of the durations between them (each bounded by the
separation from below, by the sub-steps' length times their number from
above, where it has discretised flows) before any bound is taken.
"""
from __future__ import annotations

import math
from fractions import Fraction

from ..expr import INTERNAL
from . import polynomial as P
from .numeric import definition_order, end_times
from .polynomial import RationalPoly
from .system import EQ, LE

INF = math.inf
Interval = tuple[float, float]
EVERYTHING: Interval = (-INF, INF)
ROUNDS = 8              # of the linear bounds on the free variables


def refute(constraints) -> int | None:
    """The reasons of constraints of a residual (``(poly, op, reasons,
    defines)``) that cannot hold together, or None where the bounds find none."""
    order = definition_order(constraints)
    if order is None:
        return None
    why: dict[str, int] = {}
    for _, _, reasons, defines in constraints:
        if defines is not None:
            why[defines] = reasons
    defined = {x for x, _ in order}
    checks = [(p, op, reasons) for p, op, reasons, defines in constraints if defines is None]
    bounds = _Bounds(end_times(x for p, *_ in constraints for x in P.variables(p)
                               if x not in defined), _integrals(order))
    free = [c for c in checks if P.degree(c[0]) <= 1 and not P.variables(c[0]) & defined]
    linear = [(bounds.in_durations(p), op, reasons) for p, op, reasons in free]
    found = bounds.linear(linear)
    if found is not None:
        return found
    # a linear check narrows its variables once the last defined one it reads has bounds
    position = {x: i for i, (x, _) in enumerate(order)}
    narrowing: dict[str, list] = {}
    for c in checks:
        names = P.variables(c[0]) & defined
        if names and P.degree(c[0]) == 1:
            narrowing.setdefault(max(names, key=position.get), []).append(c)

    bounds.add_end_times()
    for c in free:                  # on the end times themselves, tighter than their sums
        if not P.variables(c[0]) & bounds.ends.keys():
            continue
        found = bounds.narrow(c)
        if found is not None:
            return found
    for x, p in order:
        called = P.called(x)
        if called:
            value, reasons = _call(called[0], bounds.get(called[1])), bounds.why(called[1])
        else:
            value, reasons = _definition(x, p, bounds)
            reasons |= why.get(x, 0)
        if value is None:
            return reasons
        bounds.set(x, value, reasons)
        for c in narrowing.get(x, ()):
            found = bounds.narrow(c)
            if found is not None:
                return found
    conflicts = []
    for p, op, reasons in checks:
        if not _possible(bounds.poly(p), op):
            conflicts.append(reasons | bounds.why_all(p))
        elif any(n > 1 or len(mono) > 1 for mono in p for x, n in mono if x in bounds.ends):
            q = bounds.over_durations(p)
            if not _possible(bounds.poly(q), op):
                conflicts.append(reasons | bounds.why_all(q))
    return min(conflicts, key=int.bit_count, default=None)


class _Bounds:
    """An interval for each variable with the reasons it came from (a
    variable without one is unbounded, for no reason). The free end times
    ``ends`` (in order) are sums of durations: ``tend`` number j is
    ``dt(0) + ... + dt(j)``, and a term linear in them is bounded through
    the durations (``poly``)."""

    def __init__(self, ends: list[str], integrals: dict[str, tuple[str, Fraction, int]]) -> None:
        self.values: dict[str, Interval] = {}
        # each exprel2 call -> the exprel of the same argument, which the
        # lower form of a polynomial holds (``_lowered``); bounded as a shape too
        self.lower = {x: f"call(exprel,{t}*{c})" for x, (t, c, k) in integrals.items() if k == 2}
        self.integrals = {**integrals, **{self.lower[x]: (integrals[x][0], integrals[x][1], 1)
                                          for x in self.lower}}
        self.reasons: dict[str, int] = {}
        self.ends = {x: j for j, x in enumerate(ends)}
        self.names = ends
        self.durations = [f"dt({j})" for j in range(len(ends))]

    def get(self, x: str) -> Interval:
        return self.values.get(x, EVERYTHING)

    def why(self, x: str) -> int:
        return self.reasons.get(x, 0)

    def why_all(self, p: RationalPoly) -> int:
        out = 0
        for x in P.variables(p):
            out |= self.reasons.get(x, 0)
        return out

    def set(self, x: str, value: Interval, reasons: int) -> None:
        self.values[x] = value
        self.reasons[x] = reasons

    def in_durations(self, p: RationalPoly) -> RationalPoly:
        """A linear ``p`` over the durations in place of the end times."""
        out: RationalPoly = {}
        weights = [Fraction(0)] * len(self.durations)
        for mono, c in p.items():
            j = self.ends.get(mono[0][0]) if mono else None
            if j is None:
                out[mono] = c
            else:
                weights[j] += c
        total = Fraction(0)
        for j in reversed(range(len(weights))):     # dt(i) is in every end time from i on
            total += weights[j]
            if total:
                out[((self.durations[j], 1),)] = total
        return out

    def over_durations(self, p: RationalPoly) -> RationalPoly:
        """``p`` with each end time written as the sum of the durations up
        to it: a product of end times (a distance (t2 - t1)^2 / 2 covered
        from rest in step 2) is bounded through the durations then, where
        the end times' own bounds (0 to the horizon's end) say nothing."""
        sums = {x: P.linear({self.durations[i]: Fraction(1) for i in range(j + 1)})
                for x, j in self.ends.items()}
        return P.substitute_all(p, sums)

    def add_end_times(self) -> None:
        """Bounds of the end times from the durations', for terms that are not
        linear in them."""
        lo = hi = 0.0
        reasons = 0
        for x, j in self.ends.items():
            d = self.get(self.durations[j])
            lo, hi = _down(lo + d[0]), _up(hi + d[1])
            reasons |= self.why(self.durations[j])
            self.set(x, (lo, hi), reasons)

    def poly(self, p: RationalPoly, skip: str | None = None) -> Interval:
        """The bounds of ``p`` (without its terms in ``skip``), and where it
        holds t^2 exprel2(c t), also those of ``p`` with it written as
        (t exprel(c t) - t) / c (``_lowered``): both hold, so the tighter
        ends of the two do."""
        value = self._poly(p, skip)
        lowered = self._lowered(p)
        if lowered is not None:
            other = self._poly(lowered, skip)
            tighter = max(value[0], other[0]), min(value[1], other[1])
            if tighter[0] <= tighter[1]:
                value = tighter
        return value

    def _lowered(self, p: RationalPoly) -> RationalPoly | None:
        """``p`` with each t^k exprel2(c t) (k >= 2) written as t^(k-2) times
        (t exprel(c t) - t) / c, or None where it has none. A distance
        covered while braking, v0 t + (-k v0) t^2 exprel2(-k t), has terms
        that grow without bound apart, and together are v0 t exprel(-k t),
        which tends to v0 / k: bounds see that only in the lower form."""
        if not self.lower:
            return None
        out: RationalPoly | None = None
        for mono, c in p.items():
            call = next((x for x, n in mono if n == 1 and x in self.lower), None)
            if call is None:
                continue
            t, rate, _ = self.integrals[call]
            powers = dict(mono)
            if powers.get(t, 0) < 2:
                continue
            del powers[call]
            powers[t] -= 1
            # c t^k exprel2 = (c / rate) t^(k-1) exprel - (c / rate) t^(k-1)
            linear = tuple(sorted(powers.items()))
            shaped = tuple(sorted({**powers, self.lower[call]: 1}.items()))
            change = {mono: -c, shaped: c / rate, linear: -c / rate}
            out = P.add(p if out is None else out, change)
        return out

    def _poly(self, p: RationalPoly, skip: str | None = None) -> Interval:
        """The bounds of ``p`` (without its terms in ``skip``). The terms
        linear in one end time are gathered by what else they hold (their
        rest), and each rest's linear form in the end times is bounded
        through the durations: (tend(1) - tend(0)) * x is dt(1) * x."""
        lo = hi = 0.0
        ends, values, integrals = self.ends, self.values, self.integrals
        linear: dict[tuple, dict[int, Fraction]] = {}
        shaped: dict[str, RationalPoly] = {}      # integral -> its cofactor
        for mono, c in p.items():
            end = integral = None
            for item in mono:
                if item[0] == skip:
                    break
                if item[0] in ends:
                    end = item if end is None else ()
                elif item[0] in integrals and item[1] == 1:
                    integral = item[0]
            else:
                rest = self._cofactor(mono, integral) if integral else None
                if rest is not None:
                    cofactor = shaped.setdefault(integral, {})
                    cofactor[rest] = cofactor[rest] + c if rest in cofactor else c
                    continue
                if end and end[1] == 1:
                    rest = tuple(item for item in mono if item is not end)
                    weights = linear.setdefault(rest, {})
                    j = ends[end[0]]
                    weights[j] = weights[j] + c if j in weights else c
                    continue
                term = _constant(c)
                for x, n in mono:
                    term = _mul(term, _power(values.get(x, EVERYTHING), n))
                lo, hi = _down(lo + term[0]), _up(hi + term[1])
        for integral, cofactor in shaped.items():
            t, c, k = integrals[integral]
            term = _mul(_integral_bounds(k, c, self.get(t)), self.poly(cofactor))
            lo, hi = _down(lo + term[0]), _up(hi + term[1])
        for rest, weights in linear.items():
            form = self._form(weights)
            direct = 0.0, 0.0           # the end times' own bounds may be tighter
            for j, c in weights.items():
                term = _mul(_constant(c), values.get(self.names[j], EVERYTHING))
                direct = _down(direct[0] + term[0]), _up(direct[1] + term[1])
            form = max(form[0], direct[0]), min(form[1], direct[1])
            for x, n in rest:
                form = _mul(form, _power(values.get(x, EVERYTHING), n))
            lo, hi = _down(lo + form[0]), _up(hi + form[1])
        return lo, hi

    def _cofactor(self, mono: tuple, call: str) -> tuple | None:
        """``mono`` over t^k exprel_k(c t) (exprel, k = 1, or exprel2 with
        n >= 2, of ``call``), which is bounded as one function of t
        (``_integral_bounds``); None where t's power is below k. The terms
        with one such factor are bounded as it times the sum of their
        cofactors: a temperature's change over a step is the lag's shape
        times the room's distance from the supply air, which holds its
        sign, while its terms apart do not."""
        t, _, k = self.integrals[call]
        powers = dict(mono)
        if powers.get(t, 0) < k:
            return None
        powers[t] -= k
        del powers[call]
        return tuple((x, powers[x]) for x, _ in mono if powers.get(x))

    def _form(self, weights: dict[int, Fraction]) -> Interval:
        """The bounds of the sum of ``weights[j]`` times end time j: each
        duration i weighs the sum of the weights from i on (mostly one
        duration, as a step's length is tend(j) - tend(j - 1))."""
        lo = hi = 0.0
        total = None
        ordered = sorted(weights, reverse=True)
        for k, j in enumerate(ordered):
            w = weights[j]
            if total is None:
                total = w
            elif w.numerator == -total.numerator and w.denominator == total.denominator:
                total = None                       # the weights from j on cancel
                continue
            else:
                total = total + w
            c = _constant(total)
            for i in range(ordered[k + 1] + 1 if k + 1 < len(ordered) else 0, j + 1):
                d = _mul(c, self.values.get(self.durations[i], EVERYTHING))
                lo, hi = _down(lo + d[0]), _up(hi + d[1])
        return lo, hi

    def narrow(self, constraint) -> int | None:
        """Tighten the bounds of each variable of the linear ``constraint``
        by the others'; the reasons of a conflict if it leaves none."""
        p, op, reasons = constraint
        for mono, c in p.items():
            if not mono:
                continue
            x = mono[0][0]
            rest = self.poly(p, skip=x)            # c*x + rest op 0
            target = ((-INF, -rest[0]) if op == LE else (-rest[1], -rest[0]) if op == EQ
                      else (-rest[1], INF))
            value = _divide(target, _constant(c))
            old = self.get(x)
            lo, hi = max(old[0], value[0]), min(old[1], value[1])
            if (lo, hi) == old:
                continue
            why = reasons | self.why_all(p)
            if lo > hi:
                return why
            self.set(x, (lo, hi), why)
        return None

    def linear(self, constraints) -> int | None:
        """Bounds of the free variables from their linear constraints, tightened
        a few rounds; the reasons of a conflict if there is one."""
        for _ in range(ROUNDS):
            before = dict(self.values)
            for c in constraints:
                found = self.narrow(c)
                if found is not None:
                    return found
            if before == self.values:
                break
        return None


def _integrals(order: list[tuple[str, RationalPoly]]) -> dict[str, tuple[str, Fraction, int]]:
    """The calls of exprel and exprel2 of an argument defined as ``c * t`` (c a
    number other than 0), by the call's variable: (t, c, k) with k = 1 for
    exprel and 2 for exprel2, the power of t that the closed forms of
    casplan/task/dynamics.py multiply it by."""
    definitions = dict(order)
    out = {}
    for x, _ in order:
        called = P.called(x)
        if called is None or called[0] not in ("exprel", "exprel2"):
            continue
        w = called[1]
        p = definitions.get(w, {})
        a = p.get(((w, 1),))
        rest = [(mono, b) for mono, b in p.items() if mono != ((w, 1),)]
        if a is None or len(rest) != 1 or len(rest[0][0]) != 1 or rest[0][0][0][1] != 1:
            continue
        (mono, b), = rest
        out[x] = mono[0][0], -b / a, 1 if called[0] == "exprel" else 2
    return out


def _integral_bounds(k: int, c: Fraction, t: Interval) -> Interval:
    """Bounds of g(t) = t^k exprel_k(c t) on the interval ``t``, as one
    function of t (bounding t and exprel(c t) apart loses their dependency:
    t exprel(-t) reaches 1 on [0, 10], their bounds' product 10).
    g(t) = t exprel(c t) = (e^{ct} - 1)/c is increasing on the reals (its
    derivative is e^{ct}); g(t) = t^2 exprel2(c t) = (e^{ct} - 1 - ct)/c^2 has
    the first as its derivative, so it falls to 0 at t = 0 and rises after.
    Either is bounded by its values at the ends, each from an interval
    around c t and the increasing exprel's bounds on it (``_point``)."""
    lo, hi = t
    if k == 1:
        return _point(k, c, lo)[0], _point(k, c, hi)[1]
    low, high = _point(k, c, lo), _point(k, c, hi)
    if lo >= 0:
        return low[0], high[1]
    if hi <= 0:
        return high[0], low[1]
    return 0.0, max(low[1], high[1])


def _point(k: int, c: Fraction, t: float) -> Interval:
    """Bounds of t^k exprel_k(c t) at one t, or their limit where t is
    infinite: (e^{ct} - 1)/c tends to -1/c where ct tends to -infinity and
    beyond any bound where it tends to infinity, as t^2 exprel2(c t) does
    at both ends."""
    if math.isinf(t):
        if k == 2:
            return INF, INF
        if (c > 0) == (t > 0):
            return t, t
        return _constant(-1 / c)
    z = _mul(_constant(c), (t, t))
    f = _increasing(INTERNAL["exprel" if k == 1 else "exprel2"], *z)
    return _mul(_power((t, t), k), f)


def _definition(x: str, p: RationalPoly, bounds: _Bounds) -> tuple[Interval | None, int]:
    """The bounds of ``x`` from its definition ``p = 0`` (as the numerical
    method solves it: linear in x, or x^2 + r), with the reasons of what it
    reads; None if no value satisfies it."""
    reasons = bounds.why_all(p)
    rest, linear, higher = P.by_power(p, x)
    square = higher.get(((x, 2),))
    if len(higher) > (square is not None):
        return EVERYTHING, reasons
    r = bounds.poly(rest)
    if square is not None:
        if linear:
            return EVERYTHING, reasons
        value = _divide((-r[1], -r[0]), _constant(square))       # x^2
        if value[1] < 0:
            return None, reasons
        root = _up(math.sqrt(value[1])) if value[1] < INF else INF
        return (-root, root), reasons
    return _divide((-r[1], -r[0]), bounds.poly(linear)), reasons


def _possible(value: Interval, op: str) -> bool:
    """Whether ``value op 0`` holds somewhere in the interval."""
    if op == EQ:
        return value[0] <= 0 <= value[1]
    return value[0] <= 0 if op == LE else value[1] >= 0


def _down(x: float) -> float:
    """The float below a rounded result; a sum or a product by 0 that is 0
    is exact (x + y rounds to 0 only where y = -x)."""
    return x if x == 0.0 else math.nextafter(x, -INF)


def _up(x: float) -> float:
    return x if x == 0.0 else math.nextafter(x, INF)


def _constant(c: Fraction) -> Interval:
    """An interval around the rational ``c`` (a point where it is a float)."""
    if c.denominator == 1 and abs(c.numerator) < 2 ** 53:
        f = float(c.numerator)
        return f, f
    try:
        f = float(c)
    except OverflowError:           # beyond the doubles: past the largest one
        f = INF if c > 0 else -INF
    return math.nextafter(f, -INF), math.nextafter(f, INF)


def _mul(a: Interval, b: Interval) -> Interval:
    """a * b; 0 times an unbounded end is 0, as the intervals hold real numbers
    only, and a product that underflows to 0 is moved out like any other."""
    a0, a1 = a
    b0, b1 = b
    if (a0 == 0.0 and a1 == 0.0) or (b0 == 0.0 and b1 == 0.0):
        return 0.0, 0.0
    lo, hi = INF, -INF
    for x in (a0, a1):
        for y in (b0, b1):
            if x == 0.0 or y == 0.0:
                lo, hi = min(lo, 0.0), max(hi, 0.0)
            else:
                p = x * y
                lo, hi = min(lo, math.nextafter(p, -INF)), max(hi, math.nextafter(p, INF))
    return lo, hi


def _power(a: Interval, n: int) -> Interval:
    if n == 1:
        return a
    lo, hi = a
    if n % 2 == 0:
        if lo >= 0:
            return _pow(lo, n, -INF), _pow(hi, n, INF)
        if hi <= 0:
            return _pow(hi, n, -INF), _pow(lo, n, INF)
        return 0.0, _pow(max(-lo, hi), n, INF)
    out = a
    for _ in range(n - 1):
        out = _mul(out, a)
    return out


def _pow(x: float, n: int, towards: float) -> float:
    """|x| ** n (n even), moved out towards ``towards`` (the power of 0 is
    exact, the others may underflow to 0), infinite where it overflows."""
    if x == 0.0:
        return 0.0
    try:
        return max(0.0, math.nextafter(abs(x) ** n, towards))
    except OverflowError:
        return INF


def _divide(a: Interval, b: Interval) -> Interval:
    """a / b; everything where b may be 0."""
    if b[0] <= 0 <= b[1]:
        return EVERYTHING
    return _mul(a, (_down(1 / b[1]), _up(1 / b[0])))


def _call(op: str, a: Interval) -> Interval | None:
    """Bounds of ``op`` (a call, casplan/solve/polynomial.py) on ``a``; None
    where it has no value. The library's exp and log are within an ulp, so
    their ends are moved out by two."""
    lo, hi = a
    if op in ("sin", "cos"):
        return _wave(op, lo, hi)
    if op == "exp":
        return max(0.0, _down(_down(math.exp(lo)))) if lo < 709 else _down(_down(math.exp(709.0))), \
            _up(_up(math.exp(hi))) if hi < 709 else INF
    if op == "log":
        if hi <= 0:
            return None
        return -INF if lo <= 0 else _down(_down(math.log(lo))), _up(_up(math.log(hi)))
    if op in ("exprel", "exprel2"):
        return _increasing(INTERNAL[op], lo, hi)
    if op == "sinc":
        return SINC_LEAST, 1.0
    return EVERYTHING


# sin and cos are within an ulp or so of their values; the multiples of pi/2
# where they peak are computed in floats, so a peak this close outside an
# argument's bounds counts as inside (relative to the argument's size)
WAVE_ERROR = 1e-12
LARGEST_ARGUMENT = 1e9       # beyond it, bounds of -1 and 1


def _wave(op: str, lo: float, hi: float) -> Interval:
    """Bounds of sin or cos on [lo, hi]: the values at the ends, moved out by
    WAVE_ERROR, or 1 (-1) where a peak (trough) lies in between. A step of
    bounded duration turns a heading through a bounded angle, so that the
    cosine of a turn of at most a quarter is not also taken to be -1."""
    if not (-LARGEST_ARGUMENT < lo and hi < LARGEST_ARGUMENT) or hi - lo >= 2 * math.pi:
        return -1.0, 1.0
    f = math.sin if op == "sin" else math.cos
    peak = math.pi / 2 if op == "sin" else 0.0          # troughs lie pi further on
    slack = WAVE_ERROR * max(1.0, abs(lo), abs(hi))
    ends = (f(lo), f(hi))
    low, high = max(-1.0, min(ends) - WAVE_ERROR), min(1.0, max(ends) + WAVE_ERROR)

    def between(at: float) -> bool:
        k = math.ceil((lo - slack - at) / (2 * math.pi))
        return at + 2 * math.pi * k <= hi + slack
    return (-1.0 if between(peak + math.pi) else low), (1.0 if between(peak) else high)


# sin(z)/z is least (-0.2172336282112...) at the first root of tan z = z, 4.4934...
SINC_LEAST = -0.21723362821123


# how far off exprel and exprel2 may be, relative (both are within a few ulps)
INTERNAL_ERROR = 1e-14


def _increasing(f, lo: float, hi: float) -> Interval:
    """Bounds of a positive increasing function ``f`` on [lo, hi] from its
    values at the ends, moved out by ``INTERNAL_ERROR``; beyond the range of
    doubles, the lower end is its value where it is in range."""
    low = 0.0 if lo == -INF else max(0.0, _down(f(min(lo, 700.0)) * (1 - INTERNAL_ERROR)))
    if hi == INF:
        return low, INF
    try:
        return low, _up(f(hi) * (1 + INTERNAL_ERROR))
    except OverflowError:
        return low, INF
