"""Validate a timed plan against a PDDL+ domain and problem with the semantics of
VAL, the community's reference validator (or, with --semantics exact, the exact
reading of ENHSP and Patty): prints "Plan valid" and the final value (the
metric, or the number of steps), or "Plan invalid" with the first violation.
Exit status 0 valid, 1 invalid, 2 unusable input."""
from __future__ import annotations

import json
import sys

from . import positive_number

HELP = "check a timed plan against DOMAIN and PROBLEM as VAL does"


def configure(parser) -> None:
    parser.add_argument("domain", help="PDDL+ domain file")
    parser.add_argument("problem", help="PDDL+ problem file")
    parser.add_argument("plan", help="plan file: lines 'TIME: (action args) [DURATION]'")
    parser.add_argument("-t", "--tolerance", type=positive_number, default=0.01,
                        help="VAL's -t: snaps closer than a tenth of it are one happening "
                             "(default 0.01)")
    parser.add_argument("--semantics", choices=("val", "exact"), default="val",
                        help="val: VAL's reading (comparisons within 1e-4, the plan ends at its "
                             "last happening; default); exact: comparisons exact, the plan may "
                             "end by waiting until its last line 'T: @PlanEND'")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="print the trace of happenings with the fluent values")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args) -> int:
    from ..errors import CasplanError
    from ..pddl.reader import shown_path
    from ..semantics import semantics
    from ..task import load_task
    from ..validate import read_plan_file, validate
    reading = semantics(args.semantics)
    try:
        task = load_task(args.domain, args.problem)
        plan = read_plan_file(args.plan, task, reading)  # a path, whatever it holds: plan(1).txt
    except CasplanError as error:
        if not args.json:
            raise
        print(json.dumps({"verdict": "error", "valid": False, "category": "input",
                          "message": error.message, "location": error.location}, indent=2))
        return 2
    report = validate(task, plan, args.tolerance, reading)
    if args.json:
        data = report.to_dict()
        if not args.verbose:
            del data["trace"]
        print(json.dumps(data, indent=2))
    else:
        print(report.format(verbose=args.verbose))
        if report.verdict == "error":       # status 2: the input is unusable, said on stderr
            print(f"{shown_path(args.problem)}: error: {report.message}", file=sys.stderr)
    return {"valid": 0, "invalid": 1}.get(report.verdict, 2)
