"""A constraint system of the non-linear theory, reduced exactly before any
solver sees it.

Each constraint is ``p op 0`` (op ``=``, ``<=`` or ``>=``) for a polynomial p,
with its reasons: a bit set of the ASP atoms that switched it on. Equalities
are solved, one after the other, for a variable they contain linearly with a
constant coefficient; the encoding's equalities mostly carry values from step
to step and define contributions, so this leaves the end times of the steps
and little else free. Each solution is substituted everywhere, its reasons
with it, so what remains says exactly which atoms it depends on. Z3's time on
the same problem varies tenfold with how it is stated; on the residual it is
small and steady, and often no solver is needed at all: a comparison that
became constant is decided here, and so are two bounds on one expression
that exclude each other (an event's threshold reached exactly and a later
one's exceeded, on the same distance); a residual that is linear goes to
clingo-lpx.
"""
from __future__ import annotations

from fractions import Fraction

from . import polynomial as P
from .polynomial import RationalPoly
from ..record import field, record

EQ, LE, GE = "=", "<=", ">="
_RANK = {"v": 5, "x": 5, "v_final": 4, "v_at": 4, "v_initial": 3, "tstart": 2, "tend": 1}


def pivot_order(name: str) -> tuple:
    """Which variable an equality is solved for: derived values before times,
    later end times before earlier ones (the earliest remain free)."""
    head, _, rest = name.partition("(")
    index = int(rest[:-1]) if head in ("tend", "tstart") and rest[:-1].isdigit() else 0
    return _RANK.get(head, 0), index, name


def all_reasons(constraints) -> int:
    """The union of the reasons of ``constraints`` (``(poly, op, reasons, ...)``):
    what a nogood forbids when no smaller conflict is known."""
    out = 0
    for _, _, reasons, *_ in constraints:
        out |= reasons
    return out


@record
class Residual:
    """What is left of a system: constraints ``(poly, op, reasons, defines)``
    over its free variables (``defines`` names the variable a kept definition
    defines), or the reasons of a constraint that became constant and false."""
    constraints: list[tuple[RationalPoly, str, int, str | None]] = field(default_factory=list)
    definitions: dict[str, RationalPoly] = field(default_factory=dict)
    conflict: int | None = None

    @property
    def linear(self) -> bool:
        return all(P.degree(p) <= 1 for p, *_ in self.constraints)

    def values(self, free: dict[str, Fraction]) -> dict[str, Fraction]:
        """Every variable's value, given values of the free ones (others 0)."""
        out = dict(free)
        out.update({x: P.evaluate(p, free) for x, p in self.definitions.items()})
        return out


class System:
    def __init__(self) -> None:
        self.equalities: list[tuple[RationalPoly, int]] = []
        self.comparisons: list[tuple[RationalPoly, str, int, str | None] | None] = []   # None: merged
        self.protected: set[str] = set()
        self.bounds: dict[frozenset, int] = {}   # q >= 0 (_terms) -> its index in comparisons

    def add(self, poly: RationalPoly, op: str, reasons: int, defines: str | None = None) -> None:
        """``poly op 0``. An equality that ``defines`` a variable is kept as it
        is and the variable is never eliminated: substituting one sub-step
        state of a discretised flow into the next would double the degree of
        the polynomials at every sub-step. Two opposite inequalities (a time
        pinned by a timed literal: t <= 50 and t >= 50) become an equality, so
        that the variable is eliminated too."""
        if defines is not None:
            self.protected.add(defines)
            self.comparisons.append((poly, op, reasons, defines))
        elif op == EQ:
            self.equalities.append((poly, reasons))
        else:
            sign = 1 if op == GE else -1
            opposite = self.bounds.get(_terms(poly, -sign))
            if opposite is not None and self.comparisons[opposite] is not None:
                self.equalities.append((poly, reasons | self.comparisons[opposite][2]))
                self.comparisons[opposite] = None
                return
            self.bounds[_terms(poly, sign)] = len(self.comparisons)
            self.comparisons.append((poly, op, reasons, None))

    def reduce(self) -> Residual:
        defs: dict[str, RationalPoly] = {}
        why: dict[str, int] = {}
        users: dict[str, set[str]] = {}        # free variable -> definitions that read it

        def substituted(p: RationalPoly, reasons: int) -> tuple[RationalPoly, int]:
            found = P.variables(p) & defs.keys()
            for x in found:
                reasons |= why[x]
            return (P.substitute_all(p, defs) if found else p), reasons

        def define(x: str, q: RationalPoly, reasons: int) -> None:
            for y in users.pop(x, ()):
                if y in defs:
                    defs[y] = P.substitute(defs[y], x, q)
                    why[y] |= reasons
                    for z in P.variables(q):
                        users.setdefault(z, set()).add(y)
            defs[x], why[x] = q, reasons
            for z in P.variables(q):
                users.setdefault(z, set()).add(x)

        out = Residual(definitions=defs)
        pending: list[tuple[RationalPoly, str, int, str | None]] = []
        for p, reasons in self.equalities:
            p, reasons = substituted(p, reasons)
            candidates = [x for x in P.variables(p) - self.protected
                          if P.solvable_for(p, x) is not None]
            if not candidates:
                pending.append((p, EQ, reasons, None))
                continue
            x = max(candidates, key=pivot_order)
            coeff = P.solvable_for(p, x)
            rest = dict(p)
            del rest[((x, 1),)]
            define(x, rest if coeff == -1 else P.scale(rest, -1 / coeff), reasons)
        for p, op, reasons, defines in pending + [c for c in self.comparisons if c is not None]:
            p, reasons = substituted(p, reasons)
            if P.variables(p):
                out.constraints.append((p, op, reasons, defines))
            elif not _holds(p.get(P.ONE, Fraction(0)), op):
                out.conflict = reasons
                return out
        out.conflict = _excluding(out.constraints)
        return out


def _excluding(constraints) -> int | None:
    """The reasons of two constraints that bound one expression (the same
    terms up to a factor, the constant apart) from below and from above with
    no room between them, or None. clingo-lpx sees a polynomial contribution
    as a free variable, so it proposes such pairs wherever they are linear in
    the contributions; here they are decided without a solver."""
    low: dict[frozenset, tuple[Fraction, int]] = {}
    high: dict[frozenset, tuple[Fraction, int]] = {}
    for p, op, reasons, defines in constraints:
        if defines is not None:
            continue
        key, _, bound, below, above = bounded_expression(p, op)
        if below and (key not in low or bound > low[key][0]):
            low[key] = bound, reasons
        if above and (key not in high or bound < high[key][0]):
            high[key] = bound, reasons
        if key in low and key in high and low[key][0] > high[key][0]:
            return low[key][1] | high[key][1]
    return None


def bounded_expression(p: RationalPoly, op: str) -> tuple[frozenset, Fraction, Fraction, bool, bool]:
    """``p op 0`` read as a bound on an expression: the terms of ``p`` but
    its constant, scaled to a leading coefficient of 1 (what bounds on one
    expression have in common), that coefficient, the bound, and whether it
    bounds the expression from below and from above."""
    terms = {m: c for m, c in p.items() if m}
    lead = terms[min(terms)] if terms else Fraction(1)
    key = frozenset((m, c / lead) for m, c in terms.items())
    below = op == EQ or (op == GE) == (lead > 0)
    above = op == EQ or (op == LE) == (lead > 0)
    return key, lead, -p.get(P.ONE, Fraction(0)) / lead, below, above


def _terms(p: RationalPoly, sign: int) -> frozenset:
    """The terms of ``sign * p``, coefficients as integer pairs: hashing and
    multiplying Fractions cost more than the rest of ``System.add``."""
    return frozenset((m, sign * c.numerator, c.denominator) for m, c in p.items())


def _holds(value: Fraction, op: str) -> bool:
    return value == 0 if op == EQ else value <= 0 if op == LE else value >= 0
