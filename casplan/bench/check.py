"""The validation step: casplan's validator on one plan file, in a process of its own.

Run as ``python -m casplan.bench.check DOMAIN PROBLEM PLAN TOLERANCE``; prints one
JSON object. A process of its own, so that a validator that hangs on a hard
trajectory or crashes costs one verdict and not the session, and so that its
time is never charged to the planner.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from ..errors import CasplanError


def verdict(domain: str, problem: str, plan_file: str, tolerance: float) -> dict:
    """The validator's report on the plan, as plain data (the one call of its API here):
    verdict valid, invalid, or error (the validator could not decide)."""
    from ..task import load_task
    from ..validate import read_plan, validate
    task = load_task(domain, problem)
    try:
        plan = read_plan(Path(plan_file).read_text(), task)
    except CasplanError as error:
        return {"verdict": "invalid", "category": "unreadable", "message": str(error), "metric": None}
    report = validate(task, plan, tolerance)
    metric = None if report.metric is None else float(report.metric)
    return {"verdict": report.verdict, "category": report.category, "message": report.message,
            "metric": metric}


def main(argv: list[str]) -> int:
    domain, problem, plan_file, tolerance = argv
    try:
        print(json.dumps(verdict(domain, problem, plan_file, float(tolerance))))
    except CasplanError as error:      # the task itself cannot be read: no verdict
        print(error, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
