"""Executing a plan under PDDL+ semantics as VAL does, to find its first flaw.

The state (true atoms, fluent values) starts at the initial state at time 0.
Before each happening the world evolves continuously: the rates of the running
durative actions and active processes change the fluents (``flow``); an event
fires at the first instant its precondition holds, a process starts or stops at
the first instant its precondition changes, and each of those instants splits
the evolution (``search``). The over-all conditions of running durative
actions and the task's global invariants must hold throughout. At a happening,
every member's condition is checked in the same state, the members must not
interfere (``mutex``), and their effects are applied together; then events fire
in cascade until none is enabled, an event never firing twice at one instant.
Under VAL's reading no event may be enabled in the initial state of a plan
with a happening, and a plan without one is judged by the goal in the initial
state alone; under exact semantics those events fire at time 0.
The plan ends at its last happening, where the goal must hold; under exact
semantics a plan may state a later end (``T: @PlanEND``), up to which the world
evolves further, and the goal is checked there, after the events at ``T``.
Comparisons at points are decided as the semantics says (``comparer``), and
under exact semantics the events that the evolution enables just at a
happening fire before it.
"""
from __future__ import annotations

from fractions import Fraction

from ..errors import CasplanError
from ..limits import checkpoint
from ..plan import Plan
from ..semantics import VAL, Semantics
from ..expr import (Compare, Condition, DurationVar, Fluent, Op,
                         comparisons_of, fluents_of, make_and)
from ..task.model import TOTAL_TIME, Effect, Task
from .conditions import (Undefined, comparer, exact_compare, holds, holds_if_defined,
                         ieee_divide, value, violated_part)
from .flow import Flow, bind_duration
from .happenings import Happening, Snap, happenings
from .mutex import Member, find_conflict
from .report import Report, TraceEntry, format_time, format_value
from .search import first_interval, first_true, first_violation
from .triggers import Changes, offered

MAX_SWITCHES = 10_000      # events and process switches between two happenings


def validate(task: Task, plan: Plan, tolerance: float = 0.01,
             semantics: Semantics = VAL, strict: bool = False) -> Report:
    """Check ``plan`` against ``task`` under ``semantics``; ``tolerance`` is VAL's
    ``-t``: snaps closer than a tenth of it form one happening, and (under VAL's
    semantics) a linear invariant may be off by that tenth at the ends of an
    interval. ``strict``: what the plan requires (preconditions, durations,
    invariants, the goal) must hold exactly, without the semantics' slack;
    events and processes still switch as the semantics says. CasplanError if a
    step names no action of the task or a durative step has no duration, or if
    the plan states an end (``@PlanEND``) that the semantics does not allow or
    that comes before its last happening."""
    points = happenings(task, plan, tolerance)
    if plan.end is not None:
        if not semantics.end_by_waiting:
            raise CasplanError(f"the plan states its end (@PlanEND), which --semantics "
                               f"{semantics.name} does not allow: its plans end at their "
                               "last happening (--semantics exact allows it)")
        last = max((p.time for p in points), default=Fraction(0))
        if plan.end < last:
            raise CasplanError(f"the plan ends (@PlanEND) at {format_time(plan.end)}, before "
                               f"its last happening at {format_time(last)}")
    accuracy = tolerance / 10 if semantics.slack and not strict else 0.0
    return Simulation(task, semantics, accuracy, strict).run(plan, points)


def refused_initial_event(task: Task, semantics: Semantics):
    """An event enabled in the initial state where ``semantics`` does not fire
    such events but refuses every plan with a happening (VAL's rule,
    casplan/semantics.py); None if there is none."""
    if semantics.initial_events:
        return None
    compare = comparer(semantics)
    values = {f: float(v) for f, v in task.init_values.items()}
    return next((e for e in task.events
                 if holds_if_defined(e.precondition, task.init_true, values, compare)), None)


class Failure(Exception):
    def __init__(self, report: Report):
        super().__init__(report.message)
        self.report = report


class Simulation:
    def __init__(self, task: Task, semantics: Semantics = VAL, accuracy: float = 0.001,
                 strict: bool = False):
        self.task = task
        self.compare = comparer(semantics)                  # of events and processes
        self.require = exact_compare if strict else self.compare   # of what the plan requires
        self.semantics = semantics
        self.accuracy = accuracy                    # VAL's, for invariants along flows
        self.strict = strict
        self.atoms = set(task.init_true)
        self.values: dict[Fluent, float] = {f: float(v) for f, v in task.init_values.items()}
        self.time: Fraction | float = Fraction(0)   # exact at happenings
        self.running: dict[int, Snap] = {}          # plan step -> its start snap
        self.active: dict = {}                       # active processes (ordered set)
        self.fired: set = set()                      # events fired at this instant
        self.switched: set = set()                   # processes switched by a flow at this instant
        self.trace: list[TraceEntry] = []
        self.global_names = {inv.name for inv in task.invariants}

    # ------------------------------------------------------------------ run

    def run(self, plan: Plan, points: list[Happening]) -> Report:
        try:
            self.record("initial state", ())
            if self.semantics.initial_events or points:
                self.refuse_initial_events()
                self.settle()
            self.check_global_invariants()
            for happening in points:
                self.advance(happening.time)
                if self.semantics.events_first:
                    self.settle()
                self.settle(self.apply(happening))
                self.check_global_invariants()
            if plan.end is not None:
                self.advance(plan.end)
                self.move_to(plan.end)
                self.settle()
                self.check_global_invariants()
                self.record("plan end", ())
            if not self.holds(self.task.goal):
                part = self.violated(self.task.goal)
                self.fail("goal-not-satisfied",
                          f"the goal is not satisfied at the end of the plan (time "
                          f"{format_time(self.time)}): {self.explain(part)} is false",
                          condition=part, source="goal")
            return Report(True, message="plan valid", time=self.time,
                          metric=self.metric(plan), state=dict(self.values), trace=self.trace)
        except Failure as failure:
            failure.report.trace = self.trace
            return failure.report
        except Undefined as undefined:
            return Report(False, "undefined-value",
                          f"the fluent {undefined.fluent} is read at time "
                          f"{format_time(self.time)} but has no value",
                          time=self.time, state=dict(self.values), trace=self.trace)

    def metric(self, plan: Plan):
        """VAL's final value: the metric, or the number of steps (plan steps and
        timed initial literals) when the problem has none."""
        if self.task.metric is None:
            return len(plan.steps) + len(self.task.timed_literals)
        if self.task.metric.expr == TOTAL_TIME:
            return self.time
        return value(self.task.metric.expr, {**self.values, TOTAL_TIME: float(self.time)})

    # ------------------------------------------------------------------ time points

    def move_to(self, time: Fraction | float) -> None:
        if float(time) != float(self.time):
            self.fired.clear()
            self.switched.clear()
        self.time = time

    def apply(self, happening: Happening) -> Changes:
        """Check and apply the snaps of one happening; what they changed."""
        self.move_to(happening.time)
        for snap in happening.snaps:
            self.check_snap(snap)
        changes = self.apply_together([self.member(s) for s in happening.snaps],
                                      [(s.effect, s.duration) for s in happening.snaps])
        for snap in happening.snaps:
            if snap.kind == "start":
                self.running[snap.step] = snap
            elif snap.kind == "end":
                self.running.pop(snap.step, None)
        self.record("happening", tuple(s.name for s in happening.snaps))
        return changes

    def check_snap(self, snap: Snap) -> None:
        duration = None if snap.duration is None else float(snap.duration)
        if not self.holds(snap.precondition, duration):
            part = self.violated(snap.precondition, duration)
            self.fail("precondition",
                      f"the condition {self.explain(part)} of {snap.name} is false at time "
                      f"{format_time(self.time)}", condition=part, source=snap.name)
        if snap.kind == "start":
            for constraint in snap.op.duration:
                bound = value(constraint.value, self.values)
                if not self.require(constraint, duration, bound):
                    self.fail("duration",
                              f"the duration {format_value(snap.duration)} of {snap.name} "
                              f"violates {constraint} = {format_value(bound)} at time "
                              f"{format_time(self.time)}",
                              condition=Compare(constraint.op, DurationVar(), constraint.value),
                              source=snap.name)

    @staticmethod
    def member(snap: Snap) -> Member:
        reads = snap.precondition
        if snap.kind == "start":
            reads = make_and([reads] + [Compare(c.op, DurationVar(), c.value)
                                        for c in snap.op.duration])
        return Member(snap.name, reads, snap.effect)

    def apply_together(self, members: list[Member],
                       effects: list[tuple[Effect, Fraction | None]]) -> Changes:
        """Apply simultaneous effects, computed on the state before any of them;
        what they changed."""
        conflict = find_conflict(members)
        if conflict is not None:
            self.fail("mutex", f"at time {format_time(self.time)}, {conflict.describe()}",
                      source=conflict.first)
        updates = []
        for effect, duration in effects:
            d = None if duration is None else float(duration)
            for a in effect.numeric:
                updates.append((a.op, a.fluent, value(a.value, self.values, d)))
        atoms = set(self.atoms)
        values = dict(self.values)
        for effect, _ in effects:
            self.atoms.difference_update(effect.delete)
        for effect, _ in effects:
            self.atoms.update(effect.add)
        for op, fluent, amount in updates:
            if op == "assign":
                self.values[fluent] = amount
                continue
            old = value(fluent, self.values)
            self.values[fluent] = {"increase": old + amount, "decrease": old - amount,
                                   "scale-up": old * amount,
                                   "scale-down": ieee_divide(old, amount)}[op]
        return Changes(frozenset(f for _, f, _ in updates if values.get(f) != self.values[f]),
                       frozenset(atoms ^ self.atoms))

    def settle(self, changes: Changes | None = None) -> None:
        """Fire the enabled events, in rounds, then start and stop processes.
        After a planned happening (its ``changes``), each event fired and each
        process started must not be one that VAL may or may not consider
        (triggers.py), where the semantics is VAL's."""
        if not self.semantics.val_triggers:
            changes = None
        events = self.task.events
        while True:
            fired = [e for e in events if self.triggered(e.precondition)]
            if not fired:
                break
            if changes is not None:
                self.reject_maybe([e for e in fired if offered(e.precondition, changes,
                                                               self.atoms) == "maybe"],
                                  changes, "fire the event")
            changed = self.fire(fired)
            if changes is not None:
                changes = changed
        maybe = []
        if changes is not None:
            maybe = [p for p in self.task.processes if p not in self.active and
                     self.triggered(p.precondition) and
                     offered(p.precondition, changes, self.atoms) == "maybe"]
        self.update_processes()
        if maybe:
            # VAL still starts at once, from the flow that follows, one whose
            # condition compares a fluent that changes there
            changing = set(self.derivatives(exclude=maybe))
            self.reject_maybe([p for p in maybe if not any(
                fluents_of(c.difference()) & changing for c in comparisons_of(p.precondition))],
                changes, "start the process")

    def refuse_initial_events(self) -> None:
        """Fail if the semantics refuses the plan for an event enabled in the
        initial state (VAL's rule)."""
        event = refused_initial_event(self.task, self.semantics)
        if event is not None:
            self.fail("execution-failed",
                      f"the event ({event.name}) is enabled in the initial state (its "
                      f"condition {self.explain(event.precondition)} holds at time 0), and "
                      f"--semantics {self.semantics.name} permits no event to be (as VAL), "
                      "so no plan with a happening is valid (--semantics exact fires it "
                      "at time 0)", condition=event.precondition, source=f"({event.name})")

    def reject_maybe(self, left_out: list, changes: Changes, what: str) -> None:
        """Fail on the first of ``left_out``: events to fire or processes to
        start after ``changes`` that VAL may leave out."""
        if left_out:
            x = left_out[0]
            names = sorted({str(f) for f in changes.fluents}) + sorted(str(a) for a in changes.atoms)
            self.fail("val-trigger",
                      f"at time {format_time(self.time)}, VAL may not {what} ({x.name}): its "
                      f"condition {x.precondition} holds after changes to "
                      f"{', '.join(names)}, and where a happening changes several instances "
                      "of a function, VAL considers those of one instance only",
                      condition=x.precondition, source=f"({x.name})")

    def fire(self, fired: list) -> Changes:
        for e in fired:
            if e in self.fired:
                self.fail("event-twice", f"the event ({e.name}) would fire a second time at "
                          f"time {format_time(self.time)}", condition=e.precondition,
                          source=f"({e.name})")
        changes = self.apply_together([Member(f"({e.name})", e.precondition, e.effect)
                                       for e in fired], [(e.effect, None) for e in fired])
        self.fired.update(fired)
        self.record("events", tuple(f"({e.name})" for e in fired))
        for e in fired:
            if self.triggered(e.precondition):
                self.fail("event-twice", f"the event ({e.name}) does not falsify its "
                          f"precondition {e.precondition} at time {format_time(self.time)}, "
                          "so it would fire again at the same instant",
                          condition=e.precondition, source=f"({e.name})")
        return changes

    def update_processes(self) -> None:
        for p in self.task.processes:
            if p not in self.switched:
                self.switch(p, self.triggered(p.precondition))

    def switch(self, process, on: bool) -> None:
        if on and process not in self.active:
            self.active[process] = None
            self.record("process start", (f"({process.name})",))
        elif not on and process in self.active:
            del self.active[process]
            self.record("process stop", (f"({process.name})",))

    # ------------------------------------------------------------------ continuous change

    def derivatives(self, exclude=()) -> dict:
        """The total rate of each changing fluent (leaving out the processes in
        ``exclude``)."""
        parts: dict[Fluent, list] = {}
        for snap in self.running.values():
            for rate in snap.op.rates:
                parts.setdefault(rate.fluent, []).append(bind_duration(rate.rate, snap.duration))
        for process in self.active:
            if process in exclude:
                continue
            for rate in process.rates:
                parts.setdefault(rate.fluent, []).append(rate.rate)
        return {f: ps[0] if len(ps) == 1 else Op("+", tuple(ps)) for f, ps in parts.items()}

    def advance(self, until: Fraction) -> None:
        """Let the world evolve from the current time to the happening at ``until``."""
        for _ in range(MAX_SWITCHES):
            checkpoint()
            horizon = float(until) - float(self.time)
            if horizon <= 0:
                return
            flow = Flow(self.values, self.derivatives(), horizon)
            when, events, processes = self.next_switch(flow, horizon)
            end = horizon if when is None else when
            self.evolved(flow, end)
            self.check_invariants(flow, end, until if when is None else float(self.time) + end)
            self.values = flow.at(end)
            if when is None:
                self.move_to(until)
                return
            self.move_to(float(self.time) + when)
            for process in processes:
                self.switch(process, process not in self.active)
                self.switched.add(process)
            if events:
                self.fire(events)
            self.settle()
            self.check_global_invariants()
        self.fail("execution-failed", f"more than {MAX_SWITCHES} events and process switches "
                  f"before time {format_time(until)}: the execution does not progress")

    def evolved(self, flow: Flow, end: float) -> None:
        """The world follows ``flow`` from the current time for ``end`` time units
        (for observers: ``casplan.plot`` samples the trajectory in between)."""

    def next_switch(self, flow: Flow, horizon: float):
        """The first instant in [0, horizon) at which events fire or processes start
        or stop, with those events and processes. It is looked for in growing
        windows of the flow (``Flow.windows``), so that an integrated flow is
        computed only up to it."""
        events, processes = [], []
        changing = set(flow.changing)
        for limit in flow.windows() if changing else ():
            for e in self.task.events:
                t = first_true(e.precondition, self.atoms, flow, limit, self.semantics)
                if t is not None:
                    events.append((t, e))
            for p in self.task.processes:
                t = first_interval(p.precondition, self.atoms, flow, limit, p not in self.active,
                                   self.semantics)
                if t == 0 and p in self.switched and self.semantics.slack and any(
                        fluents_of(c.difference()) & changing for c in comparisons_of(p.precondition)):
                    self.fail("execution-failed",
                              f"at time {format_time(self.time)} the process ({p.name}) switches "
                              f"{'on' if p in self.active else 'off'} and, as it does, its "
                              "condition changes back: VAL switches it on and off again "
                              "without end", source=f"({p.name})")
                if t is not None and not (t == 0 and p in self.switched):
                    processes.append((t, p))
            if events or processes:
                break
        if not events and not processes:
            return None, [], []
        when = min(t for t, _ in events + processes)
        close = 1e-12 * max(1.0, when)
        return (when, [e for t, e in events if t - when <= close],
                [p for t, p in processes if t - when <= close])

    def check_invariants(self, flow: Flow, end: float, detected: Fraction | float) -> None:
        """Over-all conditions and global invariants on the open interval (0, end)
        of ``flow``; a violation is reported at ``detected``, the time point that
        ends the interval (as VAL does)."""
        if end <= 0:
            return
        start = float(self.time)
        for source, condition in self.invariants():
            found = first_violation(condition, self.atoms, flow, end, self.semantics,
                                    self.accuracy, self.strict)
            if found is None:
                continue
            t, witness, part = found
            kind = "global invariant" if source in self.global_names else "over-all condition"
            self.fail("invariant",
                      f"the {kind} {part} of {source} becomes false at time {start + t:.10g}"
                      f"{self.values_of(part, flow.at(t))}; checked on the interval from "
                      f"{format_time(self.time)} to {format_time(detected)}",
                      time=detected, condition=part, source=source,
                      interval=(self.time, detected), instant=start + t, witness=start + witness,
                      values=flow.at(t))

    def invariants(self):
        for snap in self.running.values():
            yield f"({snap.op.name})", snap.op.over_all
        for inv in self.task.invariants:
            yield inv.name, inv.condition

    def check_global_invariants(self) -> None:
        for inv in self.task.invariants:
            if not self.holds(inv.condition):
                part = self.violated(inv.condition)
                self.fail("invariant", f"the invariant {self.explain(part)} of {inv.name} is "
                          f"false at time {format_time(self.time)}", condition=part,
                          source=inv.name)

    # ------------------------------------------------------------------ conditions

    def holds(self, cond: Condition, duration: float | None = None) -> bool:
        """Whether a condition the plan requires holds now."""
        return holds(cond, self.atoms, self.values, duration, self.require)

    def triggered(self, cond: Condition) -> bool:
        """Whether the precondition of an event or process holds now."""
        return holds_if_defined(cond, self.atoms, self.values, self.compare)

    def violated(self, cond: Condition, duration: float | None = None) -> Condition:
        return violated_part(cond, self.atoms, self.values, duration, self.require)

    # ------------------------------------------------------------------ reporting

    def explain(self, cond: Condition) -> str:
        """A condition with the current values of the fluents it reads."""
        return f"{cond}{self.values_of(cond, self.values)}"

    @staticmethod
    def values_of(cond: Condition, values) -> str:
        fluents = sorted({f for c in comparisons_of(cond)
                          for f in fluents_of(c.left) | fluents_of(c.right)}, key=str)
        shown = ", ".join(f"{f} = {format_value(values[f])}" if f in values else f"{f} undefined"
                          for f in fluents)
        return f" (where {shown})" if shown else ""

    def record(self, what: str, names: tuple[str, ...]) -> None:
        self.trace.append(TraceEntry(self.time, what, names, dict(self.values),
                                     tuple(sorted(str(a) for a in self.atoms))))

    def fail(self, category: str, message: str, *, time=None, condition=None, source=None,
             interval=None, instant=None, witness=None, values=None) -> None:
        raise Failure(Report(False, category, message, self.time if time is None else time,
                             condition, source, dict(self.values if values is None else values),
                             interval=interval, instant=instant, witness=witness))
