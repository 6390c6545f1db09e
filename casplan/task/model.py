"""The grounded hybrid task: the one data structure the encoder and the
validator consume (they never see the parser's tree).

Everything is ground: atoms and fluents have objects as arguments, static facts
and static numeric fluents have been folded away, expressions are simplified.
Conditions may still contain ``and``/``or``/``not`` and comparisons; quantifiers
and object equality are gone.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Callable, Iterator

from ..expr import TRUE, Atom, Condition, DurationConstraint, Expr, Fluent
from ..record import field, record


@record(frozen=True)
class Assignment:
    """An instantaneous numeric effect: ``op`` is assign, increase, decrease,
    scale-up or scale-down; ``value`` may use ``?duration`` in at-end effects."""
    op: str
    fluent: Fluent
    value: Expr

    def __str__(self) -> str:
        return f"({self.op} {self.fluent} {self.value})"


@record(frozen=True)
class Effect:
    """The instantaneous effect of one happening (action, snap action, event, TIL)."""
    add: tuple[Atom, ...] = ()
    delete: tuple[Atom, ...] = ()
    numeric: tuple[Assignment, ...] = ()

    def is_empty(self) -> bool:
        return not (self.add or self.delete or self.numeric)

    def changed_fluents(self) -> set[Fluent]:
        return {a.fluent for a in self.numeric}


NO_EFFECT = Effect()


@record(frozen=True)
class Rate:
    """A continuous effect: while its source is active, d fluent / dt gains ``rate``."""
    fluent: Fluent
    rate: Expr

    def __str__(self) -> str:
        return f"d{self.fluent}/dt += {self.rate}"


@record(frozen=True)
class Action:
    """A ground instantaneous action."""
    name: str                  # 'refuel gen tank1' style: schema and arguments
    schema: str
    args: tuple[str, ...]
    precondition: Condition
    effect: Effect

    kind = "action"


@record(frozen=True)
class DurativeAction:
    name: str
    schema: str
    args: tuple[str, ...]
    duration: tuple[DurationConstraint, ...]
    at_start: Condition
    over_all: Condition
    at_end: Condition
    start_effect: Effect
    end_effect: Effect
    rates: tuple[Rate, ...]

    kind = "durative"


@record(frozen=True)
class Process:
    name: str
    schema: str
    args: tuple[str, ...]
    precondition: Condition
    rates: tuple[Rate, ...]

    kind = "process"


@record(frozen=True)
class Event:
    name: str
    schema: str
    args: tuple[str, ...]
    precondition: Condition
    effect: Effect

    kind = "event"


@record(frozen=True)
class Invariant:
    """A global invariant (ENHSP ``:constraint``) that must hold at all times."""
    name: str
    condition: Condition


@record(frozen=True)
class TimedLiteral:
    time: Fraction
    effect: Effect


@record(frozen=True)
class Metric:
    direction: str             # 'minimize' | 'maximize'
    expr: Expr                 # may contain the fluent (total-time)

    def __str__(self) -> str:
        return f"{self.direction} {self.expr}"


TOTAL_TIME = Fluent("total-time")


@record
class Task:
    """A ground PDDL+ planning task."""
    domain_name: str
    problem_name: str
    domain_file: str
    problem_file: str
    objects: dict[str, str]                       # object -> type
    atoms: tuple[Atom, ...]                       # Boolean fluents that can change
    fluents: tuple[Fluent, ...]                   # numeric fluents that can change
    init_true: frozenset[Atom]
    init_values: dict[Fluent, Fraction]           # undefined fluents are missing
    actions: tuple[Action, ...]
    durative_actions: tuple[DurativeAction, ...]
    processes: tuple[Process, ...]
    events: tuple[Event, ...]
    invariants: tuple[Invariant, ...]
    timed_literals: tuple[TimedLiteral, ...]
    goal: Condition = TRUE
    metric: Metric | None = None
    # filled by casplan.task.analysis
    fluent_class: dict[Fluent, str] = field(default_factory=dict)   # static|discrete|continuous
    static_values: dict[Fluent, Fraction] = field(default_factory=dict)
    static_true: frozenset[Atom] = frozenset()   # static facts, folded away
    # grounds an action the grounder pruned (a plan may still name it):
    # instantiate(schema, args) -> Action | DurativeAction, raises CasplanError
    instantiate: Callable | None = None
    # where each schema (action, process, event, :constraint) is defined, by
    # name: for messages about what a later stage cannot handle in it
    positions: dict[str, str] = field(default_factory=dict)

    def operators(self) -> Iterator:
        yield from self.actions
        yield from self.durative_actions
        yield from self.processes
        yield from self.events

    def effects(self) -> Iterator[Effect]:
        """Every discrete effect: of actions, both ends of durative actions,
        events and timed initial literals."""
        for a in self.actions:
            yield a.effect
        for d in self.durative_actions:
            yield d.start_effect
            yield d.end_effect
        for e in self.events:
            yield e.effect
        for t in self.timed_literals:
            yield t.effect

    def operator(self, name: str):
        """A ground action or durative action by its plan name (``schema arg ...``),
        grounded on demand when the grounder pruned it; None if it does not exist."""
        op = self._by_name().get(name)
        if op is None and self.instantiate is not None:
            schema, *args = name.split()
            op = self.instantiate(schema, tuple(args))
        return op

    def _by_name(self) -> dict:
        cache = self.__dict__.get("_name_cache")
        if cache is None:
            cache = {op.name: op for op in (*self.actions, *self.durative_actions)}
            self.__dict__["_name_cache"] = cache
        return cache
