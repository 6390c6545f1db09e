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
discretised flows goes to a numerical solver, casplan/solve/numeric.py),
after interval bounds (casplan/solve/interval.py) have had a try at refuting
it, which is cheap and names a smaller conflict. When
the system is unsatisfiable, the constraints that conflict (a constant comparison
that fails, or Z3's unsat core) name the ASP literals that switched them on,
and those become a nogood: the search learns instead of proposing the same
combination again. When it is satisfiable, its solution gives the times and
values of the plan (clingo-lpx's values ignore the polynomials).
"""
from __future__ import annotations

import functools
import operator
import time
from fractions import Fraction

import clingo

from ..encode.flows import FlowModel, switch
from ..encode.names import integer
from . import polynomial as P
from .polynomial import RationalPoly
from .derived import constraints
from .linear import solve_linear_system
from .interval import refute
from .numeric import solve as numeric
from .system import EQ, Residual, System, all_reasons
from ..record import record

CHECK_TIMEOUT_MS = 20_000
COUNTERS = ("checks", "nogoods", "temporary nogoods", "z3 calls", "unknown", "numeric failures",
            "refuted by bounds", "time")


@record
class _Linear:
    """A clingo-lpx ``&sum`` atom: elements (condition literals, coefficient,
    variable), relation and bound; ``conditions`` lists the literals of all
    the elements' conditions (mostly none: the grounder resolves facts)."""
    literal: int
    elements: list[tuple[tuple[int, ...], Fraction, str]]
    op: str
    bound: Fraction
    conditions: tuple[int, ...] = ()


class NonlinearTheory:
    """A clingo propagator for the polynomial constraints of a task."""

    def __init__(self, flows: FlowModel, linear_values, approximation=None,
                 derived: dict | None = None):
        self.flows = flows
        # thread id -> clingo-lpx's assignment in that thread by variable name
        # (its check runs before this one's): a solution of the linear
        # constraints, where the numerical method starts. Solving the
        # residual's linear part afresh in a new clingo-lpx took longer than
        # the descent on many a failed check.
        self.linear_values = linear_values
        # derived values (casplan/encode/derived.py) by ident, shared with the
        # encoding, which a refinement may extend
        self.derived = {} if derived is None else derived
        self.approximation = approximation      # constraints of discretised contexts
        self.linear: list[_Linear] = []
        self.literals: dict[int, None] = {}     # the distinct literals of ``linear``
        # inflow / inflow_at atoms: literal, symbol, whether their context is
        # discretised (what is proven there holds at the current resolution only)
        self.flow_atoms: list[tuple[int, clingo.Symbol, bool]] = []
        # derive atoms: literal, symbol
        self.derive_atoms: list[tuple[int, clingo.Symbol]] = []
        # active(S,T) atoms (for switched contexts): (source term, step) -> literal
        self.activity: dict[tuple[str, int], int] = {}
        # shared by the solver threads: an entry depends only on its key, so two
        # threads that build one at once store equal values
        self.cache: dict = {}
        # per solver thread (clingo passes its id to check): the solution of its
        # last accepted check, or None; and its counters, which two threads would
        # otherwise update at once (``+=`` is not atomic across threads)
        self.solutions: dict[int, dict[str, Fraction] | None] = {}
        self.counters: list[dict[str, float]] = []
        self.deadline: float | None = None      # perf_counter time at which to give up
        self._seen: set[int] = set()
        self._known: set[clingo.Symbol] = set()

    # ------------------------------------------------------------ clingo hooks

    def init(self, init: clingo.PropagateInit) -> None:
        init.check_mode = clingo.PropagatorCheckMode.Total
        while len(self.counters) < init.number_of_threads:
            self.counters.append({**dict.fromkeys(COUNTERS, 0), "time": 0.0})
        for atom in init.theory_atoms:
            literal = atom.literal
            if literal in self._seen:
                continue
            # the printed atom in one call: reading its terms through clingo's
            # API took some 50 calls per atom, most of the theory's time
            text = str(atom)
            if text.startswith("&sum{"):
                self._seen.add(literal)
                c = _read_sum(init, atom, literal, text)
                self.linear.append(c)
                self.literals[c.literal] = None
        for name, arity in (("inflow", 2), ("inflow_at", 5)):
            for sa in init.symbolic_atoms.by_signature(name, arity):
                sym = sa.symbol
                if sym not in self._known:
                    self._known.add(sym)
                    discretised = self.flows.contexts[sym.arguments[0].number].discretised
                    self.flow_atoms.append((init.solver_literal(sa.literal), sym, discretised))
        if any(c.switched for c in self.flows.contexts.values()):
            for sa in init.symbolic_atoms.by_signature("active", 2):
                source, step = sa.symbol.arguments
                self.activity[str(source), step.number] = init.solver_literal(sa.literal)
        for sa in init.symbolic_atoms.by_signature("derive", 3):
            sym = sa.symbol
            if sym not in self._known:
                self._known.add(sym)
                self.derive_atoms.append((init.solver_literal(sa.literal), sym))

    def check(self, control: clingo.PropagateControl) -> None:
        true = control.assignment.is_true
        flows = [f for f in self.flow_atoms if true(f[0])]
        derives = [d for d in self.derive_atoms if true(d[0])]
        thread = control.thread_id
        if not flows and not derives:
            self.solutions[thread] = None
            return
        started = time.perf_counter()
        counts = self.counters[thread]
        counts["checks"] += 1
        on = set(filter(true, self.literals))   # many constraints share a literal
        system, reasons, approximate = System(), [], 0
        for index, c in enumerate(self.linear):
            if c.literal in on:
                present = None
                reason = [c.literal]
                if c.conditions:
                    present = tuple(k for k, (cond, _, _) in enumerate(c.elements)
                                    if all(map(true, cond)))
                    reason += [lit if true(lit) else -lit for lit in c.conditions]
                system.add(self._linear(index, c, present), c.op, 1 << len(reasons))
                reasons.append(reason)
        for lit, sym, discretised in flows:
            active, switches = self._switches(sym, true)
            for poly, op, defines in self._flow(sym, active):
                system.add(poly, op, 1 << len(reasons), defines)
            if discretised:
                approximate |= 1 << len(reasons)
            reasons.append([lit, *switches])
        for lit, sym in derives:
            for poly, op, defines in self._derive(sym):
                system.add(poly, op, 1 << len(reasons), defines)
            reasons.append([lit])
        conflict, proven, self.solutions[thread] = self._solve(system.reduce(), bool(approximate),
                                                              counts, thread)
        counts["time"] += time.perf_counter() - started
        if conflict is None:
            return
        counts["nogoods"] += 1
        nogood = sorted({-lit for i in range(conflict.bit_length()) if conflict >> i & 1
                         for lit in reasons[i]})
        # a conflict that was not proven, or involves a discretised flow (so it
        # holds at this resolution only), is forgotten after this search: the
        # search's "no plan" then proves nothing (``skipped``)
        temporary = not proven or bool(conflict & approximate)
        counts["temporary nogoods"] += temporary
        if control.add_clause(nogood, tag=temporary):
            control.propagate()

    # ------------------------------------------------------------ solving

    def solution(self, thread: int) -> dict[str, Fraction] | None:
        """The values of the answer set that solver thread ``thread`` found, where
        the polynomials decided them (None: clingo-lpx's values stand)."""
        return self.solutions.get(thread)

    def _solve(self, residual: Residual, approximate: bool, counts: dict[str, float],
               thread: int) -> tuple[int | None, bool, dict[str, Fraction] | None]:
        """Solve a reduced system: (None, True, values), or the reasons of a
        conflict, whether it was proven, and None; ``counts``: the thread's counters."""
        if residual.conflict is not None:
            return residual.conflict, True, None
        if residual.linear:
            free = _solve_linear(residual.constraints)
            if free is not None:
                return None, True, residual.values(free)
        # bounds refute most hopeless systems at a fraction of a failed descent,
        # with a smaller conflict
        refuted = refute(residual.constraints)
        if refuted is not None:
            counts["refuted by bounds"] += 1
            return refuted, True, None
        # a numerical solution is enough: the plan is validated anyway, and it
        # spares loading Z3 where the search never needs a proof from it
        start = self.linear_values(thread)
        # exact flows aim 1e-3 (relative) inside their bounds too: a fuel level
        # that just meets a checkpoint dips below 0 right beside it, and each
        # further expansion would only move the dip a little; where there is
        # less room, Z3's model on the bound is kept
        margin = self.approximation.margin if approximate and self.approximation else 1e-3
        found = numeric(residual.constraints, start, margin)
        if found is not None:
            return None, True, residual.values(found)
        if approximate or _calls(residual.constraints):
            # Z3 cannot evaluate sin, cos or exp; on discretised flows it rarely
            # decides within a second, nlsat can then run on for long after its
            # timeout, and what it would prove holds only at this resolution
            # anyway: a failure skips the assignment for this search
            counts["numeric failures"] += 1
            return all_reasons(residual.constraints), False, None
        counts["z3 calls"] += 1
        from .z3check import solve      # lazy: loading Z3 takes longer than most plans
        timeout = CHECK_TIMEOUT_MS
        if self.deadline is not None:
            timeout = min(timeout, int(1000 * (self.deadline - time.perf_counter())))
        outcome, found = solve(residual.constraints, timeout)
        if outcome == "sat":
            # Z3's models lie on the bounds (a fuel level of exactly 0 at the
            # bottom of its curve), which the validator's floats can tip over;
            # from there the numerical method finds one inside by its margin
            return None, True, residual.values(numeric(residual.constraints, found, margin, restarts=0)
                                              or found)
        if outcome == "unknown":                 # give up on this assignment
            counts["unknown"] += 1
        return found, outcome == "unsat", None

    # ------------------------------------------------------------ constraints

    def _linear(self, index: int, c: _Linear, present: tuple[int, ...] | None) -> RationalPoly:
        """The polynomial of constraint ``index`` with the elements ``present``
        (None: all)."""
        key = (index, present)
        found = self.cache.get(key)
        if found is None:
            coeffs: dict[str, Fraction] = {}
            for k in range(len(c.elements)) if present is None else present:
                _, coeff, var = c.elements[k]
                coeffs[var] = coeffs[var] + coeff if var in coeffs else coeff
            found = self.cache[key] = P.linear(coeffs, -c.bound)
        return found

    def _switches(self, sym: clingo.Symbol, true) -> tuple[tuple[str, ...], list[int]]:
        """For a switched context (casplan/encode/flows.py): the sources active in
        the step of ``sym`` and the literals that say so (true ones, and the
        negations of false ones); else nothing."""
        ctx = self.flows.contexts[sym.arguments[0].number]
        if not ctx.switched:
            return (), []
        step = sym.arguments[1 if sym.name == "inflow" else 2].number
        active, literals = [], []
        for source in ctx.switched:
            lit = self.activity.get((source, step))
            if lit is not None:
                on = true(lit)
                literals.append(lit if on else -lit)
                if on:
                    active.append(source)
        return tuple(active), literals

    def _flow(self, sym: clingo.Symbol, active: tuple[str, ...] = ()) \
            -> list[tuple[RationalPoly, str, str | None]]:
        """The constraints of ``inflow(X,T)`` (the contribution of context X in
        step T) or ``inflow_at(X,x,T,P,Q)`` (the same up to P/Q of step T);
        ``active``: the sources of a switched context active in the step."""
        args = [a.number for a in sym.arguments]
        ctx = self.flows.contexts[args[0]]
        key = (sym, active, self.approximation.substeps) if ctx.discretised else (sym, active)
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
        if ctx.switched:
            ctx = switch(ctx, active)
        if ctx.exact:
            found = [(P.add(P.variable(target), P.of_flow(ctx.poly, duration, start), Fraction(-1)),
                      EQ, None)]
        else:
            found = self.approximation(ctx, target, duration, start, str(at))
        self.cache[key] = found
        return found

    def _derive(self, sym: clingo.Symbol) -> list[tuple[RationalPoly, str, str | None]]:
        """The constraints of ``derive(aux(K),X,T)``: X is derived value K."""
        found = self.cache.get(sym)
        if found is None:
            derived = self.derived[sym.arguments[0].arguments[0].number]
            found = self.cache[sym] = constraints(derived, sym.arguments[1])
        return found

    def skipped(self) -> int:
        """How many assignments the searches so far skipped without a proof
        (temporary nogoods), over the solver threads."""
        return sum(c["temporary nogoods"] for c in self.counters)

    def statistics(self) -> dict:
        """The counters summed over the solver threads (time: the threads' total,
        more than the wall time when they check at once)."""
        total = {k: sum(c[k] for c in self.counters) for k in COUNTERS}
        return {k: round(v, 4) if isinstance(v, float) else v for k, v in total.items()}


def _calls(constraints) -> bool:
    """Whether ``constraints`` call sin, cos, exp, ... (casplan/solve/polynomial.py)."""
    return any(P.called(x) for p, *_ in constraints for m in p for x, _ in m)


def _solve_linear(constraints) -> dict[str, Fraction] | None:
    """A solution of a linear residual (clingo-lpx on it alone), or None."""
    lines = []
    for p, op, *_ in constraints:
        terms = [f"{integer(c.numerator)}/{integer(c.denominator)}*{m[0][0]}" for m, c in p.items() if m]
        k = -p.get(P.ONE, Fraction(0))
        lines.append(f"&sum{{ {'; '.join(terms)} }} {op} {integer(k.numerator)}/{integer(k.denominator)}.")
    return solve_linear_system(lines)


def _read_sum(init: clingo.PropagateInit, atom: clingo.TheoryAtom, literal: int,
              text: str) -> _Linear:
    """A ``&sum`` atom (program literal ``literal``) from its printed form
    ``&sum{e1;e2;...}op bound``."""
    body, _, guard = text[5:].rpartition("}")
    relation = len(guard) - len(guard.lstrip("<>="))
    elements, conditions = [], ()
    if ":" in body:     # conditional elements: their literals from clingo
        elements = [(tuple(map(init.solver_literal, e.condition)),
                     *_element(str(e).partition(":")[0])) for e in atom.elements]
        conditions = tuple(lit for cond, _, _ in elements for lit in cond)
    elif body:
        elements = [((), *_element(e)) for e in body.split(";")]
    return _Linear(init.solver_literal(literal), elements, guard[:relation],
                   _value(guard[relation:]), conditions)


_CONSTANT = '()-+*/"0123456789'      # what the operations around a variable consist of


def _element(text: str) -> tuple[Fraction, str]:
    """(coefficient, variable) of a printed ``&sum`` element: ``x``, ``(-t)``
    or ``(c*t)`` for a constant c. clingo prints every operation in
    parentheses, and a variable is a function term, which starts with a
    letter: the operations around it are the text before it, and their
    closing parentheses all that follows it."""
    start = len(text) - len(text.lstrip(_CONSTANT))
    prefix = text[:start]
    end = len(text) - prefix.count("(") + prefix.count(")")
    if start == len(text) or text[end:] != ")" * (len(text) - end):
        raise ValueError(f"not a linear term: {text}")
    return _coefficient(prefix), text[start:end]


@functools.cache
def _coefficient(prefix: str) -> Fraction:
    """The product of the operations ``(-`` and ``(c*`` before a variable."""
    coeff = Fraction(1)
    while prefix:
        if prefix[0] != "(":
            raise ValueError(f"not a linear term: {prefix}...")
        depth = 0
        for star, char in enumerate(prefix):
            depth += (char == "(") - (char == ")")
            if char == "*" and depth == 1:
                coeff *= _value(prefix[1:star])
                prefix = prefix[star + 1:]
                break
        else:
            if prefix[1:2] != "-":
                raise ValueError(f"not a linear term: {prefix}...")
            coeff, prefix = -coeff, prefix[2:]
    return coeff


@functools.cache
def _value(text: str) -> Fraction:
    """The value of a printed constant theory term (``3``, ``-3``, ``(-3)``,
    ``(P/Q)``, ``((-P)/Q)``; an integer may be a decimal string,
    casplan/encode/names.py)."""
    value, end = _operand(text + " ", 0)       # " " ends the text
    if end != len(text):
        raise ValueError(f"not a number: {text}")
    return value


_OPERATIONS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}


def _operand(text: str, i: int) -> tuple[Fraction, int]:
    """The value of the term at ``text[i]`` and the index after it: an
    integer (or a decimal string), possibly signed, or an operation in
    parentheses."""
    char = text[i]
    if char == "-":
        value, i = _operand(text, i + 1)
        return -value, i
    if char == '"':
        end = text.index('"', i + 1)
        return Fraction(int(text[i + 1:end])), end + 1
    if char != "(":
        end = i
        while text[end].isdigit():
            end += 1
        return Fraction(int(text[i:end])), end
    value, i = _operand(text, i + 1)
    if text[i] in _OPERATIONS:
        right, j = _operand(text, i + 1)
        value, i = _OPERATIONS[text[i]](value, right), j
    if text[i] != ")":
        raise ValueError(f"not a number: {text[:-1]}")
    return value, i + 1
