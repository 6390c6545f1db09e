"""When does a condition change along a flow?

Atoms are constant between time points, so a condition can only change where
one of its comparisons crosses zero (``left - right = 0``). Like VAL, which
intersects the intervals on which each comparison's polynomial is positive,
comparisons that change along the flow are judged exactly here, without the
1e-4 slack of point evaluations; comparisons that stay constant keep the slack (the semantics' comparison).
The crossings are polynomial roots when the flow is exact, else found by
sampling and bisection. Between two consecutive crossings the truth of the
condition is constant, so evaluating it once in the middle of each piece and
at each crossing tells its whole story on [0, horizon].
"""
from __future__ import annotations

import math
from typing import Iterator

from ..semantics import VAL, Semantics
from ..semantics import EXACT_TOLERANCE
from ..expr import Compare, Condition, compare_values, comparisons_of, conjuncts, fluents_of
from .conditions import (Undefined, comparer, exact_compare, holds, holds_if_defined,
                         violated_part)
from .flow import Flow
from .poly import FloatPoly, bisect, real_roots

AT_ROOT = 1e-9      # a root is where a changing comparison is met, up to rounding
# VAL drops the roots that lie within 0.01 of the start of an interval
# (``Polynomial::getRoots``: "remove small roots"), so a condition that changes
# that early is judged by its value on the rest of the interval
# (Semantics.ignored_roots); under exact semantics only a root at the start
# itself, up to rounding, is left out.
START = 1e-12
STRICT = {"<": "<", "<=": "<", ">": ">", ">=": ">", "=": "=", "!=": "!="}


class Along:
    """One condition along one flow over [0, horizon]."""

    def __init__(self, cond: Condition, atoms, flow: Flow, horizon: float,
                 semantics: Semantics = VAL):
        self.cond, self.atoms, self.flow, self.horizon = cond, atoms, flow, horizon
        self.constant_compare = comparer(semantics)
        self.ignored = max(semantics.ignored_roots, START)
        changing = set(flow.changing)
        self.changing = {c for c in comparisons_of(cond) if fluents_of(c.difference()) & changing}
        self.crossings = self._crossings()

    def _crossings(self) -> list[float]:
        points: set[float] = set()
        for c in self.changing:
            try:
                curve = self.flow.curve(c.difference())
            except Undefined:
                continue                      # an undefined comparison never changes
            if isinstance(curve, FloatPoly):
                points.update(real_roots(curve, 0.0, self.horizon))
            else:
                points.update(_sampled_roots(curve, self.flow.sample_times(self.horizon),
                                                 self.horizon))
        return sorted(p for p in points if self.ignored < p < self.horizon)

    def pieces(self) -> Iterator[tuple[float, float]]:
        """Consecutive (start, end) pieces of [0, horizon] on which the truth is constant."""
        bounds = [0.0] + self.crossings + [self.horizon]
        return zip(bounds, bounds[1:])

    def compare(self, at_root: bool):
        """How to decide a comparison: as the semantics does if it is constant; else
        exactly, and strictly inside a piece (VAL tests ``f(midpoint) > 0``)."""
        def compare(c: Compare, left: float, right: float) -> bool:
            if c not in self.changing:
                return self.constant_compare(c, left, right)
            if at_root:
                return compare_values(c.op, left, right, AT_ROOT)
            return compare_values(STRICT[c.op], left, right, 0.0)
        return compare

    def inside(self, a: float, b: float) -> bool:
        """Truth on the open piece (a, b)."""
        values = self.flow.at(0.5 * (a + b))
        return holds_if_defined(self.cond, self.atoms, values, self.compare(False))

    def at(self, t: float) -> bool:
        """Truth at the instant ``t``, a crossing or an end of the horizon."""
        return holds_if_defined(self.cond, self.atoms, self.flow.at(t), self.compare(True))


def _sampled_roots(g, times: list[float], horizon: float) -> Iterator[float]:
    """Roots of ``g`` from its samples at ``times``: where two samples differ
    in sign, and at the bottom of a dip between samples of one sign (a
    robot that circles close to an edge crosses it for less time than
    lies between two samples: the samples show a smallest value, not a
    sign change)."""
    samples = [(t, g(t)) for t in times if t <= horizon]
    for (a, ga), (b, gb) in zip(samples, samples[1:]):
        if ga == 0:
            yield a
        elif ga * gb < 0:
            yield bisect(g, a, b)
    for (a, ga), (b, gb), (c, gc) in zip(samples, samples[1:], samples[2:]):
        if ga * gb > 0 and gb * gc > 0 and abs(gb) < abs(ga) and abs(gb) <= abs(gc) \
                and _deep(a, abs(ga), b, abs(gb), c, abs(gc)):
            yield from _dip(g, a, c, 1.0 if gb > 0 else -1.0)


def _deep(a: float, fa: float, b: float, fb: float, c: float, fc: float) -> bool:
    """Whether the parabola through three samples of a dip goes below half of
    its middle one: a dip that may reach 0 between them, not the rounding
    noise of a curve that hardly changes."""
    d1, d2 = (fb - fa) / (b - a), (fc - fb) / (c - b)
    k = (d2 - d1) / (c - a)
    if k <= 0:
        return False
    t = 0.5 * (a + b) - d1 / (2 * k)
    return fa + d1 * (t - a) + k * (t - a) * (t - b) < 0.5 * fb


GOLDEN = (math.sqrt(5) - 1) / 2
DIP_ITERATIONS = 80          # golden-section steps: the interval shrinks by 1e-17


def _dip(g, a: float, c: float, sign: float) -> Iterator[float]:
    """The roots on either side of the lowest point of ``sign * g`` on [a, c],
    if it reaches 0 there."""
    def h(t: float) -> float:
        return sign * g(t)
    lo, hi = a, c
    x1, x2 = hi - GOLDEN * (hi - lo), lo + GOLDEN * (hi - lo)
    h1, h2 = h(x1), h(x2)
    for _ in range(DIP_ITERATIONS):
        if h1 <= 0 or h2 <= 0:
            break
        if h1 < h2:
            hi, x2, h2 = x2, x1, h1
            x1 = hi - GOLDEN * (hi - lo)
            h1 = h(x1)
        else:
            lo, x1, h1 = x1, x2, h2
            x2 = lo + GOLDEN * (hi - lo)
            h2 = h(x2)
    bottom, low = (x1, h1) if h1 <= h2 else (x2, h2)
    if low == 0:
        yield bottom
    elif low < 0:
        yield bisect(g, a, bottom)
        yield bisect(g, bottom, c)


def first_true(cond: Condition, atoms, flow: Flow, horizon: float,
               semantics: Semantics = VAL) -> float | None:
    """The first instant in [0, horizon) from which an event's precondition holds
    (at that instant, or on an interval starting there). An event enabled just
    at the horizon fires after the happening there, as in VAL."""
    along = Along(cond, atoms, flow, horizon, semantics)
    for a, b in along.pieces():
        if along.inside(a, b):
            return a
        if b < horizon and along.at(b):
            return b
    return None


def first_interval(cond: Condition, atoms, flow: Flow, horizon: float, truth: bool,
                   semantics: Semantics = VAL) -> float | None:
    """The start of the first interval (not an isolated point) on which a process
    precondition has the given truth value."""
    along = Along(cond, atoms, flow, horizon, semantics)
    for a, b in along.pieces():
        if along.inside(a, b) == truth:
            return a
    return None


def first_violation(cond: Condition, atoms, flow: Flow, horizon: float,
                    semantics: Semantics = VAL, accuracy: float = 0.0,
                    strict: bool = False) -> tuple[float, float, Condition] | None:
    """The first instant of the open interval (0, horizon) from which an invariant
    is false, an instant where it is false and the part of it that is false
    there; ``Undefined`` if it reads an undefined fluent. ``accuracy``: VAL's
    (a tenth of its tolerance), how far a linear comparison may be off at the
    ends of the interval (``_ends``); 0 asks for no slack there at all.
    ``strict``: the comparisons that do not change are decided exactly too."""
    along = Along(cond, atoms, flow, horizon, semantics)
    if strict:
        along.constant_compare = exact_compare
    ends = _ends(cond, along, accuracy, EXACT_TOLERANCE if strict else 0.0)
    if ends and ends[0][0] == 0.0:
        return ends[0]
    for a, b in along.pieces():
        for start, witness, at_root in ((a, 0.5 * (a + b), False), (b, b, True)):
            if witness >= horizon:
                break
            values = flow.at(witness)
            compare = along.compare(at_root)
            if not holds(cond, atoms, values, compare=compare):
                return start, witness, violated_part(cond, atoms, values, compare=compare)
    return ends[0] if ends else None


def _ends(cond: Condition, along: Along, accuracy: float,
          slack: float) -> list[tuple[float, float, Compare]]:
    """The comparisons (conjuncts of ``cond``) that fail VAL's test of an
    invariant at the ends of the interval, as (from, witness, comparison), the
    ones false from its start first. VAL (``Polynomial::checkInvariant``) tests
    a comparison that changes along a polynomial p (p >= 0 where it holds) at
    the ends before looking inside: if linear, p(0) > -a or p(a) > 0, and p(h) >
    -a or p(h - 5a) > 0, for its accuracy a; if of a higher degree, p(0) >= 0
    and p(h) >= 0 exactly. (The roots inside the interval then decide, which
    ``pieces`` does; a root within 0.01 of the start counts there only as one
    of these ends.) With no accuracy, the ends must hold within ``slack``."""
    found = []
    h = along.horizon
    for c in conjuncts(cond):
        if c not in along.changing or c.op not in (">", ">=", "<", "<="):
            continue
        try:
            p = along.flow.curve(c.difference())
        except Undefined:
            continue
        if not isinstance(p, FloatPoly) or p.degree < 1:
            continue
        if c.op in ("<", "<="):
            p = -p
        a = accuracy
        if p.degree == 1 and a > 0:
            start = p(0.0) > -a or p(a) > 0
            end = p(h) > -a or p(h - 5 * a) > 0
        else:
            start, end = p(0.0) >= -slack, p(h) >= -slack
        if not start:
            found.append((0.0, 0.0, c))
        elif not end:
            roots = [r for r in real_roots(p, 0.0, h) if r < h]
            found.append((roots[-1] if roots else h, h, c))
    return sorted(found, key=lambda f: f[0])
