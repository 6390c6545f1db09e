"""casplan as a unified-planning engine (the ``up`` extra): a one-shot planner and a
plan validator for PDDL+ problems, in the same process (casplan's Python API, no
subprocess).

unified-planning 1.3 knows engines from a fixed table, from ``up.ini`` files and
from ``Factory.add_engine``; it reads no entry points. Importing this module adds
casplan to the global environment's factory (``register`` adds it to another
environment), after which ``OneshotPlanner(name="casplan")`` and
``PlanValidator(name="casplan")`` work::

    import casplan.up
    from unified_planning.shortcuts import OneshotPlanner
    with OneshotPlanner(name="casplan", params={"max_steps": 20}) as planner:
        result = planner.solve(problem, timeout=60)

The problem goes through unified-planning's PDDL writer to text, which
casplan's reader grounds; the plan comes back with the planner's exact rational
times. ``params`` are the fields of ``casplan.planner.PlannerOptions``.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from fractions import Fraction

import unified_planning as up
from unified_planning.engines import (PlanGenerationResult, PlanGenerationResultStatus,
                                      ValidationResult, ValidationResultStatus)
from unified_planning.engines.mixins import OneshotPlannerMixin, PlanValidatorMixin
from unified_planning.engines.results import FailedValidationReason, LogLevel, LogMessage
from unified_planning.io import PDDLWriter
from unified_planning.model import ProblemKind
from unified_planning.plans import ActionInstance, PlanKind, TimeTriggeredPlan

from .errors import CasplanError
from .plan import Plan, PlanStep
from .planner import PlannerOptions, plan as find_plan
from .record import replace
from .task import load_task
from .validate import validate

NAME = "casplan"

# what casplan reads, grounds, encodes and validates (see the README's "What the
# planner handles"); unified-planning's kinds cannot say "linear conditions and
# discrete effects only": casplan answers UNSUPPORTED_PROBLEM, with the reason, for
# a non-linear condition or effect, and for a conditional effect
_SUPPORTED = {
    "problem_class": ["ACTION_BASED"],
    "problem_type": ["SIMPLE_NUMERIC_PLANNING", "GENERAL_NUMERIC_PLANNING"],
    "time": ["CONTINUOUS_TIME", "TIMED_EFFECTS", "DURATION_INEQUALITIES", "SELF_OVERLAPPING",
             "PROCESSES", "EVENTS"],
    "expression_duration": ["STATIC_FLUENTS_IN_DURATIONS", "INT_TYPE_DURATIONS",
                            "REAL_TYPE_DURATIONS"],
    "conditions_kind": ["NEGATIVE_CONDITIONS", "DISJUNCTIVE_CONDITIONS", "EQUALITIES",
                        "EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"],
    "effects_kind": ["INCREASE_EFFECTS", "DECREASE_EFFECTS", "INCREASE_CONTINUOUS_EFFECTS",
                     "DECREASE_CONTINUOUS_EFFECTS", "NON_LINEAR_CONTINUOUS_EFFECTS",
                     "STATIC_FLUENTS_IN_NUMERIC_ASSIGNMENTS", "FLUENTS_IN_NUMERIC_ASSIGNMENTS",
                     "FORALL_EFFECTS"],
    "typing": ["FLAT_TYPING", "HIERARCHICAL_TYPING"],
    "fluents_type": ["REAL_FLUENTS"],
    "quality_metrics": ["MAKESPAN", "FINAL_VALUE"],     # accepted, not optimised
    "initial_state": ["UNDEFINED_INITIAL_NUMERIC"],
}


class CasplanEngine(up.engines.Engine, OneshotPlannerMixin, PlanValidatorMixin):
    """casplan's planner and validator; ``options`` as for ``PlannerOptions``
    (``tolerance`` is also VAL's ``-t`` for validation)."""

    def __init__(self, **options):
        up.engines.Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        self.options = PlannerOptions(**options)       # ValueError for a bad option

    @property
    def name(self) -> str:
        return NAME

    @staticmethod
    def supported_kind() -> ProblemKind:
        kind = ProblemKind(version=3)
        for group, features in _SUPPORTED.items():
            for feature in features:
                getattr(kind, f"set_{group}")(feature)
        return kind

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= CasplanEngine.supported_kind()

    @staticmethod
    def supports_plan(plan_kind: PlanKind) -> bool:
        return plan_kind == PlanKind.TIME_TRIGGERED_PLAN

    @staticmethod
    def satisfies(optimality_guarantee) -> bool:
        return False                                   # plans are not optimised

    def _solve(self, problem, heuristic=None, timeout=None, output_stream=None):
        options = self.options if timeout is None else replace(self.options, time_limit=timeout)
        try:
            with _task(problem) as (task, names):
                result = find_plan(task, options)
        except CasplanError as error:
            return PlanGenerationResult(PlanGenerationResultStatus.UNSUPPORTED_PROBLEM, None,
                                        NAME, log_messages=[_log(LogLevel.ERROR, str(error))])
        if result.plan is None:
            status = {"timeout": PlanGenerationResultStatus.TIMEOUT}.get(
                result.status, PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY)
            return PlanGenerationResult(status, None, NAME,
                                        log_messages=[_log(LogLevel.INFO, result.message)])
        return PlanGenerationResult(PlanGenerationResultStatus.SOLVED_SATISFICING,
                                    to_up(result.plan, names, problem.environment), NAME,
                                    metrics={"horizon": str(result.steps), "flows": result.flows})

    def _validate(self, problem, plan) -> ValidationResult:
        try:
            with _task(problem) as (task, names):
                report = validate(task, from_up(plan, names), self.options.tolerance)
        except CasplanError as error:
            return ValidationResult(ValidationResultStatus.UNKNOWN, NAME,
                                    [_log(LogLevel.ERROR, str(error))])
        if report.valid:
            return ValidationResult(ValidationResultStatus.VALID, NAME, [])
        reason = (FailedValidationReason.UNSATISFIED_GOALS if report.category == "goal-not-satisfied"
                  else FailedValidationReason.MUTEX_CONFLICT if report.category == "mutex"
                  else FailedValidationReason.INAPPLICABLE_ACTION)
        status = (ValidationResultStatus.UNKNOWN if report.verdict == "error"
                  else ValidationResultStatus.INVALID)
        return ValidationResult(status, NAME, [_log(LogLevel.INFO, f"{report.category}: "
                                                    f"{report.message}")], reason=reason)


def _log(level, message: str) -> LogMessage:
    return LogMessage(level, message)


class _Names:
    """Between unified-planning's items and the lower-case PDDL names casplan uses."""

    def __init__(self, problem, writer: PDDLWriter):
        self.actions = {writer.get_pddl_name(a).lower(): a for a in problem.actions}
        self.objects = {writer.get_pddl_name(o).lower(): o for o in problem.all_objects}
        self.writer = writer

    def name(self, item) -> str:
        return self.writer.get_pddl_name(item).lower()


@contextmanager
def _task(problem):
    """casplan's ground task of a unified-planning problem, via PDDL text, with the
    names between the two; a CasplanError inside names its place in that text."""
    writer = PDDLWriter(problem)
    with tempfile.TemporaryDirectory(prefix="casplan-up-") as folder:
        domain, problem_file = os.path.join(folder, "domain.pddl"), os.path.join(folder, "problem.pddl")
        writer.write_domain(domain)
        writer.write_problem(problem_file)
        try:
            yield load_task(domain, problem_file), _Names(problem, writer)
        except CasplanError as error:
            error.location = error.location and error.location.replace(
                folder + os.sep, "unified-planning's PDDL ")
            raise


def to_up(found: Plan, names: _Names, environment=None) -> TimeTriggeredPlan:
    """casplan's plan as a unified-planning plan, with the same exact times."""
    steps = []
    for step in sorted(found.steps, key=lambda s: (s.time, s.name)):
        action, *arguments = step.name.split()
        instance = ActionInstance(names.actions[action], tuple(names.objects[a] for a in arguments))
        steps.append((Fraction(step.time), instance,
                      None if step.duration is None else Fraction(step.duration)))
    return TimeTriggeredPlan(steps, environment)


def from_up(plan: TimeTriggeredPlan, names: _Names) -> Plan:
    """A unified-planning time-triggered plan as casplan's, with its exact times."""
    return Plan(tuple(
        PlanStep(Fraction(start), " ".join([names.name(instance.action),
                                             *(names.name(p.object()) for p in instance.actual_parameters)]),
                 None if duration is None else Fraction(duration))
        for start, instance, duration in plan.timed_actions))


def register(environment=None) -> None:
    """Add casplan to the factory of ``environment`` (the global one by default)."""
    factory = (environment or up.environment.get_environment()).factory
    if NAME not in factory.engines:
        factory.add_engine(NAME, __name__, "CasplanEngine")


register()
