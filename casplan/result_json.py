"""``casplan plan --json``: the planner's result as one JSON object, in the
versioned format that ``plan-result.schema.json`` beside this module documents
(a JSON Schema; a change that removes or retypes a field raises SCHEMA_VERSION).

Times come twice: as the decimal text of the printed plan (which is what casplan
validated and what a script should write back) and as the planner's exact
rational (``"1/3"``), which may have no finite decimal.
"""
from __future__ import annotations

import math

from fractions import Fraction
from pathlib import Path

from . import __version__
from .plan import decimal
from .semantics import semantics as semantics_named
from .validate import read_plan

SCHEMA_VERSION = 1
SCHEMA_FILE = Path(__file__).with_name("plan-result.schema.json")


def _steps(found, written) -> list[dict]:
    """The found plan's steps in time order, each beside the decimal times it was
    printed with: the k-th step of one name in ``written`` is the k-th of that name
    in ``found`` (rounding keeps the order of one action's steps)."""
    printed: dict[str, list] = {}
    for step in sorted(written.steps, key=lambda s: s.time):
        printed.setdefault(step.name, []).append(step)
    seen: dict[str, int] = {}
    out = []
    for step in sorted(found.steps, key=lambda s: (s.time, s.name)):
        text = printed[step.name][seen.get(step.name, 0)]
        seen[step.name] = seen.get(step.name, 0) + 1
        name, *arguments = step.name.split()
        out.append({"time": decimal(text.time), "time_exact": str(Fraction(step.time)),
                    "action": name, "arguments": arguments,
                    "duration": None if step.duration is None else decimal(text.duration),
                    "duration_exact": None if step.duration is None else str(Fraction(step.duration))})
    return out


def plan_result(result, task, text: str | None, files: dict[str, str], semantics: str,
                times: dict[str, float], improvements: list[dict] = (),
                profile: dict | None = None) -> dict:
    """The JSON object of ``result`` (a planner Result for ``task``), whose plan was
    printed as ``text``; ``files`` are the files read, by role; ``improvements``
    the better plans --optimise found on the way; ``profile`` where the time went
    (casplan/profile.py)."""
    plan = makespan = metric = None
    if text is not None:
        written = read_plan(text, task, semantics=semantics_named(semantics))
        plan = _steps(result.plan, written)
        makespan = {"decimal": decimal(written.makespan()),
                    "exact": str(Fraction(result.plan.makespan()))}
    if task.metric is not None:
        value = None if text is None or result.metric is None else float(result.metric)
        if value is not None and not math.isfinite(value):
            value = str(value)          # JSON has no inf or nan
        metric = {"direction": task.metric.direction, "expression": str(task.metric.expr),
                  "value": value}
    return {
        "format": {"name": "casplan-plan-result", "version": SCHEMA_VERSION},
        "casplan_version": __version__,
        "semantics": semantics,
        "files": files,
        "status": result.status, "message": result.message, "horizon": result.steps,
        "plan": plan, "text": text, "makespan": makespan, "metric": metric,
        "objective": result.objective or None, "optimality": result.optimality or None,
        "improvements": list(improvements),
        "flows": result.flows, "contributions": result.parts,
        "refinements": result.refinements, "left_out_statements": result.left_out,
        "progress": [{"steps": p.steps, "outcome": p.outcome, "ground": p.ground_time,
                      "solve": p.solve_time, **p.stats} for p in result.progress],
        "times": times,
        **({} if profile is None else {"profile": profile}),
    }
