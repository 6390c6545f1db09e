"""From a plan to its happenings: the time points at which something is applied.

Each instantaneous action is one snap; each durative action is a start snap and
an end snap (start + duration); each timed initial literal is a snap. Snaps
that lie within a tenth of the tolerance of the earliest one of a group form one
happening at that earliest time, as in VAL (``Plan::Plan``, ``after``): they
are checked against the same state and applied together.
"""
from __future__ import annotations

from fractions import Fraction

from ..errors import CasplanError
from ..plan import Plan, PlanStep
from ..record import record
from ..expr import TRUE, Condition, in_range, rough
from ..task.model import DurativeAction, Effect, Task


@record(frozen=True)
class Snap:
    kind: str                     # 'action' | 'start' | 'end' | 'til'
    op: object                    # Action, DurativeAction or TimedLiteral
    time: Fraction
    step: int | None = None       # index of the plan step (pairs a start with its end)
    duration: Fraction | None = None

    @property
    def name(self) -> str:
        if self.kind == "til":
            return f"timed initial literal at {self.time}"
        if self.kind == "action":
            return f"({self.op.name})"
        return f"{self.kind} of ({self.op.name})"

    @property
    def precondition(self) -> Condition:
        if self.kind == "action":
            return self.op.precondition
        if self.kind == "start":
            return self.op.at_start
        if self.kind == "end":
            return self.op.at_end
        return TRUE

    @property
    def effect(self) -> Effect:
        if self.kind == "action":
            return self.op.effect
        if self.kind == "start":
            return self.op.start_effect
        if self.kind == "end":
            return self.op.end_effect
        return self.op.effect


@record(frozen=True)
class Happening:
    time: Fraction
    snaps: tuple[Snap, ...]


def snaps_of(task: Task, plan: Plan) -> list[Snap]:
    """All snaps of the plan and the task's timed initial literals, in time order
    (ties: timed literals first, then the plan's order, starts before ends)."""
    snaps = [Snap("til", til, til.time) for til in task.timed_literals]
    for index, step in enumerate(plan.steps):
        op = task.operator(step.name)
        if op is None:
            raise CasplanError(f"the plan names an unknown action ({step.name})")
        if isinstance(op, DurativeAction):
            if step.duration is None or step.duration < 0:
                raise CasplanError(f"the durative action ({step.name}) at time {step.time} "
                                   "needs a duration of at least 0")
            beyond = end_beyond_range(step)
            if beyond is not None:
                raise CasplanError(beyond)
            snaps.append(Snap("start", op, step.time, index, step.duration))
            snaps.append(Snap("end", op, step.time + step.duration, index, step.duration))
        else:
            snaps.append(Snap("action", op, step.time, index))
    return sorted(snaps, key=lambda s: s.time)


def end_beyond_range(step: PlanStep) -> str | None:
    """Why the end of a durative step (its time plus its duration, each within
    casplan's range of numbers) is not, or None: times become floats along
    the way."""
    end = step.time + (step.duration or 0)
    if in_range(end):
        return None
    return (f"({step.name}) ends beyond the largest number casplan takes, about 1.8e308 "
            f"(a double's): its time plus its duration is {rough(end)}")


def happenings(task: Task, plan: Plan, tolerance: float) -> list[Happening]:
    window = Fraction(str(tolerance)) / 10
    out: list[Happening] = []
    group: list[Snap] = []
    for snap in snaps_of(task, plan):
        if group and snap.time > group[0].time + window:
            out.append(Happening(group[0].time, tuple(group)))
            group = []
        group.append(snap)
    if group:
        out.append(Happening(group[0].time, tuple(group)))
    return out

