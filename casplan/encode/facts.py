"""The task-specific part of the CASP encoding: a grounded task as facts for
``base.lp`` (which documents every predicate).

Also kept here: which ASP term stands for which operator, so that a plan can be
read off an answer set.
"""
from __future__ import annotations

import os
from fractions import Fraction
from functools import cached_property
from math import lcm

from ..errors import UnsupportedError
from ..record import field, record
from ..semantics import Semantics
from ..expr import Fluent, Op, comparisons_of, fluents_of, linear_form, uses_duration
from ..task.model import DurativeAction, Effect, Task
from .cascades import refiring
from .conditions import ConditionFacts, Linear
from .derived import ELAPSED, substitute_duration
from .flows import MAX_COPIES, FlowModel, encode_flows
from .interference import interference_facts
from .names import INT_LIMIT, Names, rational
from .overlap import overlapping
from .specialise import defined_names, parts, specialised
from .symmetry import interchangeable
from .variants import landmarks, tracked_fluents

BASE = os.path.join(os.path.dirname(__file__), "base.lp")
VARIANTS = ("basic", "heur", "estim")
# the predicates whose facts refinements may add after the encoding
# (casplan/refine/expansion.py): statements of base.lp that use them stay
LATER_FACTS = frozenset(ConditionFacts.PREDICATES) | {"checkpoint", "checkpoint_must"}


def base_program() -> str:
    """The domain-independent part of the encoding (base.lp)."""
    with open(BASE, encoding="utf-8") as file:
        return file.read()


@record(frozen=True)
class Options:
    """How to encode. ``separation``: least time between two steps with planned
    happenings (VAL's tolerance); ``slack``: the validator's comparison slack;
    ``margin``: how far a strict requirement stays from its bound;
    ``end_by_waiting``: the plan may end by waiting after its last happening;
    ``val_triggers``: changes to two instances of a function that a process or
    event compares interfere; ``open_intervals``: a process is active on the
    open interval of a step (all as casplan/semantics.py has them)."""
    variant: str = "basic"
    separation: Fraction = Fraction(1, 100)
    slack: Fraction = Fraction(1, 10_000)
    margin: Fraction = Fraction(1, 100_000)
    symmetry: bool = True
    idle_tail: bool = False      # plans may end before the last step
    end_by_waiting: bool = False
    val_triggers: bool = True
    open_intervals: bool = False


def options_for(semantics: Semantics, **options) -> Options:
    """The encoding options that ``semantics`` (casplan/semantics.py) asks
    for, with the other ``options`` as given."""
    return Options(slack=semantics.slack, end_by_waiting=semantics.end_by_waiting,
                   val_triggers=semantics.val_triggers, open_intervals=semantics.open_intervals,
                   **options)


@record
class Encoding:
    """The facts of one task, the operators behind the happening terms, and the
    condition numbering (refinements add conditions later)."""
    task: Task
    options: Options
    facts: str
    operators: dict[str, object]          # term -> Action | DurativeAction
    conditions: ConditionFacts
    flows: FlowModel = field(default_factory=FlowModel)
    terms: dict[str, str] = field(default_factory=dict)   # operator name -> term
    # a process or event with a disjunctive condition -> the terms of its parts
    pieces: dict[str, tuple[str, ...]] = field(default_factory=dict)
    # base.lp without the statements that cannot apply to this task, and how
    # many those are
    base: str = ""
    left_out: int = 0

    def __post_init__(self) -> None:
        self.terms = {op.name: term for term, op in self.operators.items()}

    @cached_property
    def step_parts(self) -> tuple[str, ...]:
        """The optional parts of ``base`` for step t (besides step and check)
        that still have statements: the ones to ground at every step."""
        return tuple(dict.fromkeys(name for name, params, body in parts(self.base)
                                   if params == ("t",) and name not in ("step", "check")
                                   and body.strip()))

    def program(self) -> str:
        """base.lp for this task and the facts: the whole multi-shot program."""
        return self.base + "\n#program base.\n" + self.facts


def constant_rate_scales(flows: FlowModel, overlapping: frozenset[str] = frozenset()) \
        -> dict[Fluent, int]:
    """The fluents that only constant rates change, each with the least common
    denominator of those rates (base.lp sums them as integers, ``net_rate``,
    those of the ``overlapping`` sources once per copy, MAX_COPIES at most)."""
    rates: dict[Fluent, list[tuple[Fraction, int]]] = {}
    changing: set[Fluent] = set()
    for term, per_fluent in flows.sources.items():
        copies = MAX_COPIES if term in overlapping else 1
        for f, rate in per_fluent.items():
            form = linear_form(rate)
            if form is None or form[0]:
                changing.add(f)
            elif form[1] != 0:
                rates.setdefault(f, []).append((form[1], copies))
    scales = {f: lcm(*(r.denominator for r, _ in rs)) for f, rs in rates.items() if f not in changing}
    return {f: scale for f, scale in scales.items()
            if sum(abs(r.numerator) * scale * k for r, k in rates[f]) <= INT_LIMIT}


def encode(task: Task, options: Options = Options()) -> Encoding:
    """The facts describing ``task`` (UnsupportedError, located at the domain
    file, for what the encoding cannot express)."""
    writer = _FactWriter(task, options)
    try:
        return writer.run()
    except UnsupportedError as error:
        error.location = (error.location or writer.locations.get(error.source or writer.current)
                          or task.domain_file)
        raise


class _FactWriter:
    def __init__(self, task: Task, options: Options):
        self.task = task
        self.options = options
        self.names = Names()
        self.tracked = tracked_fluents(task, [options.margin, options.slack]) \
            if options.variant == "estim" else {}
        self.conds = ConditionFacts(self.names, options.margin, options.slack, self.tracked)
        self.lines: list[str] = []
        self.effects = 0
        self.operators: dict[str, object] = {}
        self.sources: dict[str, tuple] = {}   # term -> rates, of durative actions and processes
        self.overlapping: set[str] = set()      # durative actions whose copies may overlap
        self.pieces: dict[str, tuple[str, ...]] = {}   # process or event term -> its parts' terms
        self.happenings: dict[str, tuple] = {}      # term -> (reads, effect) for interference
        self.mentions: dict[str, tuple[str, ...]] = {}   # term -> the objects it names
        # for messages: the term of what is being encoded, and where each is defined
        self.current: str | None = None
        self.locations: dict[str, str] = {}

    def run(self) -> Encoding:
        """Write the task section by section, in the order base.lp documents them."""
        self.initial_state()
        self.instantaneous_actions()
        self.durative_actions()
        self.processes()
        flows = self.continuous_change()
        self.events()
        self.timed_literals()
        self.invariants_and_goal()
        self.interference()
        if self.options.symmetry:
            self.symmetry()
        if self.options.variant == "heur":
            self.landmarks()
        facts = "\n".join(self.lines) + "\n% conditions and linear constraints\n" + \
            "\n".join(self.conds.take_new()) + "\n"
        base, left_out = specialised(base_program(), defined_names(facts) | LATER_FACTS)
        return Encoding(self.task, self.options, facts, self.operators, self.conds, flows,
                        pieces=self.pieces, base=base, left_out=left_out)

    # --------------------------------------------------------------- sections

    def initial_state(self) -> None:
        """The initial state, the fluents and the options base.lp reads as facts."""
        task, out, fluent = self.task, self.lines, self.conds.fluent
        out.append("% Boolean fluents true in the initial state")
        out.extend(f"init({self.conds.atom(a)})." for a in sorted(task.init_true, key=str))
        out.append("% numeric fluents and their initial values")
        for f in task.fluents:
            out.append(f"numeric({fluent(f)}).")
            if f in task.init_values:
                out.append(f"init_value({fluent(f)},{rational(task.init_values[f])}).")
            else:
                out.append(f"uninitialised({fluent(f)}).")
            if f in self.tracked:
                out.append(f"scale({fluent(f)},{self.tracked[f]}).")
                if f in task.init_values:
                    out.append(f"val({fluent(f)},0,{task.init_values[f] * self.tracked[f]}).")
        out.append(f"separation({rational(self.options.separation)}).")
        if self.options.idle_tail:
            out.append("idle_tail.")
        if self.options.end_by_waiting:
            out.append("end_by_waiting.")

    def instantaneous_actions(self) -> None:
        self.lines.append("% instantaneous actions")
        for a in self.task.actions:
            term = self.encoding(a)
            if not self.require("pre", term, a.precondition):
                continue
            self.lines.append(f"action({term}).")
            self.effect(term, a.effect)
            self.operators[term] = a
            self.happenings[term] = (a.precondition, a.effect)
            self.mentions[term] = a.args

    def durative_actions(self) -> None:
        out = self.lines
        out.append("% durative actions (overlaps: copies may run at once)")
        overlaps = {id(d) for d in overlapping(self.task)}
        for d in self.task.durative_actions:
            term = self.encoding(d)
            start, end = f"start({term})", f"end({term})"
            if not (self.require("pre", start, d.at_start) and self.require("pre", end, d.at_end)):
                continue
            out.append(f"durative({term}).")
            if id(d) in overlaps:
                out.append(f"overlaps({term}). max_copies({term},{MAX_COPIES}).")
                self.overlapping.add(term)
            self.require("over_all", term, d.over_all)
            for dc in d.duration:
                out.append(f"duration({term},{self.duration(dc)}).")
            self.effect(start, d.start_effect)
            self.effect(end, d.end_effect)
            self.sources[term] = d.rates
            self.operators[term] = d
            self.happenings[start] = (d.at_start, d.start_effect, *[dc.value for dc in d.duration])
            self.happenings[end] = (d.at_end, d.end_effect)
            self.mentions[start] = d.args

    def processes(self) -> None:
        self.lines.append("% processes")
        for p in self.task.processes:
            for term, literals in self.parts(p):
                if self.conds.must(term, literals, self.options.open_intervals):
                    self.lines.append(f"process({term}).")
                    self.sources[term] = p.rates
                    self.locations[term] = self.locations[self.current]
        self.current = None

    def continuous_change(self) -> FlowModel:
        """The contributions of the durative actions and processes to the fluents."""
        out, fluent = self.lines, self.conds.fluent
        out.append("% continuous change: contributions of sources to fluents")
        overlapping_terms = frozenset(self.overlapping)
        flows = encode_flows(self.sources, self.task.fluent_class, self.tracked, fluent,
                             overlapping_terms)
        out.extend(flows.lines)
        out.extend(f"rate_scale({fluent(f)},{scale})."
                   for f, scale in constant_rate_scales(flows, overlapping_terms).items())
        if flows.nonlinear:
            out.append("eager.")
        return flows

    def events(self) -> None:
        out = self.lines
        out.append("% events (refires: one that would fire again at the same instant)")
        refires = {id(e) for e in refiring(self.task, self.options.slack)}
        for e in self.task.events:
            for term, literals in self.parts(e):
                if self.conds.must(term, literals):
                    out.append(f"event({term}).")
                    if id(e) in refires:
                        out.append(f"refires({term}).")
                    self.effect(term, e.effect)
                    self.happenings[term] = (e.precondition, e.effect)
        self.current = None

    def timed_literals(self) -> None:
        self.lines.append("% timed initial literals")
        for k, til in enumerate(sorted(self.task.timed_literals, key=lambda t: t.time)):
            term = f"til({k})"
            self.lines.append(f"til({k},{rational(til.time)}).")
            self.effect(term, til.effect)
            self.happenings[term] = (None, til.effect)

    def invariants_and_goal(self) -> None:
        task = self.task
        self.lines.append("% invariants and goal")
        self.locations["goal"] = task.problem_file
        for inv in task.invariants:
            self.locations[inv.name] = task.positions.get(inv.name.split()[0])
        for pred, name, cond in [("invariant", inv.name, inv.condition) for inv in task.invariants] \
                + [("goal", "goal", task.goal)]:
            self.current = name
            ident = self.conds.condition(cond)
            if ident is not None:
                self.lines.append(f"{pred}({ident}).")
        self.current = None

    def interference(self) -> None:
        """Pairs of happenings that interfere, given (under VAL's triggers) the
        fluents that the conditions of processes and events compare."""
        self.lines.append("% happenings that interfere")
        watched = frozenset(f.name for x in (*self.task.processes, *self.task.events)
                            for c in comparisons_of(x.precondition)
                            for f in fluents_of(c.left) | fluents_of(c.right)) \
            if self.options.val_triggers else frozenset()
        self.lines.extend(interference_facts(self.happenings, watched))

    def landmarks(self) -> None:
        self.lines.append("% happenings every plan needs, applicable initially")
        self.lines.extend(f"landmark({'start(' + t + ')' if isinstance(op, DurativeAction) else t})."
                          for op in landmarks(self.task) for t in [self.names.ground(op.name)])

    def encoding(self, op) -> str:
        """The term of ``op``, which is being encoded now (for messages)."""
        term = self.current = self.names.ground(op.name)
        self.locations[term] = self.task.positions.get(op.schema)
        return term

    # ------------------------------------------------------------------ parts

    def parts(self, op) -> list[tuple[str, list]]:
        """The terms a process or event is encoded as, with their conjunctive
        conditions (ConditionFacts.pieces); several are noted in ``pieces``."""
        term = self.encoding(op)
        found = self.conds.pieces(term, op.precondition)
        if len(found) > 1:
            self.pieces[term] = tuple(t for t, _ in found)
        return found

    def require(self, pred: str, term: str, cond) -> bool:
        """``pred(term,C)`` for a required condition; False if it never holds."""
        ident = self.conds.condition(cond)
        if ident is None:
            return True
        if ident in self.conds.never:
            return False
        self.lines.append(f"{pred}({term},{ident}).")
        return True

    def duration(self, dc) -> int:
        """The duration constraint ``?duration op value`` as a lin over the start
        state: tend(end) - tend(start) - value  op  0."""
        if uses_duration(dc.value):
            raise UnsupportedError(f"the duration constraint {dc} refers to ?duration; it may "
                                   "compare ?duration with an expression of fluents only")
        form = linear_form(dc.value)
        if form is None:
            form = {self.conds.derive(dc.value, f"the duration constraint {dc}"): Fraction(1)}, \
                Fraction(0)
        coeffs, const = form
        margin = self.options.margin
        op, bound = {"<": ("le", const - margin), "<=": ("le", const), "=": ("eq", const),
                     ">=": ("ge", const), ">": ("ge", const + margin)}[dc.op]
        key = tuple(sorted(((f, -c) for f, c in coeffs.items()), key=lambda i: str(i[0])))
        return self.conds.lin(Linear(key, op, bound))

    def effect(self, term: str, effect: Effect) -> None:
        out = self.lines
        out.extend(f"add({term},{self.conds.atom(a)})." for a in effect.add)
        out.extend(f"del({term},{self.conds.atom(a)})." for a in effect.delete)
        for assignment in effect.numeric:
            coeffs, const = self.assignment(assignment, term)
            x = self.effects = self.effects + 1
            out.append(f"effect({term},{self.conds.fluent(assignment.fluent)},{x}).")
            out.append(f"effect_const({x},{rational(const)}).")
            out.extend(f"effect_coef({x},{self.conds.fluent(f)},{rational(c)})."
                       for f, c in coeffs.items())
            scale = self.tracked.get(assignment.fluent)
            if scale is not None:
                amount = linear_form(assignment.value)[1] * scale
                kind = {"assign": "set", "increase": "change", "decrease": "change"}[assignment.op]
                out.append(f"{kind}({term},{self.conds.fluent(assignment.fluent)},"
                           f"{-amount if assignment.op == 'decrease' else amount}).")

    def assignment(self, a, term: str) -> tuple[dict, Fraction]:
        """The new value of ``a.fluent`` as a linear form over the old state: over
        its fluents, the derived value of a non-linear expression
        (casplan/encode/derived.py) and, in an at-end effect of durative action
        D, D's duration ``elapsed(D)``."""
        value = a.value
        if uses_duration(value):
            value = self.elapsed(a, term)
        form = linear_form(value)
        if form is None:
            form = {self.conds.derive(value, f"the effect {a}"): Fraction(1)}, Fraction(0)
        coeffs, const = dict(form[0]), form[1]
        if a.op in ("increase", "decrease"):
            sign = 1 if a.op == "increase" else -1
            coeffs = {f: sign * c for f, c in coeffs.items()}
            const = sign * const
            coeffs[a.fluent] = coeffs.get(a.fluent, Fraction(0)) + 1
        elif a.op in ("scale-up", "scale-down"):
            if coeffs:
                scaled = Op("*" if a.op == "scale-up" else "/", (a.fluent, value))
                return {self.conds.derive(scaled, f"the effect {a}"): Fraction(1)}, Fraction(0)
            if a.op == "scale-down" and const == 0:
                raise UnsupportedError(f"the effect {a} divides by 0")
            coeffs = {a.fluent: const if a.op == "scale-up" else 1 / const}
            const = Fraction(0)
        return {f: c for f, c in coeffs.items() if c != 0}, const

    def elapsed(self, a, term: str):
        """``a.value`` with ``?duration`` as the fluent-like ``elapsed(D)`` of the
        durative action D whose at-end effect it is."""
        if not term.startswith("end("):
            raise UnsupportedError(f"the effect {a} refers to ?duration; only at-end effects of "
                                   "durative actions may")
        durative = term[4:-1]
        self.lines.append(f"reads_elapsed({durative}).")
        return substitute_duration(a.value, Fluent(ELAPSED, (durative,)))

    def symmetry(self) -> None:
        """Facts ordering interchangeable objects, if there are any."""
        chains = interchangeable(self.task)
        if not chains:
            return
        out = self.lines
        out.append("% interchangeable objects, in the order of their first use")
        members = {o for chain in chains for o in chain}
        for chain in chains:
            out.extend(f"precedes({self.names.ident(a)},{self.names.ident(b)})."
                       for a, b in zip(chain, chain[1:]))
        for term, args in self.mentions.items():
            out.extend(f"mentions({term},{self.names.ident(o)})." for o in sorted(set(args) & members))
