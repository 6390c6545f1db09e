"""Conditions and comparisons as facts: disjunctive normal forms over Boolean
literals and linear constraints.

A comparison ``left op right`` is read as ``sum(a_i * x_i) op k`` (the linear
form of ``left - right``). Two readings are needed:

- a *requirement* (precondition, invariant, goal) is encoded exactly; a strict
  ``<`` becomes ``<= k - margin`` (clingo-lpx is run without its strict mode, so
  every value it returns is a plain rational);
- a *switch* (the condition of a process or event, under must semantics) is
  where the validator sees the condition change. It compares with VAL's fixed
  slack (``x > c`` holds from ``x > c - slack`` on; no slack under exact
  semantics, casplan/semantics.py), so the encoding puts the switching points
  there too, with the truth value and its negation each given as written and
  as closure (for the two ends of a step).
"""
from __future__ import annotations

from fractions import Fraction
from itertools import product

from ..errors import UnsupportedError
from ..record import record
from ..expr import (NEGATED, And, Atom, Compare, Condition, Fluent, Not, Or, linear_form,
                         push_negation)
from .derived import ELAPSED, Derived, DerivedValues
from .names import Names, rational

MAX_DISJUNCTS = 64

# a Boolean literal (atom, positive?) or a comparison
Literal = tuple[Atom, bool] | Compare


@record(frozen=True)
class Linear:
    """``sum(coeffs[x] * x) op bound`` with op in le, ge, eq."""
    coeffs: tuple[tuple[Fluent, Fraction], ...]
    op: str
    bound: Fraction


@record(frozen=True)
class Switch:
    """One half-space of a process or event condition: holds (as written at the
    start of a step, closed at its end) or is false (likewise, and without the
    slack, where the validator compares exactly); ``edge`` and ``false_edge``:
    it holds, is false, closed at the bound itself (where the validator sees a
    flow cross it)."""
    true: Linear
    true_closed: Linear
    false: Linear
    false_closed: Linear
    false_exact: Linear
    edge: Linear
    false_edge: Linear


def linear(cmp: Compare, derive=None) -> tuple[dict[Fluent, Fraction], Fraction] | None:
    """``(coeffs, k)`` with ``cmp`` equivalent to ``coeffs . x  op  k``; None when
    the comparison is constant. A non-linear one is ``aux >= k`` (or another
    op) for the derived value ``derive(expression, what)`` of its difference
    (casplan/encode/derived.py); without ``derive``, UnsupportedError."""
    difference = cmp.difference()
    form = linear_form(difference)
    if form is None:
        if derive is None:
            raise UnsupportedError(f"the comparison {cmp} is not linear")
        return {derive(difference, f"the comparison {cmp}"): Fraction(1)}, Fraction(0)
    coeffs, const = form
    if not coeffs:
        return None
    return coeffs, -const


def constant_truth(cmp: Compare) -> bool:
    form = linear_form(cmp.difference())
    value = form[1]
    return {"<": value < 0, "<=": value <= 0, "=": value == 0, ">=": value >= 0,
            ">": value > 0}[cmp.op]


def requirement(cmp: Compare, margin: Fraction, derive=None) -> Linear | bool:
    """The exact linear constraint of a required comparison (or its constant
    truth); ``derive`` as for ``linear``."""
    form = linear(cmp, derive)
    if form is None:
        return constant_truth(cmp)
    coeffs, k = form
    key = tuple(sorted(coeffs.items(), key=lambda i: str(i[0])))
    op, bound = {"<": ("le", k - margin), "<=": ("le", k), "=": ("eq", k),
                 ">=": ("ge", k), ">": ("ge", k + margin)}[cmp.op]
    return Linear(key, op, bound)


def with_room(linear: Linear, room: Fraction) -> Linear | None:
    """``linear`` kept ``room`` inside its bound (None for an equality, which
    has no inside): what a requirement becomes where the plan found met it so
    closely that printing its times in decimal broke it."""
    if linear.op == "eq":
        return None
    shift = -room if linear.op == "le" else room
    return Linear(linear.coeffs, linear.op, linear.bound + shift)


def switches(cmp: Compare, slack: Fraction, margin: Fraction, derive=None) \
        -> list[Switch] | bool:
    """The half-spaces of a process or event comparison, at the validator's
    switching points (``=`` is two half-spaces); ``derive`` as for ``linear``."""
    form = linear(cmp, derive)
    if form is None:
        return constant_truth(cmp)
    coeffs, k = form
    key = tuple(sorted(coeffs.items(), key=lambda i: str(i[0])))

    def lower(shift: Fraction, strict: bool) -> Switch:     # x >= k (x > k if strict)
        bound = k - shift
        return Switch(Linear(key, "ge", bound + margin if strict else bound),
                      Linear(key, "ge", bound),
                      Linear(key, "le", bound if strict else bound - margin),
                      Linear(key, "le", bound),
                      Linear(key, "le", k if strict else k - margin),
                      Linear(key, "ge", k), Linear(key, "le", k))

    def upper(shift: Fraction, strict: bool) -> Switch:     # x <= k (x < k if strict)
        bound = k + shift
        return Switch(Linear(key, "le", bound - margin if strict else bound),
                      Linear(key, "le", bound),
                      Linear(key, "ge", bound if strict else bound + margin),
                      Linear(key, "ge", bound),
                      Linear(key, "ge", k if strict else k + margin),
                      Linear(key, "le", k), Linear(key, "ge", k))

    if cmp.op in (">", ">="):
        return [lower(slack, cmp.op == ">")]
    if cmp.op in ("<", "<="):
        return [upper(slack, cmp.op == "<")]
    return [lower(slack, False), upper(slack, False)]


def dnf(cond: Condition) -> list[list[Literal]]:
    """Disjunctive normal form of a ground condition (literals and comparisons)."""
    def walk(c: Condition) -> list[list[Literal]]:
        if isinstance(c, Atom):
            return [[(c, True)]]
        if isinstance(c, Not):
            return [[(c.arg, False)]]
        if isinstance(c, Compare):
            if c.op == "!=":          # a negated equality: one side or the other
                return [[Compare("<", c.left, c.right)], [Compare(">", c.left, c.right)]]
            return [[c]]
        if isinstance(c, And):
            out: list[list[Literal]] = [[]]
            for part in c.args:
                out = [a + b for a, b in product(out, walk(part))]
                if len(out) > MAX_DISJUNCTS:
                    raise UnsupportedError(f"the condition {cond} has too many disjuncts; at most "
                                           f"{MAX_DISJUNCTS} are supported")
            return out
        if isinstance(c, Or):
            return [d for part in c.args for d in walk(part)]
        raise UnsupportedError(f"the condition {c} is not supported")
    return walk(push_negation(cond))


def exclusive_dnf(cond: Condition) -> list[list[Literal]]:
    """A DNF of ``cond`` whose disjuncts exclude each other. The first disjunct
    D1 = l1 and l2 ... is kept; each later one is taken only where D1 fails,
    split by the first literal of D1 that fails: (not l1) and ..., l1 and
    (not l2) and ..., and so on, recursively."""
    def split(forms: list[list[Literal]]) -> list[list[Literal]]:
        if not forms:
            return []
        first, rest = forms[0], forms[1:]
        out = [first]
        for i, lit in enumerate(first):
            for negation in dnf(push_negation(_condition(lit), True)):
                branch = first[:i] + negation
                out += split([c for c in (_conjoin(branch, d) for d in rest) if c is not None])
        if len(out) > MAX_DISJUNCTS:
            raise UnsupportedError(f"the condition {cond} has too many disjuncts; at most "
                                   f"{MAX_DISJUNCTS} are supported")
        return out
    return split(dnf(cond))


def _condition(lit: Literal) -> Condition:
    if isinstance(lit, Compare):
        return lit
    atom, positive = lit
    return atom if positive else Not(atom)


def _conjoin(a: list[Literal], b: list[Literal]) -> list[Literal] | None:
    """The conjunction of two lists of literals; None when it has a Boolean
    literal and its negation, or a comparison and its negation."""
    out = list(a)
    for lit in b:
        if lit not in out:
            out.append(lit)
    for lit in out:
        if isinstance(lit, Compare):
            if Compare(NEGATED[lit.op], lit.left, lit.right) in out:
                return None
        elif (lit[0], not lit[1]) in out:
            return None
    return out


class ConditionFacts:
    """Numbers conditions and linear constraints and writes their facts:
    ``cond(C)``, ``disj(C,K)``, ``pos(C,K,F)``, ``neg(C,K,F)``, ``num(C,K,L)``,
    ``lin(L,Op,P,Q)``, ``coef(L,N,P,Q)`` and (estim) ``test(L,N,Op,B)``."""

    # the predicates of those facts (a refinement may add a condition later)
    PREDICATES = ("cond", "disj", "pos", "neg", "num", "lin", "coef", "test")

    def __init__(self, names: Names, margin: Fraction, slack: Fraction,
                 tracked: dict[Fluent, int] | None = None):
        self.names = names
        self.tracked = tracked or {}          # estim: fluent -> scale of its ASP value
        self.margin = margin
        self.slack = slack
        self.lines: list[str] = []
        self.lins: dict[Linear, int] = {}
        self.tests: set[int] = set()          # lins written as estim's test facts
        self.conds: dict[Condition, int | None] = {}
        self.never: set[int] = set()          # conditions with no disjunct
        self.taken = 0                        # lines already handed out
        self.derive = DerivedValues(self.fluent, self.lines)

    def take_new(self) -> list[str]:
        """The facts written since the last call."""
        new, self.taken = self.lines[self.taken:], len(self.lines)
        return new

    def lin(self, linear: Linear, plain: bool = False) -> int:
        """The id of ``linear``, with its facts written the first time; ``plain``:
        a ``lin`` fact even where estim's ``test`` would do (for a refinement
        that writes the constraint rules of its ``lin`` itself)."""
        known = self.lins.get(linear)
        if known is not None:
            if plain and known in self.tests:
                self.tests.discard(known)
                self.lines.append(f"lin({known},{linear.op},{rational(linear.bound)}).")
            return known
        ident = self.lins[linear] = len(self.lins)
        test = None if plain else self.test(linear)
        if test is not None:
            self.tests.add(ident)
            self.lines.append(f"test({ident},{test}).")
        else:
            self.lines.append(f"lin({ident},{linear.op},{rational(linear.bound)}).")
        for fluent, coeff in linear.coeffs:
            self.lines.append(f"coef({ident},{self.fluent(fluent)},{rational(coeff)}).")
        return ident

    def test(self, linear: Linear) -> str | None:
        """``N,Op,B`` when ``linear`` compares one tracked fluent with an integral
        scaled bound (estim), else None."""
        if len(linear.coeffs) != 1 or linear.coeffs[0][0] not in self.tracked:
            return None
        fluent, coeff = linear.coeffs[0]
        bound = linear.bound / coeff * self.tracked[fluent]
        if bound.denominator != 1:
            return None
        op = {"le": "ge", "ge": "le"}.get(linear.op, linear.op) if coeff < 0 else linear.op
        return f"{self.fluent(fluent)},{op},{bound}"

    def fluent(self, fluent: Fluent | Derived) -> str:
        if isinstance(fluent, Derived):
            return str(fluent)
        if fluent.name == ELAPSED:
            return f"elapsed({fluent.args[0]})"
        return self.names.term(fluent.name, fluent.args)

    def atom(self, atom: Atom) -> str:
        return self.names.term(atom.name, atom.args)

    def condition(self, cond: Condition) -> int | None:
        """The id of a required condition; None when it always holds (a condition
        that never holds has an id with no disjunct)."""
        if cond in self.conds:
            return self.conds[cond]
        disjuncts = []
        for literals in dnf(cond):
            kept = []
            for lit in literals:
                if isinstance(lit, Compare):
                    req = requirement(lit, self.margin, self.derive)
                    if req is False:
                        break
                    if req is not True:
                        kept.append(req)
                else:
                    kept.append(lit)
            else:
                if not kept:
                    self.conds[cond] = None
                    return None
                disjuncts.append(kept)
        ident = self.conds[cond] = len(self.conds)
        self.lines.append(f"cond({ident}).")
        if not disjuncts:
            self.never.add(ident)
        for k, kept in enumerate(disjuncts, 1):
            self.lines.append(f"disj({ident},{k}).")
            for lit in kept:
                if isinstance(lit, Linear):
                    self.lines.append(f"num({ident},{k},{self.lin(lit)}).")
                else:
                    atom, positive = lit
                    self.lines.append(f"{'pos' if positive else 'neg'}({ident},{k},{self.atom(atom)}).")
        return ident

    @staticmethod
    def pieces(term: str, cond: Condition) -> list[tuple[str, list[Literal]]]:
        """The parts a process or event ``term`` acts as, each with a conjunctive
        condition (its literals): itself, or where its condition is a
        disjunction, one part ``piece(term,K)`` per disjunct of an exclusive
        DNF; at most one part holds at any time, so together they are active,
        or fire, exactly when the original would."""
        forms = exclusive_dnf(cond)
        if len(forms) == 1:
            return [(term, forms[0])]
        return [(f"piece({term},{k})", form) for k, form in enumerate(forms, 1)]

    def must(self, term: str, literals: list[Literal], open_intervals: bool = False) -> bool:
        """Facts for the conjunctive condition of a process or event ``term``: its
        Boolean part ``must(X,C)`` and its half-spaces ``numcond(X,J,L,Lc)`` and
        ``falsifier(X,J,L,Lc)``. False when the condition can never hold.
        ``open_intervals`` (a process under exact semantics): also
        ``open_true(X,J,S)`` and ``open_false(X,J,S)`` for a strict half-space
        and a strict negation, S the same comparison of the sum of a step's two
        end values with twice the bound (base.lp, processes)."""
        booleans: list[tuple[Atom, bool]] = []
        halves: list[Switch] = []
        for lit in literals:
            if isinstance(lit, Compare):
                found = switches(lit, self.slack, self.margin, self.derive)
                if found is False:
                    return False
                if found is not True:
                    halves.extend(found)
            else:
                booleans.append(lit)
        ident = len(self.conds)
        self.conds[("must", term)] = ident
        self.lines.append(f"must({term},{ident}).")
        for atom, positive in booleans:
            self.lines.append(f"{'pos' if positive else 'neg'}({ident},1,{self.atom(atom)}).")
        for j, half in enumerate(halves, 1):
            self.lines.append(f"numcond({term},{j},{self.lin(half.true)},{self.lin(half.true_closed)}).")
            self.lines.append(f"falsifier({term},{j},{self.lin(half.false)},{self.lin(half.false_closed)}).")
            self.lines.append(f"falsifier_exact({term},{j},{self.lin(half.false_exact)}).")
            self.lines.append(f"edge({term},{j},{self.lin(half.edge)},{self.lin(half.false_edge)}).")
            if open_intervals:
                for name, strict, closed in (("open_true", half.true, half.true_closed),
                                             ("open_false", half.false, half.false_closed)):
                    if strict != closed:
                        both = Linear(closed.coeffs, closed.op,
                                      2 * closed.bound + (strict.bound - closed.bound))
                        self.lines.append(f"{name}({term},{j},{self.lin(both, plain=True)}).")
        return True
