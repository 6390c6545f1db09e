"""How a source's rate of change becomes its contribution over a step.

Within a step the active sources are fixed, so what a source adds to a fluent
is the integral of its rate along the flows of that step. By kind of rate:

- a constant k: ``rate(S,N,P,Q)``, the contribution is k times the duration;
- linear in discrete fluents that estim tracks (the car's v' = a): the factor
  is computed by ASP in every step (``lrate``), the contribution stays linear;
- a constant multiple of another rate of the same source (the fuel that leaves
  a tank reaches the generator): ``ratio``, linear in that other contribution,
  which gives clingo-lpx the conservation law for pruning;
- otherwise the integral depends on which of the sources that drive the fluents
  the rate reads are active. Each combination is a context X (``flow(S,N,X)``,
  the sources ``flow_in(X,_)`` active, ``flow_out(X,_)`` not): only these cross
  terms couple, so contexts are per source and fluent, not per set of all
  active sources. With the closed-form flows (``casplan.task.dynamics``) the
  contribution in a context is a polynomial in the step's duration over the
  step's start values, exact, for the non-linear theory, or an exact integral
  with sin, cos and exp (``Context.integral``). When the flows have no closed
  form (drag that grows with the speed it slows, a division by a changing
  fluent) the context is discretised (``casplan.solve.approximate``) and a
  plan that uses it is approximate until the validator accepts it.

Copies of a durative action that run at once (casplan/encode/overlap.py) add
their rates as many times: ASP multiplies constant and tracked rates by their
number in each step (``copies(S,T,K)``), and a context also fixes how many
copies of its sources run (``flow_copies(X,S,K)``), at most MAX_COPIES each
(``max_copies``, for every action that may overlap), since every number is a
flow of its own.
"""
from __future__ import annotations

from fractions import Fraction
from functools import cached_property
from itertools import combinations, product
from math import lcm

from ..errors import UnsupportedError
from ..record import field, record, replace
from ..task.dynamics import (ExprPoly, antiderivative, closed_form, integral, linear_antiderivative,
                             total_rates)
from ..expr import Expr, Fluent, Num, Op, degree, fluents_of, linear_form, simplify, uses_duration
from ..task.model import Rate
from .names import rational

MAX_CONTEXT_SOURCES = 6      # other sources a contribution may depend on (2^6 contexts)
# the fluent-like activity (1 or 0 in a step) of a source in a switched
# context's rates (no PDDL name starts with "?")
ACTIVE = "?active"
MAX_COPIES = 2               # copies of a durative action at once


@record(frozen=True, eq=False)
class Context:
    """Source ``source``'s contribution to ``fluent`` while the sources
    ``present`` are active and ``absent`` are not, the sources in ``copies``
    with that many copies in progress (the others with one)."""
    ident: int
    source: str                      # ASP term of the source
    fluent: Fluent
    rate: Expr                       # the source's rate on the fluent, times its copies
    present: tuple[str, ...]
    absent: tuple[str, ...]
    rates: dict[Fluent, Expr]        # total rates of the fluents the rate depends on
    poly: ExprPoly | None                # the exact contribution in the elapsed time t, or None
    copies: tuple[tuple[str, int], ...] = ()
    # a switched context: these sources' rates count times their activity
    # (Fluent(ACTIVE, (source,)), 1 or 0 in each step), which the theory reads
    # off the answer, instead of a context per set of them
    switched: tuple[str, ...] = ()

    @property
    def exact(self) -> bool:
        return self.poly is not None

    @cached_property
    def integral(self) -> Expr | None:
        """The contribution in the elapsed time t in closed form with sin, cos
        or exp (casplan.task.dynamics.antiderivative), or along linear flows
        with constant coefficients (linear_antiderivative: rates affine in
        their own fluents, velocities that turn), where it is no polynomial,
        else None."""
        if self.poly is not None:
            return None
        flows = closed_form(self.rates)
        if flows is None:
            return linear_antiderivative(self.rate, self.rates)
        return antiderivative(self.rate, flows)

    @property
    def discretised(self) -> bool:
        """Whether the contribution is split into sub-steps
        (casplan/solve/approximate.py): neither polynomial nor integrated."""
        return self.poly is None and self.integral is None


@record
class FlowModel:
    """The contexts of the task's non-linear contributions, for the theory."""
    contexts: dict[int, Context] = field(default_factory=dict)
    terms: dict[Fluent, str] = field(default_factory=dict)     # fluent -> ASP term
    sources: dict[str, dict[Fluent, Expr]] = field(default_factory=dict)  # term -> its rates
    lines: list[str] = field(default_factory=list)
    kinds: dict[str, list[str]] = field(default_factory=dict)  # kind of contribution -> which
    # the changing fluents that the rate of a source on a fluent reads
    reads: dict[tuple[str, Fluent], set[Fluent]] = field(default_factory=dict)
    # the rates of the switched contexts, by their sources and fluents
    switched: dict[tuple, dict[Fluent, Expr]] = field(default_factory=dict)

    @property
    def nonlinear(self) -> bool:
        return bool(self.contexts)

    @property
    def approximate(self) -> bool:
        return any(not c.exact for c in self.contexts.values())


def encode_flows(sources: dict[str, tuple[Rate, ...]], fluent_class: dict[Fluent, str],
                 tracked: dict[Fluent, int], fluent_term,
                 overlapping: frozenset[str] = frozenset()) -> FlowModel:
    """The flow facts of the sources (term -> rates); ``fluent_term`` names a
    fluent; ``overlapping``: the durative actions whose copies may overlap."""
    model = FlowModel(terms={f: fluent_term(f) for f in fluent_class})
    continuous = {f for f, kind in fluent_class.items() if kind == "continuous"}
    rates: dict[str, dict[Fluent, Expr]] = {}
    for term, rs in sources.items():
        for r in rs:
            if uses_duration(r.rate):
                raise UnsupportedError(f"the rate of change {r} of ({term}) refers to ?duration; "
                                       "a rate may read fluents only",
                                       source=term)
        rates[term] = total_rates(rs)
    model.sources = rates
    drivers: dict[Fluent, set[str]] = {}
    for term, per_fluent in rates.items():
        for f in per_fluent:
            drivers.setdefault(f, set()).add(term)
    out = model.lines

    def note(kind: str, term: str, f: Fluent) -> None:
        model.kinds.setdefault(kind, []).append(f"{term}: {f}")

    for term, per_fluent in rates.items():
        groups: dict[Expr, list[tuple[Fluent, Fraction]]] = {}
        for f in sorted(per_fluent, key=str):
            rate = per_fluent[f]
            n = fluent_term(f)
            form = linear_form(rate)
            if form is not None and not form[0]:
                if form[1] != 0:
                    out.append(f"changes({term},{n}).")
                    out.append(f"rate({term},{n},{rational(form[1])}).")
                    note("constant", term, f)
                continue
            out.append(f"changes({term},{n}).")
            if form is not None and all(g in tracked for g in form[0]):
                _tracked_rate(out, term, n, form, tracked, fluent_term)
                note("linear in tracked fluents", term, f)
                continue
            factor, base = _factor(rate)
            groups.setdefault(base, []).append((f, factor))
        for base, members in groups.items():
            (first, k0), *others = members
            for f, k in others:
                out.append(f"ratio({term},{fluent_term(f)},{fluent_term(first)},{rational(k / k0)}).")
                note("multiple of another contribution", term, f)
            for ctx in _contexts(model, term, first, per_fluent[first], rates, drivers, continuous,
                                 overlapping):
                model.contexts[ctx.ident] = ctx
                out.append(f"flow({term},{fluent_term(first)},{ctx.ident}).")
                out.extend(f"flow_in({ctx.ident},{s})." for s in ctx.present)
                out.extend(f"flow_out({ctx.ident},{s})." for s in ctx.absent)
                out.extend(f"flow_copies({ctx.ident},{s},{k})." for s, k in ctx.copies)
                note("polynomial (exact)" if ctx.exact else "discretised (approximate)"
                     if ctx.discretised else "closed form (integral)", term,
                     first if len(ctx.present) + len(ctx.absent) + len(ctx.copies) == 0
                     else f"{first} with {', '.join(ctx.present) or 'no other source'}"
                          + "".join(f", {k} copies of {s}" for s, k in ctx.copies))
    return model


def _tracked_rate(out: list[str], term: str, n: str, form, tracked, fluent_term) -> None:
    """``lrate``: the rate c0 + sum c_m * m over tracked m is K/L with
    K = C0 + sum C_m * V_m, V_m the ASP value of m (its value times its scale)."""
    coeffs, const = form
    den = lcm(const.denominator, *((c / tracked[g]).denominator for g, c in coeffs.items()))
    out.append(f"lrate({term},{n},{den}).")
    if const:
        out.append(f"lrate_const({term},{n},{const * den}).")
    for g, c in sorted(coeffs.items(), key=lambda i: str(i[0])):
        out.append(f"lrate_coef({term},{n},{fluent_term(g)},{c / tracked[g] * den}).")


def _factor(expr: Expr) -> tuple[Fraction, Expr]:
    """``expr`` as a constant factor times a base expression."""
    if isinstance(expr, Op) and expr.op == "neg":
        k, base = _factor(expr.args[0])
        return -k, base
    if isinstance(expr, Op) and expr.op == "*":
        k = Fraction(1)
        rest = []
        for a in expr.args:
            if isinstance(a, Num):
                k *= a.value
            else:
                rest.append(a)
        if len(rest) == 1:
            k2, base = _factor(rest[0])
            return k * k2, base
        return k, Op("*", tuple(rest))
    return Fraction(1), expr


def _unapproximable(expr: Expr) -> str | None:
    """An operator of ``expr`` that a discretised flow cannot state
    (casplan/solve/approximate.py: + - * /, integer powers, square roots,
    sin, cos, exp and log can), or None."""
    if not isinstance(expr, Op):
        return None
    if expr.op == "^":
        k = expr.args[1]
        if not (isinstance(k, Num) and k.value.denominator == 1 and k.value >= 0):
            return "a power that is not a natural number"
    elif expr.op not in ("+", "-", "neg", "*", "/", "sqrt", "sin", "cos", "exp", "log"):
        return expr.op
    return next(filter(None, map(_unapproximable, expr.args)), None)


def _contexts(model: FlowModel, term: str, fluent: Fluent, rate: Expr,
              rates: dict[str, dict[Fluent, Expr]], drivers: dict[Fluent, set[str]],
              continuous: set[Fluent], overlapping: frozenset[str]) -> list[Context]:
    """One context per combination of the other sources that drive what ``rate``
    depends on (the fluents it reads, the fluents their rates read, ...), and
    per number of copies of each of those and of ``term`` that may overlap."""
    closure: set[Fluent] = set()
    pending = list(fluents_of(rate) & continuous)
    while pending:
        f = pending.pop()
        if f in closure:
            continue
        closure.add(f)
        for s in drivers.get(f, ()):
            if (s, f) not in model.reads:
                model.reads[s, f] = fluents_of(rates[s][f]) & continuous
            pending.extend(model.reads[s, f])
    others = sorted({s for f in closure for s in drivers.get(f, ())} - {term})
    if len(others) > MAX_CONTEXT_SOURCES and not overlapping & {term, *others}:
        return [_switched(model, term, fluent, rate, rates, closure, others)]
    if len(others) > MAX_CONTEXT_SOURCES:
        raise UnsupportedError(f"the rate {rate} of ({term}) on {fluent} depends on "
                               f"{len(others)} other sources (each set of them that may be "
                               f"active is a flow of its own); at most {MAX_CONTEXT_SOURCES} "
                               "are supported: the fluents a rate reads may be changed by at "
                               f"most {MAX_CONTEXT_SOURCES} other processes or durative "
                               "actions", source=term)
    found = []
    for size in range(len(others) + 1):
        for present in combinations(others, size):
            active = (term, *present)
            counted = [s for s in active if s in overlapping]
            for numbers in product(range(1, MAX_COPIES + 1), repeat=len(counted)):
                copies = dict(zip(counted, numbers))
                own = _times(copies.get(term, 1), rate)
                system = total_rates(Rate(f, _times(copies.get(s, 1), r))
                                     for s in active for f, r in rates[s].items() if f in closure)
                flows = closed_form(system)
                poly = integral(own, flows) if flows is not None else None
                if poly is not None and any(degree(c) is None for c in poly):
                    poly = None          # e.g. a division by a discrete fluent: not for Z3
                if poly is None:
                    for e in (rate, *system.values()):
                        bad = _unapproximable(e)
                        if bad:
                            raise UnsupportedError(f"the rate {rate} of ({term}) on {fluent} has "
                                                   f"no closed form and uses {bad}, which the "
                                                   "discretised flows cannot express (they take "
                                                   "+ - * /, natural powers, sqrt, sin, cos, exp "
                                                   "and log)", source=term)
                found.append(Context(len(model.contexts) + len(found), term, fluent, own,
                                     present, tuple(s for s in others if s not in present),
                                     system, poly, tuple(copies.items())))
    return found


def _switched(model: FlowModel, term: str, fluent: Fluent, rate: Expr,
              rates: dict[str, dict[Fluent, Expr]], closure: set[Fluent],
              others: list[str]) -> Context:
    """The one context of ``term``'s contribution to ``fluent`` when too many
    other sources drive what its rate reads for a context per set of them:
    each source's rates count times its activity in the step (``switch``
    gives the context of the sources active in a step)."""
    sources = tuple(sorted((term, *others)))
    key = (sources, frozenset(closure))
    system = model.switched.get(key)
    if system is None:
        for s in sources:
            for f, r in rates[s].items():
                bad = _unapproximable(r) if f in closure else None
                if bad:
                    raise UnsupportedError(f"the rate {r} of ({s}) on {f} uses {bad}, which "
                                           "the discretised flows cannot express (they take "
                                           "+ - * /, natural powers, sqrt, sin, cos, exp and "
                                           "log)", source=s)
        system = model.switched[key] = {
            f: Op("+", tuple(Op("*", (Fluent(ACTIVE, (s,)), rates[s][f]))
                             for s in sources if f in rates[s]))
            for f in closure}
    return Context(len(model.contexts), term, fluent, rate, (), (), system, None,
                   switched=sources)


def switch(ctx: Context, active: tuple[str, ...]) -> Context:
    """The switched context ``ctx`` in a step in which the sources ``active`` (of
    its ``switched``) are: the context of those sources, discretised."""
    on = set(active)
    rates = {f: [term.args[1] for term in e.args if term.args[0].args[0] in on]
             for f, e in ctx.rates.items()}
    return replace(ctx, present=tuple(s for s in active if s != ctx.source),
                   rates={f: simplify(Op("+", tuple(rs))) for f, rs in rates.items() if rs},
                   switched=())


def _times(k: int, expr: Expr) -> Expr:
    """``expr`` counted ``k`` times (the rate of k copies)."""
    return expr if k == 1 else Op("*", (Num(Fraction(k)), expr))
