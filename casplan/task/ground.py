"""Grounding: the lifted domain and problem become a ground hybrid ``Task``.

Parameters are instantiated over typed objects, pruned first by the static
facts in each precondition (while the parameters are being bound) and then by
relaxed reachability of the Boolean fluents; static facts and static numeric
fluents are folded into the conditions and expressions, which are simplified.
"""
from __future__ import annotations

from fractions import Fraction
from itertools import product
from typing import Iterable, Iterator

from ..errors import CasplanError, UnsupportedError
from ..limits import checkpoint
from ..pddl import ast
from ..pddl.types import Types
from . import model
from ..expr import (FALSE, MAX_EXPONENT, TRUE, And, Atom, Compare, Condition,
                   DurationConstraint, Equal, Fluent, Not, Num, Op, Or, Quantified, compare_values,
                   conjuncts, fluents_of, format_number, in_range, make_and, make_or, numbers_of,
                   out_of_range, rough, simplify, substitute)

Binding = dict[str, str]


def _effect_items(effects: Iterable[ast.Effect]) -> Iterator[ast.Effect]:
    """All simple effects inside conditional and universal effects."""
    for e in effects:
        if isinstance(e, (ast.ConditionalEffect, ast.UniversalEffect)):
            yield from _effect_items(e.effects)
        else:
            yield e


def _all_effects(domain: ast.Domain, problem: ast.Problem) -> Iterator[ast.Effect]:
    for schema in (*domain.actions, *domain.events, *domain.processes):
        yield from _effect_items(schema.effects)
    for da in domain.durative_actions:
        yield from _effect_items(da.start_effects)
        yield from _effect_items(da.end_effects)
        yield from da.continuous_effects
    for til in problem.timed_literals:
        yield til.effect


class Grounder:
    def __init__(self, domain: ast.Domain, problem: ast.Problem):
        self.domain = domain
        self.problem = problem
        self.objects = {**domain.constants, **problem.objects}
        self.types = Types(domain.types, self.objects)
        changed_predicates, changed_functions = set(), set()
        for e in _all_effects(domain, problem):
            if isinstance(e, (ast.AddEffect, ast.DeleteEffect)):
                changed_predicates.add(e.atom.name)
            else:
                changed_functions.add(e.fluent.name)
        self.fluent_predicates = changed_predicates
        self.fluent_functions = changed_functions
        self.static_true = frozenset(a for a in problem.init_true if a.name not in changed_predicates)
        self.static_by_predicate: dict[str, set[tuple[str, ...]]] = {}
        for a in self.static_true:
            self.static_by_predicate.setdefault(a.name, set()).add(a.args)
        self.static_values = {f: v for f, v in problem.init_values.items()
                              if f.name not in changed_functions}

    # ---------------------------------------------------------------- substitution

    def _term(self, term: str, binding: Binding) -> str:
        return binding.get(term, term) if term.startswith("?") else term

    def expr(self, e, binding: Binding):
        """Ground and fold an expression: static fluents become their values."""
        def fluent(f: Fluent):
            g = Fluent(f.name, tuple(self._term(a, binding) for a in f.args))
            value = self.static_values.get(g)
            return Num(value) if value is not None else g
        folded = simplify(substitute(e, fluent))
        for n in numbers_of(folded):
            if not in_range(n):
                raise CasplanError(f"'{e}' is {rough(n)} with the values of the problem: "
                                   f"{out_of_range(n)}", self.problem.file)
        for n in _exponents(folded):
            if abs(n) > MAX_EXPONENT:       # as in a file: (^ x (n)) with n = 1e300 never expands
                raise CasplanError(f"'{e}' has the exponent {format_number(float(n))} with the "
                                   f"values of the problem: casplan takes exponents from "
                                   f"-{MAX_EXPONENT} to {MAX_EXPONENT}", self.problem.file)
        return folded

    def condition(self, c: Condition, binding: Binding) -> Condition:
        """Ground and simplify a condition (static atoms and constant comparisons folded)."""
        if isinstance(c, Atom):
            g = Atom(c.name, tuple(self._term(a, binding) for a in c.args))
            if c.name in self.fluent_predicates:
                return g
            return TRUE if g.args in self.static_by_predicate.get(g.name, ()) else FALSE
        if isinstance(c, Not):
            inner = self.condition(c.arg, binding)
            if inner == TRUE:
                return FALSE
            if inner == FALSE:
                return TRUE
            return Not(inner)
        if isinstance(c, And):
            parts = []
            for a in c.args:
                g = self.condition(a, binding)
                if g == FALSE:
                    return FALSE
                parts.append(g)
            return make_and(parts)
        if isinstance(c, Or):
            return make_or(self.condition(a, binding) for a in c.args)
        if isinstance(c, Compare):
            left, right = self.expr(c.left, binding), self.expr(c.right, binding)
            if isinstance(left, Num) and isinstance(right, Num):
                return TRUE if compare_values(c.op, left.value, right.value) else FALSE
            return Compare(c.op, left, right)
        if isinstance(c, Equal):
            return TRUE if self._term(c.left, binding) == self._term(c.right, binding) else FALSE
        if isinstance(c, Quantified):
            expanded = [self.condition(c.body, {**binding, **dict(zip((v for v, _ in c.params), objs))})
                        for objs in product(*(self.types.members(t) for _, t in c.params))]
            return make_and(expanded) if c.kind == "forall" else make_or(expanded)
        raise TypeError(c)

    def effect(self, effects: Iterable[ast.Effect], binding: Binding) -> model.Effect:
        add, delete, numeric = [], [], []
        for e, b in self._expand(effects, binding):
            if isinstance(e, ast.AddEffect):
                add.append(self._atom(e.atom, b))
            elif isinstance(e, ast.DeleteEffect):
                delete.append(self._atom(e.atom, b))
            elif isinstance(e, ast.NumericEffect):
                numeric.append(model.Assignment(e.op, self._fluent(e.fluent, b), self.expr(e.value, b)))
        return model.Effect(tuple(dict.fromkeys(add)), tuple(dict.fromkeys(delete)), tuple(numeric))

    def rates(self, effects: Iterable[ast.ContinuousEffect], binding: Binding) -> tuple[model.Rate, ...]:
        out = []
        for e in effects:
            rate = self.expr(e.rate, binding)
            if not (isinstance(rate, Num) and rate.value == 0):
                out.append(model.Rate(self._fluent(e.fluent, binding), rate))
        return tuple(out)

    def _expand(self, effects, binding: Binding) -> Iterator[tuple[ast.Effect, Binding]]:
        """Simple effects with the binding they are grounded under (``forall`` adds variables)."""
        for e in effects:
            if isinstance(e, ast.UniversalEffect):
                for objs in product(*(self.types.members(t) for _, t in e.params)):
                    inner = {**binding, **dict(zip((v for v, _ in e.params), objs))}
                    yield from self._expand(e.effects, inner)
            elif isinstance(e, ast.ConditionalEffect):
                raise UnsupportedError("conditional effects ('when') are not supported",
                                       str(e.position))
            else:
                yield e, binding

    def _atom(self, a: Atom, binding: Binding) -> Atom:
        return Atom(a.name, tuple(self._term(t, binding) for t in a.args))

    def _fluent(self, f: Fluent, binding: Binding) -> Fluent:
        return Fluent(f.name, tuple(self._term(t, binding) for t in f.args))

    # ---------------------------------------------------------------- instantiation

    def bindings(self, params: ast.Parameters, precondition: Condition) -> Iterator[Binding]:
        """Parameter bindings consistent with the static atoms of the precondition,
        checked as soon as all their variables are bound."""
        position = {v: i for i, (v, _) in enumerate(params)}
        by_depth: dict[int, list[Condition]] = {}
        for c in conjuncts(precondition):
            variables = self._static_variables(c)
            if variables is not None:
                depth = max((position.get(v, -1) for v in variables), default=-1)
                by_depth.setdefault(depth, []).append(c)
        binding: Binding = {}
        if not self._static_ok(by_depth.get(-1, ()), binding):
            return
        domains = [self.types.members(t) for _, t in params]

        def extend(i: int) -> Iterator[Binding]:
            if i == len(params):
                yield dict(binding)
                return
            var = params[i][0]
            for obj in domains[i]:
                checkpoint()
                binding[var] = obj
                if self._static_ok(by_depth.get(i, ()), binding):
                    yield from extend(i + 1)
            binding.pop(var, None)
        yield from extend(0)

    def _static_variables(self, c: Condition) -> set[str] | None:
        """The variables of a static literal or of a comparison of static fluents
        (decided once its variables are bound), or None for any other condition."""
        if isinstance(c, Not) and isinstance(c.arg, Atom):
            c = c.arg
        if isinstance(c, Atom):
            return None if c.name in self.fluent_predicates else set(c.args)
        if isinstance(c, Compare):
            fluents = fluents_of(c.left) | fluents_of(c.right)
            if any(f.name in self.fluent_functions for f in fluents):
                return None
            return {a for f in fluents for a in f.args}
        return None

    def _static_ok(self, checks: Iterable[Condition], binding: Binding) -> bool:
        """True when the static conditions hold; a comparison that reads a static
        fluent the problem leaves undefined can never hold."""
        return all(self.condition(c, binding) == TRUE for c in checks)

    def action(self, schema: ast.ActionSchema, binding: Binding):
        args = tuple(binding[v] for v, _ in schema.params)
        name = " ".join((schema.name,) + args)
        pre = self.condition(schema.precondition, binding)
        if schema.kind == "process":
            continuous = [e for e in schema.effects if isinstance(e, ast.ContinuousEffect)]
            return model.Process(name, schema.name, args, pre, self.rates(continuous, binding))
        effect = self.effect(schema.effects, binding)
        cls = model.Event if schema.kind == "event" else model.Action
        return cls(name, schema.name, args, pre, effect)

    def durative(self, schema: ast.DurativeActionSchema, binding: Binding) -> model.DurativeAction:
        args = tuple(binding[v] for v, _ in schema.params)
        return model.DurativeAction(
            name=" ".join((schema.name,) + args), schema=schema.name, args=args,
            duration=tuple(DurationConstraint(d.op, self.expr(d.value, binding))
                           for d in schema.duration),
            at_start=self.condition(schema.at_start, binding),
            over_all=self.condition(schema.over_all, binding),
            at_end=self.condition(schema.at_end, binding),
            start_effect=self.effect(schema.start_effects, binding),
            end_effect=self.effect(schema.end_effects, binding),
            rates=self.rates(schema.continuous_effects, binding))

    def instantiate(self, schema_name: str, args: tuple[str, ...]):
        """Ground one named action for a plan, even if grounding pruned it.
        None when no action or durative action has that name."""
        schema = next((s for s in (*self.domain.actions, *self.domain.durative_actions)
                       if s.name == schema_name), None)
        if schema is None:
            return None
        if len(args) != len(schema.params):
            raise CasplanError(f"action '{schema_name}' takes {len(schema.params)} argument(s), "
                               f"the plan gives {len(args)}")
        for obj, (var, type_name) in zip(args, schema.params):
            if obj not in self.objects:
                raise CasplanError(f"unknown object '{obj}' in ({schema_name} {' '.join(args)})")
            if not self.types.accepts(type_name, self.objects[obj]):
                raise CasplanError(f"object '{obj}' is of type {self.objects[obj]}, "
                                   f"but {var} of '{schema_name}' must be {type_name}")
        binding = {v: o for (v, _), o in zip(schema.params, args)}
        if isinstance(schema, ast.DurativeActionSchema):
            return self.durative(schema, binding)
        return self.action(schema, binding)

    # ---------------------------------------------------------------- the task

    def ground(self) -> model.Task:
        d, p = self.domain, self.problem
        actions = [self.action(s, b) for s in d.actions for b in self.bindings(s.params, s.precondition)]
        processes = [self.action(s, b) for s in d.processes for b in self.bindings(s.params, s.precondition)]
        events = [self.action(s, b) for s in d.events for b in self.bindings(s.params, s.precondition)]
        durative = [self.durative(s, b) for s in d.durative_actions
                    for b in self.bindings(s.params, make_and([s.at_start, s.over_all]))]
        actions = [a for a in actions if a.precondition != FALSE]
        processes = [a for a in processes if a.precondition != FALSE and a.rates]
        events = [a for a in events if a.precondition != FALSE]
        durative = [a for a in durative
                    if FALSE not in (a.at_start, a.over_all, a.at_end)]
        tils = tuple(sorted((model.TimedLiteral(t.time, self.effect([t.effect], {}))
                             for t in p.timed_literals), key=lambda t: t.time))
        actions, durative, processes, events = _reachable(
            self._init_atoms(), tils, actions, durative, processes, events)
        invariants = []
        for c in (*d.constraints, *p.constraints):
            for b in self.bindings(c.params, c.condition):
                cond = self.condition(c.condition, b)
                if cond != TRUE:
                    args = tuple(b[v] for v, _ in c.params)
                    invariants.append(model.Invariant(" ".join((c.name,) + args), cond))
        goal = self.condition(p.goal, {})
        metric = None
        if p.metric is not None:
            metric = model.Metric(p.metric.direction, self.expr(p.metric.expr, {}))
        task = model.Task(
            domain_name=d.name, problem_name=p.name, domain_file=d.file, problem_file=p.file,
            objects=self.objects, atoms=(), fluents=(),
            init_true=frozenset(a for a in p.init_true if a.name in self.fluent_predicates),
            init_values={f: v for f, v in p.init_values.items() if f.name in self.fluent_functions},
            actions=tuple(actions), durative_actions=tuple(durative), processes=tuple(processes),
            events=tuple(events), invariants=tuple(invariants), timed_literals=tils,
            goal=goal, metric=metric, static_values=self.static_values,
            static_true=self.static_true, instantiate=self.instantiate,
            positions={s.name: str(s.position) for s in (*d.actions, *d.processes, *d.events,
                                                         *d.durative_actions, *d.constraints, *p.constraints)})
        return task

    def _init_atoms(self) -> set[Atom]:
        return {a for a in self.problem.init_true if a.name in self.fluent_predicates}


def _exponents(expr) -> Iterator[Fraction]:
    """The constant exponents of the powers in ``expr``."""
    if isinstance(expr, Op):
        if expr.op == "^" and isinstance(expr.args[1], Num):
            yield expr.args[1].value
        for a in expr.args:
            yield from _exponents(a)


def _top_literals(c: Condition) -> Iterator[Condition]:
    """Literals that every satisfying state needs (the top-level conjunction)."""
    if isinstance(c, And):
        for a in c.args:
            yield from _top_literals(a)
    elif isinstance(c, Atom) or (isinstance(c, Not) and isinstance(c.arg, Atom)):
        yield c


def _needed_atoms(c: Condition) -> set[Atom]:
    return {lit for lit in _top_literals(c) if isinstance(lit, Atom)}


def _reachable(init: set[Atom], tils, actions, durative, processes, events):
    """Keep the operators whose positive Boolean conditions are reachable when
    deletes and numeric conditions are ignored (delete relaxation)."""
    reached = set(init)
    for til in tils:
        reached.update(til.effect.add)
    pending = [(a, _needed_atoms(a.precondition), a.effect.add) for a in (*actions, *events)]
    pending += [(a, _needed_atoms(make_and([a.at_start, a.over_all])),
                 a.start_effect.add + a.end_effect.add) for a in durative]
    kept = set()
    changed = True
    while changed:
        changed = False
        rest = []
        for op, needs, adds in pending:
            if needs <= reached:
                kept.add(op.name)
                reached.update(adds)
                changed = True
            else:
                rest.append((op, needs, adds))
        pending = rest
    keep = lambda ops: [o for o in ops if o.name in kept]
    processes = [p for p in processes if _needed_atoms(p.precondition) <= reached]
    return keep(actions), keep(durative), processes, keep(events)


def ground(domain: ast.Domain, problem: ast.Problem) -> model.Task:
    return Grounder(domain, problem).ground()
