"""The planning loop: horizons, plan extraction, validation and expansion
(the paper's "discretize and validate", section 4).

For each horizon (number of steps) the encoding is solved; an answer set gives
a timed plan, which casplan's validator checks. A plan it rejects is never
reported. Where an invariant fails, or an event fires or a process switches,
inside a step, the step is expanded at that instant (new numeric variables for
the fluents there, the condition as a constraint on them); where the plan
relied on discretised flows, their sub-steps are made finer; otherwise the
candidate is forbidden; and the horizon is solved again (casplan/refine/: each
answer is decoded there, and the refinement decided). No plan at a horizon
means the next one is tried. The semantics (casplan/semantics.py) is the
encoding's and the validator's alike: under ``exact`` the last step of a plan
may be a wait, whose end is the plan's end.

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

from .encode.facts import VARIANTS, Encoding, encode, options_for
from .encode.objective import MINIMISE_TOTAL_TIME, Objective, objective
from .errors import CasplanError, UnsupportedError
from .plan import Plan
from .record import field, record
from .refine.answer import Decoded, decode, timed_plan
from .refine.expansion import KINDS, Refinement, Refiner
from .semantics import SEMANTICS, VAL, Semantics, semantics as semantics_named
from .solve.lpx import IncrementalSolver
from .task.analysis import blocked_goal
from .task.model import TOTAL_TIME, Task
from .validate import read_plan, refused_initial_event, validate
from .validate.report import Report

MAX_EXPANSIONS = 20
DEFAULT_VARIANT = "estim"      # same as basic where no fluent is tracked; measured in bench/HISTORY.md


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
    optimise: bool = False           # go on for plans with a better metric (total-time if none)
    threads: int = 1                 # clingo's solver threads (a portfolio of configurations)
    parallel_after: float = 0.0      # ... from the search after one that took this long (s)
    semantics: str = "val"           # 'val' or 'exact' (casplan/semantics.py)

    def __post_init__(self) -> None:
        """ValueError for options that plan nothing (the command line refuses them
        while reading its arguments)."""
        for name in ("steps", "max_steps", "step", "threads"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or value < 1):
                raise ValueError(f"PlannerOptions.{name} must be a whole number of at least 1, got {value!r}")
        for name in ("time_limit", "tolerance"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"PlannerOptions.{name} must be a positive number, got {value!r}")
        if not (math.isfinite(self.parallel_after) and self.parallel_after >= 0):
            raise ValueError(f"PlannerOptions.parallel_after must be a number of at least 0, "
                             f"got {self.parallel_after!r}")
        if self.semantics not in SEMANTICS:
            raise ValueError(f"PlannerOptions: unknown semantics {self.semantics!r}")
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
    report: Report | None = None     # the validator's, on the plan
    refinements: dict = field(default_factory=dict)   # kind -> how many
    flows: str = "exact"             # how the plan's flows were computed
    parts: dict = field(default_factory=dict)         # kind of contribution -> which
    left_out: int = 0                # statements of base.lp that cannot apply to the task
    metric: Fraction | float | None = None   # the plan's value of the metric (VAL's final value)
    objective: str = ""              # the metric ('minimize (total-time)' for optimise without one)
    optimality: str = ""             # with optimise: what the search proved about the plan
    text: str | None = None          # the plan as printed, valid as it reads
    threads: int = 1                 # the solver threads of the last search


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
         on_progress: Callable[[Progress], None] | None = None,
         on_plan: Callable[[Result], None] | None = None) -> Result:
    """Search for a validated plan of ``task`` (UnsupportedError for tasks the
    encoding cannot express); ``on_plan`` gets each validated plan the moment it
    is found (with ``options.optimise``, every one better than the last)."""
    refused = refused_initial_event(task, semantics_named(options.semantics))
    if refused is not None:
        found = _without_happenings(task, options, refused)
        if on_plan and found.plan is not None:
            on_plan(found)
        return found
    search = _Search(task, options, on_progress)
    if options.optimise:
        return _optimise(search, on_plan)
    for steps in horizons(options):
        found = search.horizon(steps)
        if found is not None:
            if on_plan and found.plan is not None:
                on_plan(found)
            return found
    return search.no_plan(steps)


def _without_happenings(task: Task, options: PlannerOptions, event) -> Result:
    """The answer where the semantics refuses every plan with a happening, for
    ``event`` is enabled in the initial state (VAL's rule, casplan/semantics.py):
    the empty plan if the goal holds in the initial state, else no plan at all."""
    semantics = semantics_named(options.semantics)
    empty = Plan(())
    report = validate(task, empty, options.tolerance, semantics)
    why = (f"the event ({event.name}) is enabled in the initial state, and VAL permits no "
           "event to be in a plan with a happening (--semantics exact fires it at time 0)")
    if report.valid:            # (an empty text: nothing to round)
        found = Result(plan=empty, status="plan", steps=0, report=report, text="",
                       message=f"the empty plan: {why}, and the goal holds in the initial state")
        if task.metric is not None or options.optimise:
            found.metric = report.metric if task.metric is not None else report.time
            found.objective = str(task.metric or MINIMISE_TOTAL_TIME)
        if options.optimise:
            found.optimality = "the only valid plan"
        return found
    return Result(plan=None, status="bound", steps=0,
                  message=f"no plan under --semantics {semantics.name}: {why}; without "
                          "happenings the goal does not hold")


def _optimise(search: _Search, on_plan: Callable[[Result], None] | None) -> Result:
    """Plans with a better metric until no better one exists within the bound
    (or the time limit ends the search): each horizon is searched again, below
    the best value so far, until it has no plan better by the improvement step
    (the tolerance). Below that step, bounds further down are tried (a cut that
    doubles after each success, halved between the last success and the last
    failure), so that a metric that improves in small continuous steps takes
    a logarithmic number of searches, not one per step."""
    goal = objective(search.encoding)
    solver = search.solver
    solver.optimise(goal)
    step = Fraction(str(search.options.tolerance))
    best: Result | None = None
    trials = 0
    for steps in horizons(search.options):
        cut, unreached = step, None     # a cost no plan of this horizon reaches
        while True:
            guard = None
            if best is not None:
                cost = goal.cost(best.metric)
                target = cost - cut
                if unreached is not None:
                    if unreached >= cost - step:
                        break
                    target = max(min(target, (unreached + cost) / 2), unreached)
                if target < cost - step:
                    trials += 1
                    guard = f"better({trials})"
                    solver.stand("trial", f"trial{trials}", goal.bound(target, f"trial{trials}", guard),
                                 guard)
            found = search.horizon(steps)
            if guard is not None:
                solver.withdraw("trial", guard)
            if found is not None and found.status == "timeout":
                if best is None:
                    return found
                return search.finish(best, "best found within the time limit")
            if found is None:
                if guard is None:
                    break           # no plan better by a step: the next horizon
                unreached, cut = target, step
                continue
            found.objective = goal.describe()
            if goal.metric.expr != TOTAL_TIME and not math.isfinite(found.report.metric):
                found.metric = found.report.metric
                return search.finish(found, f"not optimised: its metric is {found.metric} in "
                                            "floating point (as VAL computes it), where no better "
                                            "plan can be told apart")
            found.metric = metric_value(goal, found.report)
            if on_plan:
                on_plan(found)
            best = found
            cut *= 2
            bounds = len(search.progress)
            solver.stand("bound", f"bound{bounds}",
                         goal.bound(goal.cost(best.metric) - step, f"bound{bounds}"))
    if best is None:
        return search.no_plan(steps)
    return search.finish(best, search.optimality(steps))


def metric_value(goal: Objective, report) -> Fraction:
    """The metric of a validated plan: total-time exactly, any other metric as the
    validator computed it at the plan's end (in its floats)."""
    if goal.metric.expr == TOTAL_TIME:
        return Fraction(report.time)
    return Fraction(report.metric).limit_denominator(10**9)


class _Search:
    """One planning run: the encoding, its solver, the time limit, and what
    happened at each horizon."""

    def __init__(self, task: Task, options: PlannerOptions,
                 on_progress: Callable[[Progress], None] | None):
        self.task, self.options, self.on_progress = task, options, on_progress
        self.deadline = Deadline(options.time_limit)
        self.times: dict[str, float] = {}
        started = time.perf_counter()
        self.semantics = semantics_named(options.semantics)
        self.encoding = encode(task, options_for(self.semantics, variant=options.variant,
                                                 separation=Fraction(str(options.tolerance)),
                                                 symmetry=options.symmetry,
                                                 idle_tail=options.steps is not None or options.step > 1))
        self.times["encode"] = time.perf_counter() - started
        self.solver = _solver(self.encoding, options)
        self.statistics = self.solver.statistics if options.statistics else dict
        self.times["setup"] = self.solver.setup_time
        self.progress: list[Progress] = []
        self.refiner = Refiner(self.encoding, self.solver.approximation)
        self.refinements = dict.fromkeys(KINDS, 0)   # kind -> how many were made
        self.unprintable = None   # (steps, why) of the last plan that broke once printed
        self.within_slack = None  # (Result, why): the horizon's plan valid only in VAL's slack
        self.abandoned: list[int] = []   # horizons given up after MAX_EXPANSIONS refinements
        # horizons whose "no plan" rests on assignments the theory skipped unproven
        self.unproven: list[int] = []
        self.approximate = False         # a plan relied on discretised flows

    def note(self, p: Progress) -> None:
        self.progress.append(p)
        if self.on_progress:
            self.on_progress(p)

    def result(self, found: Plan | None, status: str, steps: int, message: str = "",
               report=None, flows: str = "exact", text: str | None = None) -> Result:
        if status == "timeout" and self.unprintable is not None:
            message += f"; {_unprintable(*self.unprintable)}"
        return Result(plan=found, status=status, steps=steps, message=message,
                      progress=self.progress, times=self.times, report=report,
                      refinements=self.refinements, flows=flows,
                      parts=self.encoding.flows.kinds, left_out=self.encoding.left_out,
                      text=text, threads=self.solver.searched_with)

    def horizon(self, steps: int) -> Result | None:
        """Solve one horizon until a candidate is validated as printed (a Result
        with status 'plan'), the time runs out ('timeout'), or no candidate is
        left (None); a rejected candidate refines the encoding and the horizon is
        solved again. A plan valid as printed only within VAL's slack is kept,
        and returned, with a note, if no plan with room is found at the horizon."""
        if self.deadline.passed():      # a horizon begun after the deadline is not one tried
            return self.out_of_time(steps)
        ground = self.solver.extend(steps - 1, deadline=self.deadline.end)
        self.within_slack = None
        for _ in range(MAX_EXPANSIONS + 1):
            if self.deadline.passed():
                self.note(Progress(steps, "timeout", ground, 0.0, {}))
                return self.out_of_time(steps)
            skipped = self.skipped()
            status, answer, solve_time = self.solver.solve(self.deadline.left())
            if status == "unsat" and self.skipped() > skipped and steps not in self.unproven:
                self.unproven.append(steps)
            if status != "sat":
                self.note(Progress(steps, "timeout" if status == "timeout" else "no plan",
                                   ground, solve_time, self.statistics()))
                return self.out_of_time(steps) if status == "timeout" else self.exhausted()
            done, ground = self.candidate(steps, decode(answer), ground, solve_time)
            if done is not None:
                return done
        self.abandoned.append(steps)
        return self.exhausted()

    def skipped(self) -> int:
        """Assignments the non-linear theory has skipped without a proof so far."""
        return self.solver.nonlinear.skipped() if self.solver.nonlinear else 0

    def out_of_time(self, steps: int) -> Result:
        return self.slack_only(*self.within_slack) if self.within_slack else \
            self.result(None, "timeout", steps, "time limit reached")

    def exhausted(self) -> Result | None:
        """The end of a horizon without a plan valid with room to spare."""
        return self.slack_only(*self.within_slack) if self.within_slack else None

    def candidate(self, steps: int, decoded: Decoded, ground: float,
                  solve_time: float) -> tuple[Result | None, float]:
        """Validate the candidate ``decoded``: the Result to return (a plan, or
        one valid only within VAL's slack once nothing better can be found), or
        None after refining the encoding, with the time the refinement took."""
        found = timed_plan(self.encoding, decoded)
        report, text, printed = self.check(found)
        if text is not None:
            done = self.accepted(found, steps, report, decoded, text)
            if printed is None:
                self.note(Progress(steps, "plan", ground, solve_time, self.statistics()))
                return done, ground
            self.within_slack = self.within_slack or (done, printed.message)
        elif printed is not None:
            self.unprintable = (steps, printed.message)
        what = "rejected" if text is None else "has no room"
        shown = report if printed is None else printed
        self.note(Progress(steps, f"{what}{' once printed' if printed else ''} "
                           f"({shown.category}: {shown.message})",
                           ground, solve_time, self.statistics()))
        started = time.perf_counter()
        count = len(self.progress)
        if printed is None:
            step = self.refiner.rejected(decoded, report, count)
        else:
            step = self.refiner.unprintable(printed, count)
            if step is None and text is not None:
                return self.slack_only(*self.within_slack), ground
            step = step or self.refiner.forbid(decoded, count)
        self.apply(step)
        return None, time.perf_counter() - started

    def check(self, found: Plan) -> tuple[Report, str | None, Report | None]:
        """The validator's report on ``found`` and, if valid, how it fares once
        printed (``printable``)."""
        checked = time.perf_counter()
        report = validate(self.task, found, self.options.tolerance, self.semantics)
        text = printed = None
        if report.valid:
            text, printed = printable(self.task, found, self.options.tolerance, self.semantics)
        self.times["validate"] = self.times.get("validate", 0.0) + time.perf_counter() - checked
        return report, text, printed

    def accepted(self, found: Plan, steps: int, report: Report, decoded: Decoded,
                 text: str) -> Result:
        """The Result of a plan validated as printed in ``text``."""
        contexts = self.encoding.flows.contexts
        used = [contexts[i.context] for i in decoded.inflows]
        approximate = any(c.discretised for c in used)
        self.approximate |= approximate
        flows = f"approximate ({self.solver.approximation.describe()})" if approximate else \
            "closed form" if any(not c.exact for c in used) else "exact"
        done = self.result(found, "plan", steps, report=report, text=text, flows=flows)
        if self.task.metric is not None:
            done.metric, done.objective = report.metric, str(self.task.metric)
        return done

    def slack_only(self, done: Result, why: str) -> Result:
        """``done``, a plan valid as printed only within VAL's slack, with a note."""
        self.note(Progress(done.steps, "plan (within VAL's slack)", 0.0, 0.0, {}))
        done.message = (f"the plan holds only within VAL's slack of 1e-4 (without it, {why}); "
                        f"no plan with room to spare was found with {done.steps} steps")
        return done

    def apply(self, step: Refinement) -> None:
        self.refinements[step.kind] += 1
        if step.kind != "discretise":
            self.solver.refine(step.text, step.parts)

    def no_plan(self, last: int) -> Result:
        """The answer when no horizon up to ``last`` has a plan, and why if known:
        a reason no plan can exist at all, or one that plans ending by waiting
        would not have."""
        message = f"no plan with at most {last} steps"
        if self.unprintable is not None:
            message += (" stays valid once its times are printed in decimal: "
                        f"{_unprintable(*self.unprintable)}, and none was found with room "
                        "to spare")
        elif self.abandoned or self.unproven:
            message = f"no plan found with at most {last} steps ({self.not_ruled_out()})"
        blocked = blocked_goal(self.task)
        if blocked is not None:
            message += f"; no plan exists at all: {blocked}"
        elif self.ends_by_waiting():
            message += (f"; with {last} steps the goal is reached only by waiting after the last "
                        "happening, and a PDDL+ plan ends at its last happening (as in VAL; "
                        "--semantics exact lets it end by waiting)")
        return self.result(None, "bound", last, message)

    def ends_by_waiting(self) -> bool:
        """Whether the largest horizon has a plan once plans may end by waiting
        (asked for tasks with processes, under VAL's semantics). That only
        explains the failure, and is a search of its own: it gets as long as the
        planning took, at least a second, and nothing past the deadline."""
        deadline = self.deadline
        if not self.task.processes or self.semantics.end_by_waiting or deadline.passed():
            return False
        explaining = max(1.0, time.perf_counter() - deadline.began)
        if deadline.end is not None:
            explaining = min(explaining, deadline.left())
        return self.solver.solve_ending_by_waiting(explaining)

    def finish(self, best: Result, optimality: str) -> Result:
        """The best plan, with what the search proved about it (its progress and
        times are the search's own lists, so they hold all it did)."""
        best.optimality = optimality
        return best

    def not_ruled_out(self) -> str:
        """Why the horizons searched without a plan may still have one."""
        why = []
        if self.abandoned:
            why.append(f"the search gave up on {_horizons(self.abandoned)} after "
                       f"{MAX_EXPANSIONS} refinements each")
        if self.unproven:
            why.append(f"on {_horizons(self.unproven)} it skipped assignments whose "
                       "non-linear constraints the numerical method could not decide "
                       "(or decided only on discretised flows)")
        return "; ".join(why) + ", so a plan there is not ruled out"

    def optimality(self, last: int) -> str:
        """What the search proved about the last plan once no better one was found."""
        if self.abandoned or self.unproven:
            return (f"best found with at most {last} steps (not proved optimal: "
                    f"{self.not_ruled_out()})")
        if self.approximate:
            return (f"best found with at most {last} steps (not proved optimal: discretised "
                    "flows may miss plans)")
        return f"optimal within {last} steps"


def _unprintable(steps: int, why: str) -> str:
    return (f"the plans found with {steps} steps hold only with exact rational times "
            f"(printed in decimal, {why})")


def _horizons(steps: list[int]) -> str:
    return ("the horizon of " if len(steps) == 1 else "the horizons of ") + \
        ", ".join(map(str, steps)) + " steps"


def _solver(encoding: Encoding, options: PlannerOptions):
    if options.solver == "ezcsp":
        if encoding.flows.nonlinear or encoding.conditions.derive.by_ident:
            raise UnsupportedError("the generate-and-test solver (--solver ezcsp) has linear "
                                   "constraints only; this task has non-linear change or "
                                   "non-linear expressions")
        from .solve.ezcsp import GenerateAndTest    # lazy: only --solver ezcsp needs it (1 ms)
        return GenerateAndTest(encoding)
    arguments = ["--heuristic=Domain"] if "#heuristic" in encoding.base else []  # heur, eager
    return IncrementalSolver(encoding, arguments, options.threads, options.parallel_after)


def printable(task: Task, plan: Plan, tolerance: float, semantics: Semantics = VAL):
    """How ``plan`` (valid under ``semantics``) fares once printed: ``(text,
    None)``, a text valid as it reads and without the semantics' slack; ``(text,
    report)``, one valid only within that slack, with the strict validator's
    report; ``(None, report)``, none valid (its validity hinged on exact
    rational times, or a time printed as a double, 1.8e308 for a duration
    a little below it, has its end beyond casplan's numbers), with the report
    of the printed plan."""
    texts = (format_plan(plan), plan.format(12))
    within_slack = unreadable = None
    for text in texts:
        try:
            written = read_plan(text, task, semantics=semantics)
        except CasplanError as refused:
            if text is texts[0]:
                unreadable = Report(False, "unreadable", refused.message)
            continue
        if (_steps(written) == _steps(plan) and written.end == plan.end) or \
                validate(task, written, tolerance, semantics).valid:
            strict = validate(task, written, tolerance, semantics, strict=True)
            if strict.valid:
                return text, None
            within_slack = within_slack or (text, strict)
    return within_slack or (None, unreadable or validate(
        task, read_plan(texts[0], task, semantics=semantics), tolerance, semantics))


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
    times = [v for s in plan.steps for v in (s.time, s.duration or Fraction(0))]
    d = max((digits(v) for v in times + [plan.end or Fraction(0)]), default=3)
    return plan.format(d)
