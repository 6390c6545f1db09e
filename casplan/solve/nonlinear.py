"""The non-linear constraint theory: what clingo-lpx cannot check.

clingo-lpx propagates the linear constraints during the search, but to it a
contribution given by a polynomial (an ``inflow(X,T)`` atom: context X of
casplan/encode/flows.py in step T) is a free variable. This clingo propagator
checks every total assignment in which such a constraint is on. The linear
constraints that hold (clingo-lpx's ``&sum`` atoms, their conditional elements
resolved) and the polynomial ones form a system, reduced exactly
(casplan/solve/system.py); what remains goes to Z3's non-linear real
arithmetic, each constraint tracked by an indicator (a residual that is linear
goes to clingo-lpx instead, so that Z3 is only loaded when needed; one with
discretised flows goes to a numerical solver, casplan/solve/numeric.py). When
the system is unsatisfiable, the constraints that conflict (a constant comparison
that fails, or Z3's unsat core) name the ASP literals that switched them on,
and those become a nogood: the search learns instead of proposing the same
combination again. When it is satisfiable, its solution gives the times and
values of the plan (clingo-lpx's values ignore the polynomials).
"""
from __future__ import annotations

import time
from fractions import Fraction

import clingo

from ..encode.flows import FlowModel
from ..encode.names import integer
from . import polynomial as P
from .polynomial import Poly
from .system import EQ, Residual, System, all_reasons
from ..record import record

CHECK_TIMEOUT_MS = 20_000


@record
class _Linear:
    """A clingo-lpx ``&sum`` atom: elements (condition literals, coefficient,
    variable), relation and bound."""
    literal: int
    elements: list[tuple[tuple[int, ...], Fraction, str]]
    op: str
    bound: Fraction


class NonlinearTheory:
    """A clingo propagator for the polynomial constraints of a task."""

    def __init__(self, flows: FlowModel, approximation=None):
        self.flows = flows
        self.approximation = approximation      # constraints of discretised contexts
        self.linear: list[_Linear] = []
        self.flow_atoms: list[tuple[int, clingo.Symbol]] = []   # inflow / inflow_at atoms
        self.cache: dict = {}
        self.values: dict[str, Fraction] | None = None  # the solution of the last accepted check
        self.deadline: float | None = None      # perf_counter time at which to give up
        self.stats = {"checks": 0, "nogoods": 0, "temporary nogoods": 0, "z3 calls": 0,
                      "unknown": 0, "numeric failures": 0, "time": 0.0}
        self._seen: set[int] = set()
        self._known: set[clingo.Symbol] = set()

    # ------------------------------------------------------------ clingo hooks

    def init(self, init: clingo.PropagateInit) -> None:
        init.check_mode = clingo.PropagatorCheckMode.Total
        for atom in init.theory_atoms:
            if atom.term.name != "sum" or atom.literal in self._seen:
                continue
            self._seen.add(atom.literal)
            op, guard = atom.guard
            elements = [(tuple(init.solver_literal(c) for c in e.condition), *_term(e.terms[0]))
                        for e in atom.elements]
            self.linear.append(_Linear(init.solver_literal(atom.literal), elements, op,
                                       _number(guard)))
        for name, arity in (("inflow", 2), ("inflow_at", 5)):
            for sa in init.symbolic_atoms.by_signature(name, arity):
                if sa.symbol not in self._known:
                    self._known.add(sa.symbol)
                    self.flow_atoms.append((init.solver_literal(sa.literal), sa.symbol))

    def check(self, control: clingo.PropagateControl) -> None:
        true = control.assignment.is_true
        flows = [(lit, sym) for lit, sym in self.flow_atoms if true(lit)]
        if not flows:
            self.values = None
            return
        started = time.perf_counter()
        self.stats["checks"] += 1
        system, reasons, approximate = System(), [], 0
        for index, c in enumerate(self.linear):
            if true(c.literal):
                present = tuple(k for k, (cond, _, _) in enumerate(c.elements) if all(map(true, cond)))
                system.add(self._linear(index, c, present), c.op, 1 << len(reasons))
                reasons.append([c.literal] + [lit if true(lit) else -lit
                                              for cond, _, _ in c.elements for lit in cond])
        for lit, sym in flows:
            for poly, op, defines in self._flow(sym):
                system.add(poly, op, 1 << len(reasons), defines)
            if not self.flows.contexts[sym.arguments[0].number].exact:
                approximate |= 1 << len(reasons)
            reasons.append([lit])
        conflict, proven = self._solve(system.reduce(), bool(approximate))
        self.stats["time"] += time.perf_counter() - started
        if conflict is None:
            return
        self.values = None
        self.stats["nogoods"] += 1
        nogood = sorted({-lit for i in range(conflict.bit_length()) if conflict >> i & 1
                         for lit in reasons[i]})
        # a conflict that was not proven, or involves a discretised flow (so it
        # holds at this resolution only), is forgotten after this search
        temporary = not proven or bool(conflict & approximate)
        self.stats["temporary nogoods"] += temporary
        if control.add_clause(nogood, tag=temporary):
            control.propagate()

    # ------------------------------------------------------------ solving

    def _solve(self, residual: Residual, approximate: bool) -> tuple[int | None, bool]:
        """Solve a reduced system: (None, True) with ``self.values`` set, or the
        reasons of a conflict and whether it was proven."""
        if residual.conflict is not None:
            return residual.conflict, True
        if residual.linear:
            free = _solve_linear(residual.constraints)
            if free is not None:
                self.values = residual.values(free)
                return None, True
        # a numerical solution is enough: the plan is validated anyway, and it
        # spares loading Z3 where the search never needs a proof from it
        from .numeric import solve as numeric
        start = _solve_linear([c for c in residual.constraints if P.degree(c[0]) <= 1]) or {}
        # exact flows aim 1e-3 (relative) inside their bounds too: a fuel level
        # that just meets a checkpoint dips below 0 right beside it, and the
        # next expansion only moves the dip (generator-nonlinear-rate p09: 63
        # expansions with 1e-6, 7 with 1e-3); where there is less room, Z3's
        # model on the bound is kept
        margin = self.approximation.margin if approximate else 1e-3
        found = numeric(residual.constraints, start, margin)
        if found is not None:
            self.values = residual.values(found)
            return None, True
        if approximate:
            # Z3 rarely decides these within a second, and nlsat can then run on
            # for long after its timeout; what it would prove holds only at this
            # resolution anyway: a failure skips the assignment for this search
            self.stats["numeric failures"] += 1
            return all_reasons(residual.constraints), False
        self.stats["z3 calls"] += 1
        from .z3check import solve
        timeout = CHECK_TIMEOUT_MS
        if self.deadline is not None:
            timeout = min(timeout, int(1000 * (self.deadline - time.perf_counter())))
        outcome, found = solve(residual.constraints, timeout)
        if outcome == "sat":
            # Z3's models lie on the bounds (a fuel level of exactly 0 at the
            # bottom of its curve), which the validator's floats can tip over;
            # from there the numerical method finds one inside by its margin
            self.values = residual.values(numeric(residual.constraints, found, margin) or found)
            return None, True
        if outcome == "unknown":                 # give up on this assignment
            self.stats["unknown"] += 1
        return found, outcome == "unsat"

    # ------------------------------------------------------------ constraints

    def _linear(self, index: int, c: _Linear, present: tuple[int, ...]) -> Poly:
        key = (index, present)
        found = self.cache.get(key)
        if found is None:
            coeffs: dict[str, Fraction] = {}
            for k in present:
                _, coeff, var = c.elements[k]
                coeffs[var] = coeffs.get(var, 0) + coeff
            found = self.cache[key] = P.linear(coeffs, -c.bound)
        return found

    def _flow(self, sym: clingo.Symbol) -> list[tuple[Poly, str, str | None]]:
        """The constraints of ``inflow(X,T)`` (the contribution of context X in
        step T) or ``inflow_at(X,x,T,P,Q)`` (the same up to P/Q of step T)."""
        args = [a.number for a in sym.arguments]
        ctx = self.flows.contexts[args[0]]
        key = sym if ctx.exact else (sym, self.approximation.substeps)
        found = self.cache.get(key)
        if found is not None:
            return found
        if sym.name == "inflow":
            step, at, fraction = args[1], args[1], Fraction(1)
        else:
            step, at, fraction = args[2], f"at({args[1]})", Fraction(args[3], args[4])
        target = f"v(contrib({self.flows.terms[ctx.fluent]},{ctx.source}),{at})"
        duration = P.scale(P.linear({f"tend({step})": Fraction(1), f"tstart({step})": Fraction(-1)}),
                           fraction)
        start = {f: P.variable(f"v_initial({t},{step})") for f, t in self.flows.terms.items()}
        if ctx.exact:
            found = [(P.add(P.variable(target), P.of_flow(ctx.poly, duration, start), Fraction(-1)),
                      EQ, None)]
        else:
            found = self.approximation(ctx, target, duration, start, str(at))
        self.cache[key] = found
        return found

    def statistics(self) -> dict:
        return {k: round(v, 4) if isinstance(v, float) else v for k, v in self.stats.items()}


def _solve_linear(constraints) -> dict[str, Fraction] | None:
    """A solution of a linear residual (clingo-lpx on it alone), or None."""
    from .ezcsp import solve_linear_system
    lines = []
    for p, op, *_ in constraints:
        terms = [f"{integer(c.numerator)}/{integer(c.denominator)}*{m[0][0]}" for m, c in p.items() if m]
        k = -p.get(P.ONE, Fraction(0))
        lines.append(f"&sum{{ {'; '.join(terms)} }} {op} {integer(k.numerator)}/{integer(k.denominator)}.")
    return solve_linear_system(lines)


def _number(term: clingo.TheoryTerm) -> Fraction:
    """The value of a constant theory term (``3``, ``-3``, ``P/Q``, ``-P/Q``; an
    integer may be a decimal string, casplan/encode/names.py)."""
    if term.type == clingo.TheoryTermType.Number:
        return Fraction(term.number)
    if term.type == clingo.TheoryTermType.Symbol and term.name.startswith('"'):
        return Fraction(term.name[1:-1])
    args = [_number(a) for a in term.arguments]
    if term.name == "-":
        return -args[0] if len(args) == 1 else args[0] - args[1]
    if term.name == "+":
        return args[0] + args[1]
    if term.name == "*":
        return args[0] * args[1]
    if term.name == "/":
        return args[0] / args[1]
    raise ValueError(f"not a number: {term}")


def _term(term: clingo.TheoryTerm) -> tuple[Fraction, str]:
    """(coefficient, variable) of a ``&sum`` element: ``x``, ``-x`` or ``c*x``."""
    if term.type == clingo.TheoryTermType.Function and term.name == "-" and len(term.arguments) == 1:
        c, v = _term(term.arguments[0])
        return -c, v
    if term.type == clingo.TheoryTermType.Function and term.name == "*" and len(term.arguments) == 2:
        c, v = _term(term.arguments[1])
        return _number(term.arguments[0]) * c, v
    return Fraction(1), str(term)
