"""Continuous change between two time points: the values of the numeric fluents
while a fixed set of processes and durative actions is active.

The rates form an ODE ``dx/dt = f(x)``. When every rate is a polynomial in
fluents that are solved before it (constant rates, the car's v' = a, d' = v,
the generator's fuel' = 0.1 * ptime^2, ...) the solution is computed exactly as
polynomials in the elapsed time, and conditions along it become polynomials
whose roots are the instants they change. When the rates are linear with
coefficients that do not change and the fluents drive only themselves (a
room that warms towards its supply air: x' = c0 + c1*x) or turn in pairs (a
velocity that rotates), with fluents such as a position integrating them,
their closed forms (``casplan.task.dynamics.linear_flows``) are evaluated,
to the last bits. Otherwise (a cycle, a
rate that is not a polynomial) the ODE is integrated with an adaptive
Dormand-Prince 5(4) method to a relative and absolute error of about 1e-10
per unit of time. In both cases conditions are located by sampling and
bisection.

``casplan.task.dynamics`` derives the same polynomials symbolically, for the
encoder; here they are built in floats from the values at the start of the
interval, as VAL does, because the verdict on a condition that only touches
its bound (a tank emptied exactly at the end of an action) depends on that
rounding.
"""
from __future__ import annotations

import bisect
import math
from fractions import Fraction
from typing import Callable, Mapping

from ..limits import checkpoint
from ..expr import DurationVar, Expr, Fluent, Num, Op, as_float, compile_expr, fluents_of
from ..task.dynamics import TIME, linear_flows
from .conditions import value
from .poly import FloatPoly, ZERO_POLY

TOLERANCE = 1e-10
MAX_STEPS = 50_000         # attempted steps of one flow, which bound its time
# steps below 1e-12 are taken whatever their error, to get past a kink (sqrt of
# a volume reaching 0); after this many the flow is taken to have blown up
# (x' = -x^2 reaches infinity in finite time, with ever smaller steps): no
# values beyond
MAX_FORCED = 100
SAMPLES = 256           # conditions are sampled at least this often over an interval
# the highest degree of a polynomial in time (roots are found by recursion on
# the derivatives); a higher one, (^ (v) 999) or (^ (v) (n)) with n = 1e300,
# is left to the numerical method
MAX_DEGREE = 32


def bind_duration(expr: Expr, duration: Fraction) -> Expr:
    """``expr`` with ``?duration`` replaced by the action's duration."""
    if isinstance(expr, DurationVar):
        return Num(Fraction(duration))
    if isinstance(expr, Op):
        return Op(expr.op, tuple(bind_duration(a, duration) for a in expr.args))
    return expr


class Flow:
    """The trajectory of all fluents over [0, horizon] from ``start`` values.

    ``derivatives`` maps each changing fluent to its total rate. Fluents that do
    not change keep their start value; reading an undefined one raises
    ``Undefined``.
    """

    def __init__(self, start: Mapping[Fluent, float], derivatives: Mapping[Fluent, Expr],
                 horizon: float):
        self.start = dict(start)
        self.horizon = horizon
        self.derivatives = dict(derivatives)
        self.changing = tuple(sorted(self.derivatives, key=str))
        read = set(self.changing).union(*(fluents_of(e) for e in self.derivatives.values()))
        for f in read:
            value(f, self.start)   # raises Undefined for a fluent without a value
        self._read = tuple(sorted(read - set(self.changing), key=str))
        self.polys = self._solve_polynomially()
        self.linear = self._solve_linearly() if self.polys is None else None
        if self.polys is None and self.linear is None:
            self._integrate()

    # ------------------------------------------------------------ exact case

    def _solve_polynomially(self) -> dict[Fluent, FloatPoly] | None:
        """Polynomials of the changing fluents when the system is triangular."""
        polys: dict[Fluent, FloatPoly] = {}
        pending = dict(self.derivatives)
        while pending:
            ready = [f for f, e in pending.items() if not (fluents_of(e) & pending.keys())]
            if not ready:
                return None        # a fluent's rate depends on itself: not triangular
            for f in ready:
                rate = to_poly(pending.pop(f), polys, self.start)
                if rate is None:
                    return None
                polys[f] = rate.integral(self.start[f])
        return polys

    def _solve_linearly(self) -> Callable[[float], list[float]] | None:
        """The changing fluents' values as a function of the elapsed time when
        their rates are linear with constant coefficients
        (``casplan.task.dynamics.linear_flows``), evaluated from the floats
        of the start values; None when they are not."""
        solved = linear_flows(self.derivatives)
        if solved is None:
            return None
        order = (TIME, *self.changing, *self._read)
        index = {f: i for i, f in enumerate(order)}
        funcs = [compile_expr(solved.values[f], index) for f in self.changing]
        start = [0.0] + [self.start[f] for f in order[1:]]
        beyond = [self._beyond(f) for f in self.changing]
        # sixteen samples per turn of the fastest rotating pair (a condition
        # on a position that circles changes twice per turn), at most
        # MAX_STEPS of them: a longer flow has no values beyond, as one that
        # takes too many integration steps
        self._spacing = 2 * math.pi / float(solved.turn) / 16 if solved.turn else 0.0
        reach = self.horizon if not solved.turn else min(self.horizon, self._spacing * MAX_STEPS)

        def values(t: float) -> list[float]:
            if t > reach:
                return [math.nan] * len(funcs)
            start[0] = t
            out = []
            for fn, far in zip(funcs, beyond):
                try:
                    out.append(fn(start))
                except OverflowError:
                    out.append(far)
            return out
        return values

    def _beyond(self, f: Fluent) -> float:
        """The value of ``f`` once its closed form leaves the range of doubles:
        a fluent that drives only itself has grown in the direction it set
        out in (or stands still); the others have no value there."""
        if fluents_of(self.derivatives[f]) & set(self.changing) - {f}:
            return math.nan
        slope = value(self.derivatives[f], self.start)
        return math.copysign(math.inf, slope) if slope else self.start[f]

    def poly(self, expr: Expr) -> FloatPoly | None:
        """``expr`` along the flow as a polynomial in the elapsed time, if it is one."""
        if self.polys is None:
            return None
        return to_poly(expr, self.polys, self.start)

    # ------------------------------------------------------------ numeric case

    def _integrate(self) -> None:
        """Set up the integration, which runs on demand (``_integrate_to``): the
        search for the first event or process switch reads the flow in windows
        of growing length, so that a switch early in a long interval (the
        lander's nightfall, after which its charging is no longer stiff) ends
        the integration there."""
        order = self.changing + self._read          # constants ride along, rate 0
        index = {f: i for i, f in enumerate(order)}
        funcs = [compile_expr(self.derivatives[f], index) for f in self.changing]
        constant = [0.0] * len(self._read)

        def field(x: list[float]) -> list[float]:
            try:
                return [fn(x) for fn in funcs] + constant
            except (ZeroDivisionError, ValueError, OverflowError):
                return [math.nan] * len(x)

        self._field = field
        self._steps = [(0.0, [self.start[f] for f in order])]
        self._times = [0.0]
        self._cache: dict[float, list[float]] = {}
        self._state = (0.0, min(self.horizon, 1e-3), 0, 0)  # time, step size, attempts, forced
        self._done = False

    def _integrate_to(self, until: float) -> None:
        """Integrate on to at least ``until``. The steps are those of one
        integration over the whole horizon, whatever ``until`` is."""
        if self._done or self._times[-1] >= until:
            return
        t, h, count, forced = self._state
        x = self._steps[-1][1]
        blown = False
        while t < min(until, self.horizon) and count < MAX_STEPS:
            count += 1
            if count % 256 == 0:
                checkpoint()
            h = min(h, self.horizon - t)
            new, err = _dopri_step(self._field, x, h)
            scale = max(1.0, max((abs(v) for v in x[:len(self.changing)]), default=1.0))
            if err <= TOLERANCE * scale * max(h, 1e-12) or h < 1e-12 or math.isnan(err):
                t += h
                x = new
                self._steps.append((t, x))
                self._times.append(t)
                forced += err > TOLERANCE * scale * max(h, 1e-12)
                if math.isnan(err) or any(math.isnan(v) for v in x) or forced > MAX_FORCED:
                    blown = True
                    break
            factor = 0.9 * (TOLERANCE * scale * max(h, 1e-12) / err) ** 0.2 if err > 0 else 4.0
            h *= min(4.0, max(0.1, factor))
        self._state = (t, h, count, forced)
        if t >= self.horizon or blown or count >= MAX_STEPS:
            self._done = True
            if t < self.horizon:                  # blew up or too stiff: no values beyond
                self._steps.append((self.horizon, [math.nan] * len(x)))
                self._times.append(self.horizon)

    def windows(self) -> list[float]:
        """Growing ends of [0, horizon] to search in turn for the first switch
        (each a sample time, so that the samples in a window are all those there)."""
        if self.polys is not None or self.linear is not None:
            return [self.horizon]          # nothing to integrate: one window
        return [self.horizon * 2**k / SAMPLES for k in range(SAMPLES.bit_length())]

    def sample_times(self, until: float | None = None) -> list[float]:
        """Instants at which to sample a condition when looking for changes (up
        to ``until`` at least, the horizon by default)."""
        if self.polys is not None:
            grid = []
        elif self.linear is not None:
            steps = min(MAX_STEPS, int(self.horizon / self._spacing)) if self._spacing else -1
            grid = [self._spacing * i for i in range(steps + 1)]
        else:
            self._integrate_to(self.horizon if until is None else until)
            grid = list(self._times)
        grid += [self.horizon * i / SAMPLES for i in range(SAMPLES + 1)]
        return sorted(set(grid))

    # ------------------------------------------------------------ values

    def at(self, t: float) -> dict[Fluent, float]:
        """All fluent values at elapsed time ``t`` (0 <= t <= horizon)."""
        values = dict(self.start)
        if not self.changing:
            return values
        if self.polys is not None:
            for f, p in self.polys.items():
                values[f] = p(t)
            return values
        if self.linear is not None:
            values.update(zip(self.changing, self.linear(t)))
            return values
        x = self._cache.get(t)
        if x is None:
            self._integrate_to(t)
            i = max(0, bisect.bisect_right(self._times, t) - 1)
            t0, x = self._steps[i]
            if t > t0:
                x, _ = _dopri_step(self._field, x, t - t0)
            self._cache[t] = x
        values.update(zip(self.changing, x))   # the constants come after
        return values

    def curve(self, expr: Expr) -> Callable[[float], float] | FloatPoly:
        """``expr`` as a function of the elapsed time: a FloatPoly when exact."""
        p = self.poly(expr)
        if p is not None:
            return p
        return lambda t: value(expr, self.at(t))


def to_poly(expr: Expr, polys: Mapping[Fluent, FloatPoly],
            constants: Mapping[Fluent, float]) -> FloatPoly | None:
    """``expr`` as a polynomial in time, fluents in ``polys`` being the changing
    ones and others read from ``constants``; None if it is not a polynomial."""
    if isinstance(expr, Num):
        return FloatPoly.of(as_float(expr.value))
    if isinstance(expr, Fluent):
        if expr in polys:
            return polys[expr]
        return FloatPoly.of(value(expr, constants))
    if isinstance(expr, DurationVar):
        return None
    if not (fluents_of(expr) & polys.keys()):
        return FloatPoly.of(value(expr, constants))
    args = [to_poly(a, polys, constants) for a in expr.args]
    if any(a is None for a in args):
        return None
    op = expr.op
    if op == "+":
        out = ZERO_POLY
        for a in args:
            out = out + a
        return out
    if op == "-":
        out = args[0]
        for a in args[1:]:
            out = out - a
        return out
    if op == "neg":
        return -args[0]
    if op == "*":
        if sum(max(a.degree, 0) for a in args) > MAX_DEGREE:
            return None
        out = FloatPoly.of(1.0)
        for a in args:
            out = out * a
        return out
    if op == "/" and args[1].degree == 0 and args[1].coeffs[0] != 0:
        divisor = args[1].coeffs[0]
        return FloatPoly.of(*(c / divisor for c in args[0].coeffs))
    if op == "^" and args[1].degree <= 0:
        n = args[1].coeffs[0] if args[1].coeffs else 0.0
        if 0 <= n <= MAX_DEGREE and n == int(n) and max(args[0].degree, 0) * n <= MAX_DEGREE:
            return args[0].power(int(n))
    return None


# Dormand-Prince 5(4) tableau.
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_A = ((),
      (1 / 5,),
      (3 / 40, 9 / 40),
      (44 / 45, -56 / 15, 32 / 9),
      (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
      (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
      (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84))
_B5 = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0)
_B4 = (5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40)


def _dopri_step(field, x: list[float], h: float) -> tuple[list[float], float]:
    """One Dormand-Prince step: the 5th-order result and the error estimate."""
    ks: list[list[float]] = []
    for row in _A:
        xi = [xj + h * sum(a * k[j] for a, k in zip(row, ks)) for j, xj in enumerate(x)]
        ks.append(field(xi))
    new = [xj + h * sum(b * k[j] for b, k in zip(_B5, ks)) for j, xj in enumerate(x)]
    low = [xj + h * sum(b * k[j] for b, k in zip(_B4, ks)) for j, xj in enumerate(x)]
    err = max((abs(a - b) for a, b in zip(new, low)), default=0.0)
    return new, err
