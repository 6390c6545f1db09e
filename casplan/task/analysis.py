"""Fluent analysis of a ground task.

Each numeric fluent is static (never changed), discrete (changed only by
instantaneous effects) or continuous (changed by ``#t`` effects); each
condition and rate is constant, linear or non-linear. The encoder chooses its
constraint theory from this, and ``casplan check`` reports it.
"""
from __future__ import annotations

from collections import Counter
from typing import Iterator

from ..expr import (Atom, Condition, Expr, Fluent, atoms_of, comparisons_of, fluents_of,
                   functions_of, linearity)
from .model import TOTAL_TIME, Task
from ..record import field, record


def conditions(task: Task) -> Iterator[tuple[str, Condition]]:
    """Every condition of the task with a label saying whose it is."""
    for a in task.actions:
        yield f"precondition of ({a.name})", a.precondition
    for d in task.durative_actions:
        yield f"at start of ({d.name})", d.at_start
        yield f"over all of ({d.name})", d.over_all
        yield f"at end of ({d.name})", d.at_end
    for p in task.processes:
        yield f"precondition of process ({p.name})", p.precondition
    for e in task.events:
        yield f"precondition of event ({e.name})", e.precondition
    for i in task.invariants:
        yield f"constraint {i.name}", i.condition
    yield "goal", task.goal


def expressions(task: Task) -> Iterator[Expr]:
    """Every numeric expression of the task (conditions, effects, rates, durations, metric)."""
    for _, c in conditions(task):
        for cmp in comparisons_of(c):
            yield cmp.left
            yield cmp.right
    for eff in task.effects():
        for a in eff.numeric:
            yield a.fluent
            yield a.value
    for src in (*task.durative_actions, *task.processes):
        for r in src.rates:
            yield r.fluent
            yield r.rate
    for d in task.durative_actions:
        for dc in d.duration:
            yield dc.value
    if task.metric is not None:
        yield task.metric.expr


def classify_fluents(task: Task) -> None:
    """Fill ``task.atoms``, ``task.fluents`` and ``task.fluent_class``."""
    atoms: set[Atom] = set(task.init_true)
    for _, c in conditions(task):
        atoms.update(a for a, _ in atoms_of(c))
    for eff in task.effects():
        atoms.update(eff.add)
        atoms.update(eff.delete)
    fluents: set[Fluent] = set(task.init_values)
    for e in expressions(task):
        fluents |= fluents_of(e)
    fluents.discard(TOTAL_TIME)
    continuous = {r.fluent for src in (*task.durative_actions, *task.processes) for r in src.rates}
    discrete = {a.fluent for eff in task.effects() for a in eff.numeric} - continuous
    task.atoms = tuple(sorted(atoms, key=str))
    task.fluents = tuple(sorted(fluents, key=str))
    task.fluent_class = {f: "continuous" if f in continuous else "discrete" if f in discrete
                         else "static" for f in task.fluents}


@record
class Summary:
    """What ``casplan check`` reports about a task."""
    objects: int
    actions: int
    durative_actions: int
    processes: int
    events: int
    invariants: int
    timed_literals: int
    atoms: int
    fluents: dict[str, int]
    conditions: dict[str, int]
    rates: dict[str, int]
    functions: list[str]
    features: list[str] = field(default_factory=list)


def rate_linearity(task: Task) -> Counter:
    return Counter(linearity(r) for r in _rates(task))


def condition_linearity(task: Task) -> Counter:
    return Counter(linearity(c.difference()) for _, cond in conditions(task)
                   for c in comparisons_of(cond))


def summarize(task: Task) -> Summary:
    functions = sorted(set().union(*(functions_of(e) for e in expressions(task))))
    classes = Counter(task.fluent_class.values())
    rates = rate_linearity(task)
    conds = condition_linearity(task)
    features = []
    if task.durative_actions:
        features.append("durative actions")
    if task.processes:
        features.append("processes")
    if task.events:
        features.append("events")
    if task.timed_literals:
        features.append("timed initial literals")
    if task.invariants:
        features.append("global constraints")
    if rates["nonlinear"] or conds["nonlinear"]:
        features.append("non-linear terms")
    if any(task.fluent_class.get(f) == "continuous" for r in _rates(task) for f in fluents_of(r)):
        features.append("rates that depend on changing fluents")
    return Summary(
        objects=len(task.objects), actions=len(task.actions),
        durative_actions=len(task.durative_actions), processes=len(task.processes),
        events=len(task.events), invariants=len(task.invariants),
        timed_literals=len(task.timed_literals), atoms=len(task.atoms),
        fluents={"static": classes.get("static", 0) + len(task.static_values),
                 "discrete": classes.get("discrete", 0), "continuous": classes.get("continuous", 0)},
        conditions={k: conds.get(k, 0) for k in ("constant", "linear", "nonlinear")},
        rates={k: rates.get(k, 0) for k in ("constant", "linear", "nonlinear")},
        functions=functions, features=features)


def _rates(task: Task) -> Iterator[Expr]:
    for src in (*task.durative_actions, *task.processes):
        for r in src.rates:
            yield r.rate
