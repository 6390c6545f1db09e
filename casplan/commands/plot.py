"""Draw a timed plan: the numeric fluents over time (sampled densely along the
validator's simulation), the happenings as dotted lines, and below them a Gantt
chart of the actions, durative actions, the intervals in which each process runs
and the events fired. The file's extension (.png, .svg) gives the format; needs
matplotlib (pip install 'casplan[plot]'). Exit status 0 when the plan is valid,
1 when it is not (the picture shows it up to its first flaw), 2 unusable input."""
from __future__ import annotations

from . import check_output, positive_number

HELP = "draw a plan's fluents over time and its actions, processes and events"


def configure(parser) -> None:
    parser.add_argument("domain", help="PDDL+ domain file")
    parser.add_argument("problem", help="PDDL+ problem file")
    parser.add_argument("plan", help="plan file: lines 'TIME: (action args) [DURATION]'")
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="the picture to write (.png or .svg)")
    parser.add_argument("--fluents", nargs="+", metavar="NAME",
                        help="the fluents to draw: a function name (all its fluents) or one "
                             "fluent as 'fuel g' (default: every fluent that changes)")
    parser.add_argument("-t", "--tolerance", type=positive_number, default=0.01,
                        help="VAL's -t, as for validate (default 0.01)")


def run(args) -> int:
    from ..plot.figure import check_format
    from ..task import load_task
    from ..validate import read_plan_file
    check_output(args.output, (args.domain, args.problem, args.plan))
    check_format(args.output)
    task = load_task(args.domain, args.problem)
    report = draw(task, read_plan_file(args.plan, task), args.tolerance, args.output, args.fluents)
    print(report.format().splitlines()[0] + (f": {report.message}" if not report.valid else ""))
    return 0 if report.valid else 1


def draw(task, plan, tolerance: float, path: str, fluents: list[str] | None = None):
    """Draw ``plan`` to ``path``; the validator's Report on it."""
    from ..plot import figure, timeline
    from ..plot.timeline import select
    line = timeline(task, plan, tolerance)
    figure.draw(line, select(line, fluents), path, f"{task.domain_name} / {task.problem_name}")
    return line.report
