"""What a plan does over time, sampled from casplan's validator: the fluent values
densely along every stretch of continuous change (not only at happenings), the
happenings, the events fired and the intervals in which each process runs.

The validator's own simulation is run, so the curves are the trajectory on which
it judged the plan; an invalid plan is followed up to its first flaw.
"""
from __future__ import annotations

import math

from ..plan import Plan, PlanStep
from ..record import record
from ..expr import Fluent
from ..task.model import Task
from ..validate.happenings import happenings
from ..validate.report import Report
from ..validate.simulate import Simulation

POINTS = 600          # samples over the whole plan, shared out by the stretches' lengths


@record
class Timeline:
    times: list[float]                                   # in time order; a jump repeats its time
    values: dict[Fluent, list[float]]                    # per fluent, beside times (nan: undefined)
    happenings: list[tuple[float, tuple[str, ...]]]      # planned happenings and their snaps
    events: list[tuple[float, tuple[str, ...]]]          # events fired
    processes: dict[str, list[tuple[float, float]]]      # '(name args)' -> intervals running
    steps: tuple[PlanStep, ...]
    end: float                                           # the last happening (or the failure)
    report: Report

    def changing(self) -> list[Fluent]:
        """The fluents whose value is not the same throughout."""
        def constant(series: list[float]) -> bool:
            known = [v for v in series if not math.isnan(v)]
            return not known or len(known) == len(series) and max(known) == min(known)
        return [f for f, series in self.values.items() if not constant(series)]


class _Sampling(Simulation):
    """The validator's simulation, keeping each stretch of continuous change with
    the number of trace entries made before it."""

    def __init__(self, task: Task):
        super().__init__(task)
        self.stretches: list[tuple[int, float, float, object]] = []

    def evolved(self, flow, end: float) -> None:
        self.stretches.append((len(self.trace), float(self.time), end, flow))


def timeline(task: Task, plan: Plan, tolerance: float = 0.01, points: int = POINTS) -> Timeline:
    """Run ``plan`` on ``task`` as the validator does and sample it (CasplanError if a
    step names no action of the task)."""
    simulation = _Sampling(task)
    report = simulation.run(plan, happenings(task, plan, tolerance))
    trace = simulation.trace
    end = float(report.time if report.time is not None else (trace[-1].time if trace else 0))
    span = end or 1.0
    samples: list[tuple[float, dict]] = []
    stretches = iter(simulation.stretches)
    pending = next(stretches, None)
    for index in range(len(trace) + 1):
        while pending is not None and pending[0] <= index:
            _, start, length, flow = pending
            n = max(2, math.ceil(points * length / span))
            samples += [(start + length * k / n, flow.at(length * k / n)) for k in range(n + 1)]
            pending = next(stretches, None)
        if index < len(trace):
            samples.append((float(trace[index].time), trace[index].values))
    shown = sorted({f for _, values in samples for f in values} | set(task.fluents), key=str)
    processes: dict[str, list[tuple[float, float]]] = {}
    started: dict[str, float] = {}
    for entry in trace:
        for name in entry.names:
            if entry.what == "process start":
                started[name] = float(entry.time)
            elif entry.what == "process stop":
                processes.setdefault(name, []).append((started.pop(name), float(entry.time)))
    for name, begun in started.items():
        processes.setdefault(name, []).append((begun, end))
    return Timeline(
        times=[t for t, _ in samples],
        values={f: [float(values[f]) if f in values else math.nan for _, values in samples]
                for f in shown},
        happenings=[(float(e.time), e.names) for e in trace if e.what == "happening"],
        events=[(float(e.time), e.names) for e in trace if e.what == "events"],
        processes=processes, steps=tuple(sorted(plan.steps, key=lambda s: s.time)),
        end=end, report=report)


def select(line: Timeline, names: list[str] | None) -> list[Fluent]:
    """The fluents to draw: those ``names`` match (a function name matches all its
    fluents; ``fuel g`` or ``(fuel g)`` one), or every fluent that changes."""
    if not names:
        return line.changing() or list(line.values)
    wanted = {" ".join(n.strip("()").lower().split()) for n in names}
    chosen = [f for f in line.values if f.name in wanted or str(f).strip("()") in wanted]
    missing = wanted - {f.name for f in chosen} - {str(f).strip("()") for f in chosen}
    if missing:
        from ..errors import CasplanError
        known = sorted({f.name for f in line.values})
        raise CasplanError(f"no numeric fluent {', '.join(sorted(missing))} in the task "
                           f"(its fluents: {', '.join(known) or 'none'})")
    return chosen
