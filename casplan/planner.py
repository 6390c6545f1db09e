"""The planning loop: horizons, plan extraction, validation and expansion
(the paper's "discretize and validate", section 4).

For each horizon (number of steps) the encoding is solved; an answer set gives
a timed plan, which casplan's validator checks. A plan it rejects is never
reported. Where an invariant fails, or an event fires or a process switches,
inside a step, the step is expanded at that instant (new numeric variables for
the fluents there, the condition as a constraint on them); where the plan
relied on discretised flows, their sub-steps are made finer; otherwise the
candidate is forbidden; and the horizon is solved again (casplan/encode/
expansion.py). No plan at a horizon means the next one is tried.

A plan is returned only with a text that is valid as it reads: times printed
in decimal are rounded, and a plan that met a condition exactly (a tank filled
to the brim) can break. Then the condition gets room in the encoding and the
horizon is solved again; "no plan" then says that plans were found which hold
only with exact times.
"""
from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Callable

from .encode.facts import VARIANTS, Encoding, Options, encode
from .errors import UnsupportedError
from .plan import Plan, PlanStep
from .record import field, record
from .task.model import DurativeAction, Task

MAX_EXPANSIONS = 20
DEFAULT_VARIANT = "estim"      # same as basic where no fluent is tracked; see bench/RESULTS.md


@record(frozen=True)
class PlannerOptions:
    variant: str = DEFAULT_VARIANT
    solver: str = "lpx"              # 'lpx' (CASP) or 'ezcsp' (generate and test)
    steps: int | None = None         # fixed mode: one horizon, plans of up to this many steps
    max_steps: int = 40
    step: int = 1                    # cumulative mode: horizons 1, 1+step, ...
    time_limit: float | None = None
    tolerance: float = 0.01          # VAL's -t, used to validate and to separate happenings
    symmetry: bool = True
    statistics: bool = True          # solver statistics per horizon (about 0.5 ms each)

    def __post_init__(self) -> None:
        """ValueError for options that plan nothing (the command line refuses them
        while reading its arguments)."""
        for name in ("steps", "max_steps", "step"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or value < 1):
                raise ValueError(f"PlannerOptions.{name} must be a whole number of at least 1, got {value!r}")
        for name in ("time_limit", "tolerance"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"PlannerOptions.{name} must be a positive number, got {value!r}")
        if self.variant not in VARIANTS or self.solver not in ("lpx", "ezcsp"):
            raise ValueError(f"PlannerOptions: unknown variant {self.variant!r} or solver {self.solver!r}")


@record
class Progress:
    """What one solve call did (one line on stderr)."""
    steps: int
    outcome: str                     # 'plan', 'no plan', 'rejected: ...', 'timeout'
    ground_time: float
    solve_time: float
    stats: dict = field(default_factory=dict)


@record
class Result:
    plan: Plan | None
    status: str                      # 'plan', 'bound', 'timeout'
    steps: int
    message: str = ""
    progress: list[Progress] = field(default_factory=list)
    times: dict = field(default_factory=dict)
    report: object = None
    refinements: dict = field(default_factory=dict)   # kind -> how many
    flows: str = "exact"             # how the plan's flows were computed
    parts: dict = field(default_factory=dict)         # kind of contribution -> which
    left_out: int = 0                # statements of base.lp that cannot apply to the task
    text: str | None = None          # the plan as printed, valid as it reads


class Deadline:
    def __init__(self, seconds: float | None):
        self.began = time.perf_counter()
        self.end = None if seconds is None else self.began + seconds

    def left(self) -> float | None:
        return None if self.end is None else max(0.0, self.end - time.perf_counter())

    def passed(self) -> bool:
        return self.end is not None and time.perf_counter() >= self.end


def horizons(options: PlannerOptions) -> list[int]:
    if options.steps is not None:
        return [options.steps]
    return list(range(1, options.max_steps + 1, max(1, options.step)))


def plan(task: Task, options: PlannerOptions = PlannerOptions(),
         on_progress: Callable[[Progress], None] | None = None) -> Result:
    """Search for a validated plan of ``task`` (UnsupportedError for tasks the
    encoding cannot express)."""
    from .validate import validate
    deadline = Deadline(options.time_limit)
    times: dict[str, float] = {}
    started = time.perf_counter()
    encoding = encode(task, Options(variant=options.variant,
                                    separation=Fraction(str(options.tolerance)),
                                    symmetry=options.symmetry,
                                    idle_tail=options.steps is not None or options.step > 1))
    times["encode"] = time.perf_counter() - started
    solver = _solver(encoding, options)
    statistics = solver.statistics if options.statistics else dict
    times["setup"] = solver.setup_time
    progress: list[Progress] = []

    def note(p: Progress) -> None:
        progress.append(p)
        if on_progress:
            on_progress(p)

    refinements = {"checkpoint": 0, "discretise": 0, "room": 0, "forbid": 0}
    seen: dict = {}          # where unforeseen switches got checkpoints (expansion.refinement)
    rooms: dict = {}         # requirements given room (expansion.room)
    unprintable = None       # (steps, why) of the last plan that broke once printed
    # the first plan valid as printed only within VAL's slack (result arguments,
    # and why), returned if no plan with room is found at its horizon
    slack_only = None

    def within_slack() -> Result:
        (found, status, steps, _, report, flows, text), why = slack_only
        note(Progress(steps, "plan (within VAL's slack)", 0.0, 0.0, {}))
        return result(found, status, steps, f"the plan holds only within VAL's slack of "
                      f"1e-4 (without it, {why}); no plan with room to spare was found with "
                      f"{steps} steps", report, flows, text)

    def result(found, status, steps, message="", report=None, flows="exact", text=None) -> Result:
        if status == "timeout" and unprintable is not None:
            message += f"; {_unprintable(*unprintable)}"
        return Result(found, status, steps, message, progress, times, report, refinements, flows,
                      encoding.flows.kinds, encoding.left_out, text)

    last = 0
    for steps in horizons(options):
        last = steps
        ground = solver.extend(steps - 1, deadline=deadline.end)
        for _ in range(MAX_EXPANSIONS + 1):
            if deadline.passed():
                note(Progress(steps, "timeout", ground, 0.0, {}))
                return within_slack() if slack_only else \
                    result(None, "timeout", steps, "time limit reached")
            status, answer, solve_time = solver.solve(deadline.left())
            if status == "timeout":
                note(Progress(steps, "timeout", ground, solve_time, statistics()))
                return within_slack() if slack_only else \
                    result(None, "timeout", steps, "time limit reached")
            if status == "unsat":
                note(Progress(steps, "no plan", ground, solve_time, statistics()))
                break
            found = extract(encoding, answer)
            checked = time.perf_counter()
            report = validate(task, found, options.tolerance)
            times["validate"] = times.get("validate", 0.0) + time.perf_counter() - checked
            text = printed = None
            if report.valid:
                checked = time.perf_counter()
                text, printed = printable(task, found, options.tolerance)
                times["validate"] += time.perf_counter() - checked
            if text is not None:
                flows = "exact"
                if any(a.name == "inflow" and not
                       encoding.flows.contexts[a.arguments[0].number].exact for a in answer.atoms):
                    flows = f"approximate ({solver.approximation.describe()})"
                accepted = (found, "plan", steps, "", report, flows, text)
                if printed is None:
                    note(Progress(steps, "plan", ground, solve_time, statistics()))
                    return result(*accepted)
                if slack_only is None:
                    slack_only = accepted, printed.message
            if printed is not None and text is None:
                unprintable = (steps, printed.message)
            if printed is not None:
                report = printed
            what = "rejected" if text is None else "has no room"
            note(Progress(steps, f"{what}{' once printed' if printed else ''} "
                          f"({report.category}: {report.message})",
                          ground, solve_time, statistics()))
            started = time.perf_counter()
            from .encode.expansion import forbid, refinement, room   # (most plans need none)
            if printed is not None:
                step = room(encoding, report, len(progress), rooms)
                if step is None and text is not None:
                    return within_slack()
                step = step or forbid(encoding, answer, len(progress))
            else:
                step = refinement(encoding, answer, report, len(progress), seen)
            if step.kind == "discretise" and not solver.approximation.refine():
                step = forbid(encoding, answer, len(progress))
            refinements[step.kind] += 1
            if step.kind != "discretise":
                solver.refine(step.text, step.parts)
            ground = time.perf_counter() - started
        if slack_only is not None:
            return within_slack()
    message = f"no plan with at most {last} steps"
    if unprintable is not None:
        message += (" stays valid once its times are printed in decimal: "
                    f"{_unprintable(*unprintable)}, and none was found with room to spare")
    # whether waiting would reach the goal only explains the failure, and it is
    # a search of its own at the largest horizon, which can take minutes where
    # the planning took a second (generator-linear-patty p01): it gets as long
    # as the planning took, at least a second, and nothing past the deadline
    explaining = max(1.0, time.perf_counter() - deadline.began)
    if deadline.end is not None:
        explaining = min(explaining, deadline.left())
    if task.processes and not deadline.passed() and solver.solve_ending_by_waiting(explaining):
        message += (f"; with {last} steps the goal is reached only by waiting after the last "
                    "happening, and a PDDL+ plan ends at its last happening (as in VAL)")
    return result(None, "bound", last, message)


def _unprintable(steps: int, why: str) -> str:
    return (f"the plans found with {steps} steps hold only with exact rational times "
            f"(printed in decimal, {why})")


def _solver(encoding: Encoding, options: PlannerOptions):
    if options.solver == "ezcsp":
        if encoding.flows.nonlinear:
            raise UnsupportedError("the generate-and-test solver (--solver ezcsp) has linear "
                                   "constraints only; this task has non-linear change")
        from .solve.ezcsp import GenerateAndTest
        return GenerateAndTest(encoding)
    from .solve.lpx import IncrementalSolver
    domain = "#heuristic" in encoding.base      # base.lp's heur and eager sections
    return IncrementalSolver(encoding, ["--heuristic=Domain"] if domain else [])


def extract(encoding: Encoding, answer) -> Plan:
    """The timed plan of an answer set: planned happenings at the end times of
    their steps; each copy of a durative action lasts from its start to its own
    end (``ends(D,S,T)``: the copy started at step S ends at step T; copies
    that overlap end in any order)."""
    tend = {int(k[5:-1]): v for k, v in answer.values.items() if k.startswith("tend(")}
    steps = [PlanStep(tend[s], encoding.operators[str(h)].name) for h, s in answer.occurs()
             if str(h) in encoding.operators]
    for atom in answer.atoms:
        if atom.name == "ends":
            term, start, end = str(atom.arguments[0]), atom.arguments[1].number, atom.arguments[2].number
            op: DurativeAction = encoding.operators[term]
            steps.append(PlanStep(tend[start], op.name, tend[end] - tend[start]))
    return Plan(tuple(sorted(steps, key=lambda p: (p.time, p.name))))


def printable(task: Task, plan: Plan, tolerance: float):
    """How ``plan`` (valid) fares once printed: ``(text, None)``, a text valid as
    it reads and without VAL's slack; ``(text, report)``, one valid only within
    that slack, with the strict validator's report; ``(None, report)``, none
    valid (its validity hinged on exact rational times), with the report of
    the printed plan."""
    from .validate import read_plan, validate
    within_slack = None
    for text in (format_plan(plan), plan.format(12)):
        written = read_plan(text, task)
        if _steps(written) == _steps(plan) or validate(task, written, tolerance).valid:
            strict = validate(task, written, tolerance, strict=True)
            if strict.valid:
                return text, None
            within_slack = within_slack or (text, strict)
    return within_slack or (None, validate(task, read_plan(format_plan(plan), task), tolerance))


def _steps(plan: Plan) -> list[tuple]:
    return [(s.time, s.name, s.duration) for s in plan.steps]


def format_plan(plan: Plan) -> str:
    """The plan with the fewest decimals (at least 3) that give its exact times,
    up to 9; the planner validates this text again before printing it."""
    def digits(x: Fraction) -> int:
        for d in range(3, 10):
            if (x * 10**d).denominator == 1:
                return d
        return 9
    d = max((digits(v) for s in plan.steps for v in (s.time, s.duration or Fraction(0))), default=3)
    return plan.format(d)
