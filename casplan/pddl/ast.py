"""The lifted PDDL+ domain and problem as the parser produces them.

Conditions and numeric expressions use the node classes of ``casplan.expr``
with variables (``?g``) as arguments; the grounder substitutes objects for them.
Positions are kept where a later stage may still have to report an error.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Union

from ..record import field, record
from ..expr import Atom, Condition, DurationConstraint, Expr, Fluent


@record(frozen=True)
class Position:
    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


# --------------------------------------------------------------------------
# effects

@record(frozen=True)
class AddEffect:
    atom: Atom


@record(frozen=True)
class DeleteEffect:
    atom: Atom


@record(frozen=True)
class NumericEffect:
    """``(assign|increase|decrease|scale-up|scale-down fluent value)``."""
    op: str
    fluent: Fluent
    value: Expr


@record(frozen=True)
class ContinuousEffect:
    """``(increase f (* #t rate))``: d f / dt gets ``rate`` (already negated for decrease)."""
    fluent: Fluent
    rate: Expr


@record(frozen=True)
class ConditionalEffect:
    """``(when condition effects)``: kept so that grounding rejects it, where it is,
    only in actions that are grounded."""
    condition: Condition
    effects: tuple["Effect", ...]
    position: Position


@record(frozen=True)
class UniversalEffect:
    """``(forall (?x - t) effects)``."""
    params: tuple[tuple[str, str], ...]
    effects: tuple["Effect", ...]


Effect = Union[AddEffect, DeleteEffect, NumericEffect, ContinuousEffect,
               ConditionalEffect, UniversalEffect]


# --------------------------------------------------------------------------
# operators

Parameters = tuple[tuple[str, str], ...]   # ((?var, type), ...)


@record(frozen=True)
class ActionSchema:
    """An instantaneous action, a process or an event (``kind`` says which)."""
    kind: str                      # 'action' | 'process' | 'event'
    name: str
    params: Parameters
    precondition: Condition
    effects: tuple[Effect, ...]
    position: Position


@record(frozen=True)
class DurativeActionSchema:
    name: str
    params: Parameters
    duration: tuple[DurationConstraint, ...]
    at_start: Condition
    over_all: Condition
    at_end: Condition
    start_effects: tuple[Effect, ...]
    end_effects: tuple[Effect, ...]
    continuous_effects: tuple[ContinuousEffect, ...]
    position: Position


@record(frozen=True)
class ConstraintSchema:
    """ENHSP-style ``(:constraint name :parameters (...) :condition c)``: a global invariant."""
    name: str
    params: Parameters
    condition: Condition
    position: Position


@record
class Domain:
    name: str
    file: str
    requirements: tuple[str, ...]
    types: dict[str, str]                      # type -> parent type ('object' at the root)
    constants: dict[str, str]                  # constant -> type
    predicates: dict[str, Parameters]
    functions: dict[str, Parameters]
    actions: list[ActionSchema] = field(default_factory=list)
    durative_actions: list[DurativeActionSchema] = field(default_factory=list)
    processes: list[ActionSchema] = field(default_factory=list)
    events: list[ActionSchema] = field(default_factory=list)
    constraints: list[ConstraintSchema] = field(default_factory=list)
    # names the domain uses as constants without declaring them; the parser
    # makes every problem declare them as objects
    undeclared_constants: dict[str, Position] = field(default_factory=dict)
    # functions the domain uses without declaring them; every problem must
    # initialise them
    implicit_functions: dict[str, Position] = field(default_factory=dict)


# --------------------------------------------------------------------------
# problem

@record(frozen=True)
class TimedLiteral:
    """``(at time literal)`` in ``:init``: an atom made true/false or a value assigned."""
    time: Fraction
    effect: Union[AddEffect, DeleteEffect, NumericEffect]


@record(frozen=True)
class Metric:
    direction: str                 # 'minimize' | 'maximize'
    expr: Expr                     # may contain Fluent('total-time') for (total-time)


@record
class Problem:
    name: str
    file: str
    domain_name: str
    objects: dict[str, str]                    # object -> type
    init_true: set[Atom]
    init_false: set[Atom]                      # explicit (not ...) in :init, kept for messages
    init_values: dict[Fluent, Fraction]
    timed_literals: list[TimedLiteral]
    goal: Condition
    constraints: list[ConstraintSchema]        # ENHSP problems may carry :constraint too
    metric: Metric | None
