"""The validation step: casplan's validator on one plan file, in a process of its own.

Run as ``python -m casplan.bench.check DOMAIN PROBLEM PLAN TOLERANCE [SEMANTICS
[sequenced]]``; prints one JSON object. A process of its own, so that a validator
that hangs on a hard trajectory or crashes costs one verdict and not the session,
and so that its time is never charged to the planner.

``sequenced`` is for plans of planners that, like ENHSP, apply the actions
printed at one instant one after the other: where such an action interferes
with one before it at that instant (VAL's mutex rule), it and the ones after it
go one tolerance later, which is how a PDDL+ plan orders them.
"""
from __future__ import annotations

import json
import sys
from fractions import Fraction
from pathlib import Path

from ..errors import CasplanError
from ..plan import Plan, PlanStep


def verdict(domain: str, problem: str, plan_file: str, tolerance: float,
            semantics: str = "val", sequenced: bool = False) -> dict:
    """The validator's report on the plan, as plain data (the one call of its API here):
    verdict valid, invalid, or error (the validator could not decide)."""
    from ..semantics import semantics as semantics_named
    from ..task import load_task
    from ..validate import read_plan, validate
    task = load_task(domain, problem)
    reading = semantics_named(semantics)
    try:
        plan = read_plan(Path(plan_file).read_text(), task, semantics=reading)
        if sequenced:
            plan = sequence(task, plan, Fraction(str(tolerance)))
        report = validate(task, plan, tolerance, reading)
    except CasplanError as error:
        return {"verdict": "invalid", "category": "unreadable", "message": str(error), "metric": None}
    metric = None if report.metric is None else float(report.metric)
    return {"verdict": report.verdict, "category": report.category, "message": report.message,
            "metric": metric}


def sequence(task, plan: Plan, spacing: Fraction) -> Plan:
    """``plan`` with the instantaneous actions at one instant split into
    happenings ``spacing`` apart wherever one interferes with an earlier one."""
    from ..validate.mutex import Member, find_conflict
    steps, shift, group, at = [], Fraction(0), [], None
    for step in sorted(plan.steps, key=lambda s: s.time):      # stable: the printed order
        op = task.operator(step.name)
        if step.time != at:
            at, shift, group = step.time, Fraction(0), []
        if step.duration is None:
            member = Member(step.name, op.precondition, op.effect)
            if find_conflict(group + [member]) is not None:
                shift, group = shift + spacing, []
            group.append(member)
        steps.append(PlanStep(step.time + shift, step.name, step.duration, step.line))
    return Plan(tuple(steps), plan.end)


def main(argv: list[str]) -> int:
    domain, problem, plan_file, tolerance, *semantics = argv
    try:
        print(json.dumps(verdict(domain, problem, plan_file, float(tolerance), *semantics[:1],
                                 sequenced="sequenced" in semantics[1:])))
    except CasplanError as error:      # the task itself cannot be read: no verdict
        print(error, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
