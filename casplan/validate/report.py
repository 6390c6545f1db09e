"""The outcome of validating a plan: for the user (plain words), for scripts
(JSON) and for the planner (the violated condition, where and when).
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from ..record import field, record
from ..expr import Condition

# reasons that mean the input could not be validated at all (exit status 2)
ERROR_CATEGORIES = {"undefined-value"}


def format_time(t: Fraction | float | None) -> str:
    if t is None:
        return "-"
    if isinstance(t, Fraction):
        return str(t.numerator) if t.denominator == 1 else f"{float(t):.10g}"
    return f"{t:.10g}"


def format_value(v: float | Fraction) -> str:
    if isinstance(v, Fraction):
        return format_time(v)
    if math.isinf(v) or math.isnan(v):
        return str(v)
    return f"{v:.10g}"


@record(frozen=True)
class TraceEntry:
    """One point of the execution: what happened at ``time`` and the values after."""
    time: Fraction | float
    what: str                      # 'happening', 'events', 'process start', ...
    names: tuple[str, ...]
    values: dict = field(default_factory=dict)
    atoms: tuple[str, ...] = ()

    def format(self) -> str:
        head = f"{format_time(self.time)}: {self.what}: " + ", ".join(self.names)
        vals = " ".join(f"{f}={format_value(v)}" for f, v in sorted(self.values.items(), key=lambda i: str(i[0])))
        return head + (f"\n    {vals}" if vals else "")

    def to_dict(self) -> dict[str, Any]:
        return {"time": _json_number(self.time), "what": self.what, "names": list(self.names),
                "values": {str(f): _json_number(v) for f, v in self.values.items()},
                "atoms": list(self.atoms)}


@record
class Report:
    """``valid`` plus, for a failure, VAL's reason ``category`` (goal-not-satisfied,
    precondition, duration, invariant, mutex, event-twice, undefined-value,
    execution-failed; and val-trigger, where VAL may not start a process or
    fire an event that PDDL+ starts or fires, casplan/validate/triggers.py), the
    ``time`` of the failing happening, the violated ``condition``, its
    ``source`` (action, event, invariant), the fluent values there (``state``)
    and, for a condition that fails between happenings, the ``interval`` checked
    and the ``instant`` at which the condition first became false, with a
    ``witness``, an instant where it is false (where the planner's refinement
    looks: the first instant may be just where the candidate crossed its bound)."""
    valid: bool
    category: str | None = None
    message: str = ""
    time: Fraction | float | None = None
    condition: Condition | None = None
    source: str | None = None
    state: dict = field(default_factory=dict)
    metric: Fraction | float | None = None
    interval: tuple | None = None
    instant: float | None = None
    witness: float | None = None
    trace: list[TraceEntry] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        if self.valid:
            return "valid"
        return "error" if self.category in ERROR_CATEGORIES else "invalid"

    def format(self, verbose: bool = False) -> str:
        lines = []
        if verbose:
            lines.append("Plan execution:")
            lines.extend("  " + entry.format().replace("\n", "\n  ") for entry in self.trace)
            lines.append("")
        if self.valid:
            lines.append("Plan valid")
            lines.append(f"Final value: {format_value(self.metric)}")
        else:
            lines.append("Plan invalid" if self.verdict == "invalid" else "Plan not validated")
            lines.append(f"{self.category}: {self.message}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        return {
            "verdict": self.verdict, "valid": self.valid, "category": self.category,
            "message": self.message, "time": _json_number(self.time),
            "condition": None if self.condition is None else str(self.condition),
            "source": self.source,
            "state": {str(f): _json_number(v) for f, v in self.state.items()},
            "metric": _json_number(self.metric),
            "interval": None if self.interval is None else [_json_number(t) for t in self.interval],
            "instant": _json_number(self.instant),
            "trace": [entry.to_dict() for entry in self.trace],
        }


def _json_number(v):
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else str(v)
