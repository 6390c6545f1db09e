"""Polynomials in time with float coefficients, and their real roots.

Between two happenings most PDDL+ trajectories are polynomials in the time
elapsed (constant rates, or rates that are polynomials of fluents solved
before them). Representing them exactly lets the validator find the instant a
condition changes by root finding instead of by sampling.
"""
from __future__ import annotations

import math

from ..record import record


@record(frozen=True)
class FloatPoly:
    """``coeffs[i]`` is the coefficient of ``t**i``; no trailing zeros."""
    coeffs: tuple[float, ...]

    @staticmethod
    def of(*coeffs: float) -> "FloatPoly":
        cs = list(coeffs)
        while cs and cs[-1] == 0:
            cs.pop()
        return FloatPoly(tuple(cs))

    @property
    def degree(self) -> int:
        return len(self.coeffs) - 1

    def __call__(self, t: float) -> float:
        r = 0.0
        for c in reversed(self.coeffs):
            r = r * t + c
        return r

    def __add__(self, other: "FloatPoly") -> "FloatPoly":
        a, b = self.coeffs, other.coeffs
        n = max(len(a), len(b))
        return FloatPoly.of(*((a[i] if i < len(a) else 0.0) + (b[i] if i < len(b) else 0.0)
                              for i in range(n)))

    def __neg__(self) -> "FloatPoly":
        return FloatPoly(tuple(-c for c in self.coeffs))

    def __sub__(self, other: "FloatPoly") -> "FloatPoly":
        return self + (-other)

    def __mul__(self, other: "FloatPoly") -> "FloatPoly":
        a, b = self.coeffs, other.coeffs
        if not a or not b:
            return ZERO_POLY
        out = [0.0] * (len(a) + len(b) - 1)
        for i, x in enumerate(a):
            for j, y in enumerate(b):
                out[i + j] += x * y
        return FloatPoly.of(*out)

    def power(self, n: int) -> "FloatPoly":
        result = FloatPoly.of(1.0)
        for _ in range(n):
            result = result * self
        return result

    def derivative(self) -> "FloatPoly":
        return FloatPoly.of(*(i * c for i, c in enumerate(self.coeffs) if i > 0))

    def integral(self, constant: float) -> "FloatPoly":
        """The antiderivative whose value at 0 is ``constant``."""
        return FloatPoly.of(constant, *(c / (i + 1) for i, c in enumerate(self.coeffs)))


ZERO_POLY = FloatPoly(())


def real_roots(p: FloatPoly, lo: float, hi: float) -> list[float]:
    """Sorted real roots of ``p`` in [lo, hi] (a root of even multiplicity is found
    too, as a critical point where ``p`` vanishes). Isolates roots between the
    roots of the derivative, where ``p`` is monotone, then bisects."""
    if p.degree <= 0:
        return []
    if p.degree == 1:
        b, a = p.coeffs
        r = -b / a
        return [r] if lo <= r <= hi else []
    if p.degree == 2:       # the closed form, evaluated as VAL does
        c, b, a = p.coeffs
        d = b * b - 4 * a * c
        if d < 0:
            return []
        rs = sorted({(-b - math.sqrt(d)) / (2 * a), (-b + math.sqrt(d)) / (2 * a)})
        return [r for r in rs if lo <= r <= hi]
    points = [lo] + real_roots(p.derivative(), lo, hi) + [hi]
    try:
        scale = max(abs(c) for c in p.coeffs) * max(1.0, abs(lo), abs(hi)) ** p.degree
    except OverflowError:       # beyond doubles no value is near 0 by rounding: a root changes sign
        scale = 0.0
    roots: list[float] = []
    for a, b in zip(points, points[1:]):
        fa, fb = p(a), p(b)
        if abs(fa) <= 1e-15 * scale:
            root = a
        elif fa * fb < 0:
            root = _bisect(p, a, b, fa)
        elif abs(fb) <= 1e-15 * scale:
            root = b
        else:
            continue
        if not roots or root - roots[-1] > 1e-12 * max(1.0, abs(root)):
            roots.append(root)
    return roots


def _bisect(f, a: float, b: float, fa: float) -> float:
    """A root of ``f`` in [a, b] given a sign change; to the last bit."""
    for _ in range(200):
        m = 0.5 * (a + b)
        if m == a or m == b:
            break
        fm = f(m)
        if fm == 0:
            return m
        if (fm < 0) == (fa < 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def bisect(f, a: float, b: float) -> float:
    """A root of the continuous function ``f`` in [a, b], given ``f(a)``, ``f(b)``
    of opposite signs (or one of them zero)."""
    fa = f(a)
    if fa == 0:
        return a
    return _bisect(f, a, b, fa)
