"""Timed plans: what the planner produces and the validator reads.

Times and durations are exact rationals when they come from the planner and
the decimal text's exact value when read from a file, so that nothing is
rounded twice; the standard text format prints three decimals by default.
A plan that ends by waiting after its last happening (``--semantics exact``)
has an ``end``, printed as the last line ``T: @PlanEND`` (the form ENHSP's
validator reads).
"""
from __future__ import annotations

from fractions import Fraction

from .record import record


@record(frozen=True)
class PlanStep:
    time: Fraction
    name: str                      # 'refuel gen tank1': schema and arguments, lower case
    duration: Fraction | None = None
    line: int | None = None        # line in the plan file, for messages

    def format(self, digits: int = 3) -> str:
        text = f"{float(self.time):.{digits}f}: ({self.name})"
        if self.duration is not None:
            text += f" [{float(self.duration):.{digits}f}]"
        return text


@record(frozen=True)
class Plan:
    steps: tuple[PlanStep, ...]
    end: Fraction | None = None    # where the plan ends, when it ends by waiting

    def format(self, digits: int = 3) -> str:
        ordered = sorted(self.steps, key=lambda s: s.time)
        text = "".join(step.format(digits) + "\n" for step in ordered)
        if self.end is not None:
            text += f"{float(self.end):.{digits}f}: @PlanEND\n"
        return text

    def makespan(self) -> Fraction:
        last = max((s.time + (s.duration or 0) for s in self.steps), default=Fraction(0))
        return last if self.end is None else max(last, self.end)
