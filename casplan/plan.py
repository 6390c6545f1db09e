"""Timed plans: what the planner produces and the validator reads.

Times and durations are exact rationals when they come from the planner and
the decimal text's exact value when read from a file, so that nothing is
rounded twice; the standard text format prints three decimals by default,
``str`` the exact values. A plan that ends by waiting after its last happening
(``--semantics exact``) has an ``end``, printed as the last line ``T: @PlanEND``
(the form ENHSP's validator reads).
"""
from __future__ import annotations

from fractions import Fraction

from .record import record


def decimal(x: Fraction, most: int = 12) -> str:
    """``x`` in decimal with the fewest digits (up to ``most``) that give it exactly,
    or rounded to ``most`` digits where it has no shorter expansion."""
    x = Fraction(x)
    digits = next((d for d in range(most + 1) if (x * 10**d).denominator == 1), most)
    scaled = round(abs(x) * 10**digits)
    whole, part = divmod(scaled, 10**digits)
    sign = "-" if x < 0 and scaled else ""
    return f"{sign}{whole}.{part:0{digits}d}" if digits else f"{sign}{whole}"


def exact(x: Fraction) -> str:
    """``x`` exactly: its decimal where that is finite, else ``p/q``."""
    x = Fraction(x)
    rest, twos, fives = x.denominator, 0, 0
    while rest % 2 == 0:
        rest, twos = rest // 2, twos + 1
    while rest % 5 == 0:
        rest, fives = rest // 5, fives + 1
    return decimal(x, max(twos, fives)) if rest == 1 else str(x)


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

    def __str__(self) -> str:
        duration = "" if self.duration is None else f" [{exact(self.duration)}]"
        return f"{exact(self.time)}: ({self.name}){duration}"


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

    def __iter__(self):
        return iter(sorted(self.steps, key=lambda s: s.time))

    def __len__(self) -> int:
        return len(self.steps)

    def __str__(self) -> str:
        """The plan with exact times (``1/3`` where a time has no finite decimal)."""
        end = "" if self.end is None else f"{exact(self.end)}: @PlanEND\n"
        return "".join(f"{step}\n" for step in self) + end

