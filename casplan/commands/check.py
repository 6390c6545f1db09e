"""Read and ground a PDDL+ domain and problem and summarise the ground task:
objects, ground operators, fluents by class, the features a planner must
handle and the fluents that never have a value; then every construct the encoding refuses, each as an error at its
place (exit status 2 when there is any)."""
from __future__ import annotations

import json
import sys
import time

HELP = "read and ground DOMAIN and PROBLEM and summarise the task"


def configure(parser) -> None:
    parser.add_argument("domain", help="PDDL+ domain file")
    parser.add_argument("problem", help="PDDL+ problem file")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args) -> int:
    from ..task import load_task
    from ..record import as_dict
    from ..task.analysis import summarize
    started = time.perf_counter()
    task = load_task(args.domain, args.problem)
    summary = summarize(task)
    seconds = time.perf_counter() - started
    if args.json:
        data = {"domain": task.domain_name, "problem": task.problem_name, **as_dict(summary),
                "seconds": round(seconds, 4)}
        print(json.dumps(data, indent=2))
        return _refusals(task)
    s = summary
    lines = [
        f"domain {task.domain_name}, problem {task.problem_name}: grounded in {seconds:.3f} s",
        f"objects            {s.objects}",
        f"actions            {s.actions}",
        f"durative actions   {s.durative_actions}",
        f"processes          {s.processes}",
        f"events             {s.events}",
        f"constraints        {s.invariants}",
        f"timed literals     {s.timed_literals}",
        f"boolean fluents    {s.atoms}",
        "numeric fluents    " + ", ".join(f"{n} {k}" for k, n in s.fluents.items()),
        "conditions         " + ", ".join(f"{n} {k}" for k, n in s.conditions.items()),
        "rates              " + ", ".join(f"{n} {k}" for k, n in s.rates.items()),
        "functions          " + (", ".join(s.functions) or "none beyond + - *"),
        "features           " + (", ".join(s.features) or "none"),
        "never defined      " + (f"{len(s.undefined)} fluents: " + ", ".join(s.undefined[:6])
                                 + (", ..." if len(s.undefined) > 6 else "") if s.undefined else "none"),
    ]
    print("\n".join(lines))
    return _refusals(task)


def _refusals(task) -> int:
    """Print what the encoding refuses (stderr); the exit status."""
    from ..encode.refusals import refusals
    found = refusals(task)
    for error in found:
        print(error, file=sys.stderr)
    return 2 if found else 0
