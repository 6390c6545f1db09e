"""Find a plan for a PDDL+ domain and problem with the CASP encoding (clingo +
clingo-lpx), validated by casplan's validator before it is printed.

Horizons grow one step at a time (cumulative mode, --max-steps), or one horizon
of K steps is solved (fixed mode, --steps K: plans of up to K steps). Progress per horizon goes to
stderr. Exit status: 0 plan found, 1 no plan within the bound or the time
limit, 2 bad or unsupported input."""
from __future__ import annotations

import os
import sys
import time

from ..errors import CasplanError
from ..expr import format_number
from . import check_output, cores, positive_int, positive_number

HELP = "find a validated plan for DOMAIN and PROBLEM"
# seconds of one search before the next ones use --threads: a second thread
# made quick searches slower (bench/results/threads/)
PARALLEL_AFTER = 1.0


def configure(parser) -> None:
    parser.add_argument("domain", help="PDDL+ domain file")
    parser.add_argument("problem", help="PDDL+ problem file")
    parser.add_argument("planfile", nargs="?", metavar="PLANFILE",
                        help="write the plan to this file, as -o does (the IPC's way of calling "
                             "a planner)")
    parser.add_argument("-o", "--output", metavar="PLAN", help="also write the plan to this file")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="no progress or metric lines on stderr (errors and warnings still go there)")
    parser.add_argument("--plot", metavar="FILE",
                        help="also draw the plan to FILE (.png or .svg; needs casplan[plot])")
    bound = parser.add_mutually_exclusive_group()
    bound.add_argument("--steps", type=positive_int, metavar="K",
                       help="fixed mode: one horizon of K steps (plans of up to K steps)")
    bound.add_argument("--max-steps", type=positive_int, default=40, metavar="K",
                       help="cumulative mode: try 1, 1+S, ... steps up to K (default 40)")
    parser.add_argument("--step", type=positive_int, default=1, metavar="S",
                        help="horizon increment in cumulative mode (default 1)")
    parser.add_argument("--time-limit", type=positive_number, metavar="SECONDS",
                        help="give up after this long (reading, grounding, encoding, solving "
                             "and validating included)")
    parser.add_argument("--memory-limit", type=positive_number, metavar="MB",
                        help="give up once the process has used this much memory (default: "
                             "no limit)")
    parser.add_argument("--encoding", choices=("basic", "heur", "estim"), default=None,
                        help="encoding variant (default: the fastest measured, see bench/HISTORY.md)")
    parser.add_argument("--solver", choices=("lpx", "ezcsp"), default="lpx",
                        help="lpx: clingo with the clingo-lpx theory propagating during search "
                             "(default); ezcsp: the paper's generate-and-test (answer sets first, "
                             "then each constraint system)")
    parser.add_argument("--tolerance", type=positive_number, default=0.01, metavar="T",
                        help="VAL's -t: the plan is validated with it and interfering happenings "
                             "are at least T apart (default 0.01)")
    parser.add_argument("--semantics", choices=("val", "exact"), default="val",
                        help="val: VAL's reading (comparisons within 1e-4, the plan ends at its "
                             "last happening; default); exact: comparisons exact, the plan may "
                             "end by waiting (its last line 'T: @PlanEND'), as ENHSP and Patty "
                             "read their models")
    parser.add_argument("--no-symmetry", action="store_true",
                        help="do not order interchangeable objects")
    parser.add_argument("--optimise", "--optimize", action="store_true",
                        help="after the first plan, search for plans with a better metric (by at "
                             "least the tolerance; total-time where the problem has no metric) "
                             "until none is left within the bound or the time limit; each one "
                             "found is reported on stderr and written to -o at once")
    parser.add_argument("--threads", type=positive_int, default=cores(), metavar="N",
                        help="clingo's solver threads, each with its own search configuration, "
                             f"from the search after one that took {PARALLEL_AFTER:g} s or more "
                             "(quick searches stay on one, and so do tasks with non-linear change, "
                             "whose checks run in Python one thread at a time); the first plan any "
                             "of them finds is "
                             "validated, so a run may print another valid plan than the last "
                             "one (default: the cores this process may use, here "
                             f"{cores()}; 1 for the same plan every run)")
    parser.add_argument("--stats", action="store_true", help="sizes and times of every stage on stderr")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args) -> int:
    # imported here, not at the top: ``casplan --help`` imports every command's module
    from .. import limits
    from ..planner import plan
    from ..task import load_task
    limits.start(args.time_limit, args.memory_limit)
    _check_outputs(args)
    started = time.perf_counter()
    task = load_task(args.domain, args.problem)
    loaded = time.perf_counter() - started
    left = limits.remaining()
    if left == 0:
        raise limits.LimitReached("time limit reached")
    improvements: list[dict] = []
    result = plan(task, _options(args, left), _progress(args),
                  _improved(args, started, improvements) if args.optimise else None)
    text = result.text
    if text is not None and result.metric is not None and not args.quiet:
        print(f"casplan: metric {format_number(result.metric)} ({result.objective})"
              + (f": {result.optimality}" if result.optimality else ""), file=sys.stderr)
    times = {"parse+ground": loaded, **result.times, "total": time.perf_counter() - started}
    spent = None
    if args.stats or args.json:     # only they show where the time went
        from ..profile import profile
        spent = profile(result, times, result.threads)
    if args.stats:
        print("casplan: times " + ", ".join(f"{k} {v:.4f} s" for k, v in times.items()),
              file=sys.stderr)
        for line in _flow_report(result) + spent.table():
            print("casplan: " + line, file=sys.stderr)
    failure = _write(args.output, text) if args.output and text is not None \
        and not args.optimise else None
    _print_result(args, task, result, times, improvements, spent)
    if failure:
        raise failure
    if args.plot and text is not None:
        _draw(args, task, text)
    return 0 if text is not None else 1


def _check_outputs(args) -> None:
    """The plan file (PLANFILE or -o) and the plot's file, checked before planning."""
    if args.planfile is not None:
        if args.output is not None:
            raise CasplanError("the plan file is given twice (PLANFILE and -o): give one")
        args.output = args.planfile
    for path in (args.output, args.plot):
        if path:
            check_output(path, (args.domain, args.problem))
    if args.plot:
        from ..plot.figure import check_format
        check_format(args.plot)


def _options(args, left: float | None):
    """The planner's options from the command line, with the time ``left``."""
    from ..planner import DEFAULT_VARIANT, PlannerOptions
    return PlannerOptions(variant=args.encoding or DEFAULT_VARIANT, solver=args.solver,
                          steps=args.steps, max_steps=args.max_steps, step=args.step,
                          time_limit=left, tolerance=args.tolerance,
                          symmetry=not args.no_symmetry, statistics=args.stats or args.json,
                          optimise=args.optimise, threads=args.threads,
                          parallel_after=PARALLEL_AFTER,
                          semantics=args.semantics)


def _progress(args):
    """The planner's progress callback: a line per solve call on stderr."""
    def progress(p) -> None:
        if args.quiet:
            return
        print(f"casplan: {p.steps} steps: ground {p.ground_time:.3f} s, solve "
              f"{p.solve_time:.3f} s: {p.outcome}", file=sys.stderr)
        if args.stats:
            print("casplan:   " + ", ".join(f"{k} {v}" for k, v in p.stats.items()), file=sys.stderr)
    return progress


def _improved(args, started: float, improvements: list[dict]):
    """Anytime output of --optimise: each better plan on stderr, and in the -o
    file at once; ``improvements`` collects them for --json."""
    def improved(found) -> None:
        happenings = sum(1 if s.duration is None else 2 for s in found.plan.steps)
        elapsed = time.perf_counter() - started
        improvements.append({"time": elapsed, "metric": float(found.metric), "happenings": happenings})
        if not args.quiet:
            print(f"casplan: plan with metric {format_number(found.metric)} ({found.objective}), "
                  f"{happenings} happenings, after {elapsed:.2f} s", file=sys.stderr)
        if args.output:
            failure = _write(args.output, found.text)
            if failure:
                raise failure
    return improved


def _print_result(args, task, result, times: dict, improvements: list[dict], spent) -> None:
    """The plan on stdout (or the result as JSON, with the profile ``spent``), or
    why there is none on stderr."""
    text = result.text
    if args.json:
        import json
        from ..result_json import plan_result
        print(json.dumps(plan_result(result, task, text,
                                     {"domain": args.domain, "problem": args.problem},
                                     semantics=args.semantics, times=times,
                                     improvements=improvements, profile=spent.json()), indent=2))
    elif text is not None:
        sys.stdout.write(text)
        if result.message and not args.quiet:
            print(f"casplan: note: {result.message}", file=sys.stderr)
    else:
        print(f"casplan: {result.message}", file=sys.stderr)
    if args.output and text is None:
        print(f"casplan: no plan, so nothing was written to {args.output}"
              + (" (it keeps what it held before)" if os.path.exists(args.output) else ""),
              file=sys.stderr)


def _draw(args, task, text: str) -> None:
    """The plan as printed, drawn to the --plot file."""
    from ..semantics import semantics
    from ..validate import read_plan
    from .plot import draw
    draw(task, read_plan(text, task, semantics=semantics(args.semantics)), args.tolerance,
         args.plot)


def _write(path: str, text: str):
    """Write the plan to ``path`` before stdout (whose reader may be gone); a
    failure (the disk full, the directory gone since the check) is returned, to
    be raised once the plan is on stdout, so that the plan is not lost. A
    regular file (or a new one) is written through a file beside it that then
    replaces it whole, so that it never holds half a plan, even when the process
    is killed; anything else (a device, a pipe) is written as it is."""
    import stat
    import tempfile
    target = os.path.realpath(path)     # a symbolic link stays one
    try:
        try:
            mode = os.stat(target).st_mode
        except FileNotFoundError:
            umask = os.umask(0)
            os.umask(umask)
            mode = stat.S_IFREG | (0o666 & ~umask)
        if not stat.S_ISREG(mode):
            with open(target, "w", encoding="utf-8") as file:
                file.write(text)
            return None
        handle, temporary = tempfile.mkstemp(prefix=".casplan-", suffix=".plan",
                                             dir=os.path.dirname(target))
        try:
            with os.fdopen(handle, "w", encoding="utf-8") as file:
                file.write(text)
            os.chmod(temporary, stat.S_IMODE(mode))   # as the file it replaces, or a new one
            os.replace(temporary, target)
        except BaseException:
            os.unlink(temporary)
            raise
    except OSError as error:
        return CasplanError(f"cannot write the plan: {error.strerror or error}", path)
    return None


def _first(items: list[str], shown: int = 10) -> str:
    """The first ``shown`` of ``items`` and how many more: a task with
    thousands of objects still gets a line that can be read."""
    more = f"; and {len(items) - shown} more" if len(items) > shown else ""
    return "; ".join(items[:shown]) + more


def _flow_report(result) -> list[str]:
    """What the encoding left out, which contributions are exact and which
    approximate, what refined the encoding, and what the non-linear theory learned."""
    lines = [f"encoding: {result.left_out} statements of base.lp left out, as no fact of "
             "this task can make them apply"]
    lines += [f"contributions: {kind} ({len(items)}): {_first(items)}"
              for kind, items in result.parts.items()]
    r = result.refinements
    lines.append(f"refinements: {r.get('checkpoint', 0)} expansions at checkpoints, "
                 f"{r.get('discretise', 0)} finer discretisations, "
                 f"{r.get('forbid', 0)} candidates forbidden")
    theory = {k: v for k, v in (result.progress[-1].stats if result.progress else {}).items()
              if k.startswith("z3")}
    if theory:
        lines.append(f"non-linear theory: {theory.get('z3 checks', 0)} checks, "
                     f"{theory.get('z3 nogoods', 0)} nogoods learned "
                     f"({theory.get('z3 temporary nogoods', 0)} of them unproven or for the "
                     f"current discretisation, kept for one search only), "
                     f"{theory.get('z3 calls', 0)} Z3 calls ({theory.get('z3 unknown', 0)} "
                     f"undecided), {theory.get('z3 numeric failures', 0)} systems the numerical "
                     f"method could not solve (skipped unproven), "
                     f"{theory.get('z3 refuted by bounds', 0)} systems refuted by bounds, {theory.get('z3 time', 0):.3f} s")
    if result.plan is not None:
        lines.append(f"plan flows: {result.flows}")
    return lines
