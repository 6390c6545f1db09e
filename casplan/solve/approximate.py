"""Discretised flows: the contribution of a context that has no polynomial closed form.

When the contribution has a closed form that is no polynomial
(casplan.task.dynamics: a polynomial in the time plus multiples of sin, cos or
exp of an argument linear in it, as a heading that turns at a constant rate;
linear rates with constant coefficients, as a room that warms towards its
supply air or a velocity that turns; a
division by fluents constant in the step), it is that integral, exact, and the
step is not split. Otherwise,
over a step of duration dt the context's fluents follow x' = F(x); the step is
split into m sub-steps of h = dt/m, and h is bounded by a length H (so that an
explicit method stays stable and close: the search would otherwise use the
error of a long sub-step to its advantage). When those fluents have closed forms and
only the integrand is not a polynomial (a division by a fluent that changes
linearly), they are exact at every sub-step and the contribution is composite
Simpson's rule. Otherwise (a rate that depends on its own fluent, such as
drag) the states follow Heun's method (explicit trapezoid, order 2), and the
contribution is summed by the same rule, so that a fluent's value and the
contributions to it agree. Sub-step states and the contribution are variables
of their own (the states shared by contexts with the same fluents and active
sources): substituted into each other, their polynomials would double in
degree at every sub-step and every step. A division or square root gets an
auxiliary variable (w*b = a; w^2 = a, w >= 0); a sin, cos, exp or log one for
its argument (u = a) and a call of it (casplan.solve.polynomial.call), which
only the numerical solver evaluates: systems with calls never go to Z3. The planner halves H and doubles m (so that
steps may stay as long) when the validator rejects a plan that used a
discretised step (``refine``).
"""
from __future__ import annotations

import threading
from fractions import Fraction

from ..encode.flows import Context, FlowModel
from ..task.dynamics import TIME, closed_form
from ..expr import Fluent
from . import polynomial as P
from .polynomial import RationalPoly
from .system import EQ, GE, LE

# Sub-steps start fine (16, each at most 1 time unit long): flows that blow up
# (a charge rate that grows with the charge, drag that grows with speed) pass
# their blow-up between coarser sub-steps, and a candidate that the validator
# must then reject costs more than the larger system; long steps pay for it
# in larger systems but solve the same instances (bench/HISTORY.md)
SUBSTEPS = 16
LENGTH = Fraction(1)         # of a sub-step, at most
MAX_SUBSTEPS = 128
MARGIN = 1e-3                # relative: how far inside its bounds a discretised plan aims


class Approximation:
    """The constraints of discretised contexts at the current resolution."""

    def __init__(self, flows: FlowModel):
        self.flows = flows
        self.terms = flows.terms
        self.substeps = SUBSTEPS
        self.length = LENGTH
        self.margin = MARGIN
        self.names: dict[tuple, int] = {}
        # the non-linear theory builds constraints in every solver thread: two
        # keys numbered at once would share a number, so their states one name
        self.numbering = threading.Lock()

    def refine(self) -> bool:
        """Sub-steps half as long; False once they are as fine as allowed."""
        if self.substeps >= MAX_SUBSTEPS:
            return False
        self.substeps *= 2
        self.length /= 2
        return True

    def describe(self) -> str:
        return f"{self.substeps} sub-steps of at most {float(self.length):g} per step"

    def __call__(self, ctx: Context, target: str, duration: RationalPoly, start: dict[Fluent, RationalPoly],
                 at: str) -> list[tuple[RationalPoly, str, str | None]]:
        """The constraints ``(poly, op, variable it defines)`` of context ``ctx``
        over a step (or part of one) of the given duration."""
        out: list[tuple[RationalPoly, str, str | None]] = []

        def auxiliary(op: str, args: list[RationalPoly]) -> RationalPoly:
            name = f"x(w,{ctx.ident},{at},{len(out)})"
            w = P.variable(name)
            if op == "/":
                out.append((P.add(P.mul(w, args[1]), args[0], Fraction(-1)), EQ, name))
            elif op == "sqrt":
                out.append((P.add(P.mul(w, w), args[0], Fraction(-1)), EQ, name))
                out.append((w, GE, None))
            else:                       # sin, cos, exp, log, ...: evaluated numerically
                out.append((P.add(w, args[0], Fraction(-1)), EQ, name))
                return P.call(op, name)
            return w

        if ctx.integral is not None:
            # the integral itself: no sub-steps, so no bound on the step either
            elapsed = f"x(w,{ctx.ident},{at},{len(out)})"
            out.append((P.add(P.variable(elapsed), duration, Fraction(-1)), EQ, elapsed))
            contribution = P.of_expr(ctx.integral, {**start, TIME: P.variable(elapsed)}, auxiliary)
            out.append((P.add(P.variable(target), contribution, Fraction(-1)), EQ, target))
            return out
        flows = closed_form(ctx.rates)
        m = self.substeps
        h = P.scale(duration, Fraction(1, m))
        out.append((P.add(h, P.constant(self.length), Fraction(-1)), LE, None))
        drivers = frozenset(s for s in (ctx.source, *ctx.present)
                            if self.flows.sources[s].keys() & ctx.rates.keys())
        key = (frozenset(ctx.rates), drivers, at)          # what the states follow
        with self.numbering:
            ident = self.names.setdefault(key, len(self.names))

        def rate(state: dict[Fluent, RationalPoly]) -> RationalPoly:
            return P.of_expr(ctx.rate, state, auxiliary)

        total: RationalPoly = {}
        if flows is not None:
            def state(t: RationalPoly) -> dict[Fluent, RationalPoly]:
                return {**start, **{f: P.of_flow(flow, t, start) for f, flow in flows.items()}}
            for j in range(m):
                for k, weight in ((2 * j, 1), (2 * j + 1, 4), (2 * j + 2, 1)):
                    total = P.add(total, P.scale(rate(state(P.scale(h, Fraction(k, 2)))),
                                                 Fraction(weight, 6)))
        else:
            x = dict(start)
            for j in range(m):
                slope = {f: P.of_expr(e, x, auxiliary) for f, e in ctx.rates.items()}
                guess = {**x, **{f: self._state(out, f"x({ident},g{j},{self.terms[f]})",
                                                P.add(x[f], P.mul(h, slope[f])))
                                 for f in ctx.rates}}
                slope2 = {f: P.of_expr(e, guess, auxiliary) for f, e in ctx.rates.items()}
                total = P.add(total, P.scale(P.add(rate(x), rate(guess)), Fraction(1, 2)))
                x = {**x, **{f: self._state(out, f"x({ident},s{j},{self.terms[f]})",
                                            P.add(x[f], P.scale(P.mul(h, P.add(slope[f], slope2[f])),
                                                                Fraction(1, 2))))
                             for f in ctx.rates}}
        out.append((P.add(P.variable(target), P.mul(h, total), Fraction(-1)), EQ, target))
        return out

    @staticmethod
    def _state(out: list, name: str, value: RationalPoly) -> RationalPoly:
        """A sub-step state as a variable of its own, equal to ``value``."""
        out.append((P.add(P.variable(name), value, Fraction(-1)), EQ, name))
        return P.variable(name)
