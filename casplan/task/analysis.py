"""Fluent analysis of a ground task.

Each numeric fluent is static (never changed), discrete (changed only by
instantaneous effects) or continuous (changed by ``#t`` effects); each
condition and rate is constant, linear or non-linear. The encoder chooses its
constraint theory from this, and ``casplan check`` reports it.
"""
from __future__ import annotations

from collections import Counter
from typing import Iterator

from ..expr import (TRUE, And, Atom, Compare, Condition, Expr, Fluent, Not, Or, atoms_of,
                   comparisons_of, conjuncts, fluents_of, format_number, functions_of, linearity,
                   make_and)
from .model import TOTAL_TIME, Assignment, Task
from ..record import field, record


def conditions(task: Task) -> Iterator[tuple[str, Condition]]:
    """Every condition of the task with a label saying whose it is."""
    for label, _, cond in located_conditions(task):
        yield label, cond


def located_conditions(task: Task) -> Iterator[tuple[str, str | None, Condition]]:
    """``conditions`` with the schema each belongs to (None for the goal), whose
    position ``task.positions`` has."""
    for a in task.actions:
        yield f"precondition of ({a.name})", a.schema, a.precondition
    for d in task.durative_actions:
        yield f"at start of ({d.name})", d.schema, d.at_start
        yield f"over all of ({d.name})", d.schema, d.over_all
        yield f"at end of ({d.name})", d.schema, d.at_end
    for p in task.processes:
        yield f"precondition of process ({p.name})", p.schema, p.precondition
    for e in task.events:
        yield f"precondition of event ({e.name})", e.schema, e.precondition
    for i in task.invariants:
        yield f"constraint {i.name}", i.name.split()[0], i.condition
    yield "goal", None, task.goal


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


# ---------------------------------------------------------------- fluents without a value
#
# A fluent the problem does not initialise has no value until an effect assigns
# it. Reading it before is an error (in a condition a plan needs, an effect, a
# rate, a duration, the metric) or false (in the precondition of an event or a
# process), in the validator as in VAL. If no effect that can ever take effect
# assigns it, it has no value for ever, and whatever reads it is dead.


@record(frozen=True)
class _Happening:
    """What can change the state at an instant: an action, an event, either end
    of a durative action or a timed literal. The end of a durative action
    needs its start: it has the start's condition and reads as well."""
    label: str
    schema: str | None
    condition: Condition                  # that must be true for it to happen
    effects: tuple[Assignment, ...]
    adds: frozenset[Atom]
    deletes: frozenset[Atom]
    reads: frozenset[Fluent]              # by its effects and duration: an error if undefined


def _assignment_reads(a: Assignment) -> set[Fluent]:
    return fluents_of(a.value) | (set() if a.op == "assign" else {a.fluent})


def _happenings(task: Task) -> Iterator[_Happening]:
    def happening(label, schema, condition, effects, extra=()):
        numeric = tuple(a for e in effects for a in e.numeric)
        reads = set().union(*(_assignment_reads(a) for a in numeric), *extra)
        return _Happening(label, schema, condition, numeric,
                          frozenset(a for e in effects for a in e.add),
                          frozenset(a for e in effects for a in e.delete), frozenset(reads))
    for a in task.actions:
        yield happening(f"({a.name})", a.schema, a.precondition, (a.effect,))
    for d in task.durative_actions:
        start = happening(f"({d.name}) at start", d.schema, d.at_start, (d.start_effect,),
                          [fluents_of(c.value) for c in d.duration])
        end = happening(f"({d.name}) at end", d.schema, make_and([d.at_start, d.at_end]),
                        (d.end_effect,), [start.reads])
        yield start
        yield end
    for e in task.events:
        yield happening(f"event ({e.name})", e.schema, e.precondition, (e.effect,))
    for t in task.timed_literals:
        yield happening(f"the timed literal at {format_number(t.time)}", None, TRUE, (t.effect,))


def never_true(cond: Condition, undefined: frozenset[Fluent] | set[Fluent]) -> bool:
    """Whether ``cond`` can never be true while the fluents ``undefined`` have
    no value (a comparison that reads one is neither true nor false)."""
    return _never(cond, undefined, True)


def _never(cond: Condition, undefined, truth: bool) -> bool:
    """Whether ``cond`` can never evaluate to ``truth``."""
    if isinstance(cond, Compare):
        return not undefined.isdisjoint(_compared(cond))
    if isinstance(cond, Not):
        return _never(cond.arg, undefined, not truth)
    if isinstance(cond, (And, Or)):
        parts = [_never(a, undefined, truth) for a in cond.args]
        # a conjunction is true only if every part is, false if one is
        return any(parts) if isinstance(cond, And) == truth else all(parts)
    return False


def _impossible(h: _Happening, undefined) -> bool:
    return not undefined.isdisjoint(h.reads) or never_true(h.condition, undefined)


def undefined_fluents(task: Task) -> frozenset[Fluent]:
    """The fluents that never have a value: the problem does not initialise
    them, and every effect that assigns one belongs to a happening that can
    never take place (it reads a fluent without a value)."""
    undefined = {f for f in task.fluents if f not in task.init_values
                 and f not in task.static_values} - {TOTAL_TIME}
    if not undefined:
        return frozenset()
    assigning = [h for h in _happenings(task) if any(a.op == "assign" for a in h.effects)]
    changed = True
    while changed:
        changed = False
        for h in assigning:
            assigned = {a.fluent for a in h.effects if a.op == "assign"} & undefined
            if assigned and not _impossible(h, undefined):
                undefined -= assigned
                changed = True
    return frozenset(undefined)


def _readers(task: Task) -> Iterator[tuple[str, str | None, object, set[Fluent]]]:
    """Every place that reads fluents: what it is, its schema, what reads (a
    comparison, an assignment, a rate, ...) and the fluents it reads."""
    for label, schema, cond in located_conditions(task):
        for c in comparisons_of(cond):
            yield label, schema, c, _compared(c)
    for h in _happenings(task):
        for a in h.effects:
            yield f"effect of {h.label}", h.schema, a, _assignment_reads(a)
    for d in task.durative_actions:
        for c in d.duration:
            yield f"duration of ({d.name})", d.schema, c, fluents_of(c.value)
    for p, kind in [*((p, "process ") for p in task.processes),
                    *((d, "") for d in task.durative_actions)]:
        for r in p.rates:
            yield f"rate of {kind}({p.name})", p.schema, r, fluents_of(r.rate) | {r.fluent}
    if task.metric is not None:
        yield "metric", None, task.metric, fluents_of(task.metric.expr)


MAX_UNDEFINED_WARNINGS = 5


def undefined_warnings(task: Task) -> list[tuple[str, str]]:
    """What to warn about the fluents that never have a value and are read,
    as (message, location): one per fluent, at its first reader, for the first
    few; then one for the rest."""
    undefined = undefined_fluents(task)
    if not undefined:
        return []
    readers: dict[Fluent, list[tuple[str, str | None, object]]] = {}
    for label, schema, reader, reads in _readers(task):
        for f in undefined & reads:
            readers.setdefault(f, []).append((label, schema, reader))
    assigned = {a.fluent for h in _happenings(task) for a in h.effects if a.op == "assign"}
    read = sorted(readers, key=str)
    named = read if len(read) <= MAX_UNDEFINED_WARNINGS + 1 else read[:MAX_UNDEFINED_WARNINGS]
    out = []
    for f in named:
        (label, schema, reader), *rest = readers[f]
        why = ("no effect that assigns it can take place" if f in assigned
               else "no effect assigns it")
        more = f" (and {len(rest)} more {'reads' if len(rest) > 1 else 'read'})" if rest else ""
        out.append((f"{f} never has a value (the problem does not initialise it, and {why}), "
                    f"but the {label} reads it{more}: {_shorten(str(reader))}",
                    task.positions.get(schema, task.problem_file)))
    rest = read[len(named):]
    if rest:
        shown = ", ".join(map(str, rest[:3])) + (", ..." if len(rest) > 3 else "")
        reads = sum(len(readers[f]) for f in rest)
        out.append((f"{len(rest)} more fluents never have a value and are read ({reads} reads "
                    f"in all): {shown}", task.problem_file))
    return out


def _shorten(text: str, width: int = 100) -> str:
    return text if len(text) <= width else text[:width - 3] + "..."


def blocked_goal(task: Task) -> str | None:
    """Why no plan of ``task`` can exist because of fluents that never have a
    value, where that is certain; else None. Certain when a constraint, the
    goal or the metric can never hold or be computed, or when the goal needs
    a literal the initial state does not have and every happening that could
    make it true reads such a fluent."""
    undefined = undefined_fluents(task)
    if not undefined:
        return None

    def named(fluents) -> str:
        shown = sorted(fluents & undefined, key=str)
        text = ", ".join(map(str, shown[:4])) + (f" and {len(shown) - 4} more" if len(shown) > 4 else "")
        return f"{text}, which never {'has' if len(shown) == 1 else 'have'} a value"

    for i in task.invariants:
        if never_true(i.condition, undefined):
            return (f"the constraint {i.name} can never hold (every plan must meet it from time 0), "
                    f"for it reads {named(_condition_fluents(i.condition))}")
    if never_true(task.goal, undefined):
        return f"the goal can never hold, for it reads {named(_condition_fluents(task.goal))}"
    if task.metric is not None and not undefined.isdisjoint(fluents_of(task.metric.expr)):
        return f"the metric has no value at the end of any plan: it reads {named(fluents_of(task.metric.expr))}"
    happenings = list(_happenings(task))
    for literal in conjuncts(task.goal):
        positive = isinstance(literal, Atom)
        atom = literal if positive else literal.arg if isinstance(literal, Not) else None
        if not isinstance(atom, Atom) or (atom in task.init_true) != (not positive):
            continue
        makers = [h for h in happenings if atom in (h.adds if positive else h.deletes)]
        if makers and all(_impossible(h, undefined) for h in makers):
            reads = set().union(*(h.reads | _condition_fluents(h.condition) for h in makers))
            which = ", ".join(h.label for h in makers[:3]) + (", ..." if len(makers) > 3 else "")
            return (f"the goal needs {literal}, and every happening that could make it true "
                    f"({which}) reads {named(reads)}")
    return None


def _condition_fluents(cond: Condition) -> set[Fluent]:
    return set().union(*map(_compared, comparisons_of(cond)))


def _compared(c: Compare) -> set[Fluent]:
    return fluents_of(c.left) | fluents_of(c.right)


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
    undefined: list[str] = field(default_factory=list)   # fluents that never have a value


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
        functions=functions, features=features,
        undefined=sorted(map(str, undefined_fluents(task))))


def _rates(task: Task) -> Iterator[Expr]:
    for src in (*task.durative_actions, *task.processes):
        for r in src.rates:
            yield r.rate
