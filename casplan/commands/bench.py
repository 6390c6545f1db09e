"""Run casplan (and, side by side, other planners) on benchmark folders: one process
per run, wall time and peak memory as the OS measures them, a time limit per run,
every plan checked by casplan's validator in a separate step. Writes a CSV of every
run, a Markdown report (tables in the layout of the paper's Tables 1 and 2, and a
coverage table) and PNG plots into --out.

Every "no plan within the bound" of casplan is confirmed by a second run with
symmetry breaking off (--no-symmetry), unless --no-confirm; the report says
whether each was.

Exit status: 0, or 1 when casplan printed a plan that its validator rejected or
a "no plan" that the run without symmetry breaking contradicted."""
from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

from ..errors import CasplanError, warn
from . import cores

HELP = "run casplan and its peers on benchmark folders and report times, memory and coverage"


def configure(parser) -> None:
    parser.add_argument("folders", nargs="+", metavar="FOLDER",
                        help="benchmark folder (domain.pddl + pNN.pddl): a path, or a folder name "
                             "under ../shared/benchmarks")
    parser.add_argument("--mode", choices=("cumulative", "fixed"), default="cumulative",
                        help="cumulative: horizons 1, 2, ... until a plan (paper Table 2, the default); "
                             "fixed: one horizon, --steps K (paper Table 1)")
    parser.add_argument("--steps", type=int, metavar="K",
                        help="the horizon in fixed mode; the largest horizon in cumulative mode")
    parser.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                        help="wall seconds per run, for the planner and the validator (default 60)")
    available = cores()
    parser.add_argument("--jobs", type=int, default=available, metavar="N",
                        help=f"runs at a time (default: the cores this process may use, here {available})")
    parser.add_argument("--out", default="bench/out", metavar="DIR",
                        help="where runs.csv, report.md and the plots go (default bench/out)")
    parser.add_argument("--logs", metavar="DIR",
                        help="where every run's stdout, stderr and plan go (default DIR/logs)")
    parser.add_argument("--peer", action="append", default=[], metavar="NAME='COMMAND {domain} {problem}'",
                        help="another planner to run on the same instances, interleaved with casplan; "
                             "repeatable")
    parser.add_argument("--casplan-command", metavar="COMMAND",
                        help="how to invoke casplan (default: this python -m casplan); "
                             "'plan DOMAIN PROBLEM ...' is appended")
    parser.add_argument("--only", metavar="GLOB", help="only the problems whose name matches, e.g. 'p0[1-3]'")
    parser.add_argument("--tolerance", type=float, default=0.001,
                        help="the validator's tolerance, as VAL's -t (default 0.001)")
    parser.add_argument("--give-up", type=int, default=0, metavar="N",
                        help="after N timeouts of a planner in a folder, skip its later problems there "
                             "(default 0: never)")
    parser.add_argument("--budget", type=float, metavar="S",
                        help="wall seconds for the whole session; runs not started by then are skipped")
    parser.add_argument("--semantics", choices=("val", "exact"), default="val",
                        help="how casplan plans and how every plan (casplan's and the peers') is "
                             "judged: val (VAL's reading, the default) or exact (exact comparisons, "
                             "plans may end by waiting; a peer's interfering actions at one "
                             "instant, as ENHSP prints them, go one tolerance apart)")
    parser.add_argument("--optimise", "--optimize", action="store_true",
                        help="run casplan with --optimise (its own time limit a little under "
                             "--time-limit, so that it ends with its best plan) and report the "
                             "metric of its first and of its last plan")
    parser.add_argument("--no-confirm", action="store_true",
                        help="do not run casplan again with --no-symmetry where it found no plan")
    parser.add_argument("--brief", action="store_true",
                        help="report coverage and the cactus plot only, no table or plot per family "
                             "(for sweeps over many folders)")
    parser.add_argument("--results", metavar="FILE",
                        help="also put the report into FILE (e.g. bench/RESULTS.md) between markers "
                             "named after --out, leaving the rest of FILE as it is")


def run(args) -> int:
    from ..bench import report, suite
    from ..bench.session import (DEFAULT_CASPLAN, Session, Settings, casplan_planner, peer_planner,
                                 run_session)
    if args.time_limit <= 0 or args.jobs < 1 or (args.steps is not None and args.steps < 0):
        raise CasplanError("--time-limit must be positive, --jobs at least 1, --steps not negative")
    within = optimise_within(args.time_limit) if args.optimise else None
    # runs at a time share the cores: each casplan searches with its share
    threads = max(1, cores() // args.jobs)
    planners = [casplan_planner(args.casplan_command or DEFAULT_CASPLAN, args.mode, args.steps, within,
                                args.semantics, threads)]
    planners += [peer_planner(spec) for spec in args.peer]
    if len({p.name for p in planners}) != len(planners):
        raise CasplanError("two planners have the same name")
    instances = suite.instances(args.folders, args.only)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    settings = Settings(mode=args.mode, steps=args.steps, time_limit=args.time_limit, jobs=args.jobs,
                        tolerance=args.tolerance, logs=Path(args.logs) if args.logs else out / "logs",
                        give_up=args.give_up, budget=args.budget, optimise=args.optimise,
                        semantics=args.semantics, confirm=not args.no_confirm)
    # a `kill` (SIGTERM) would end this process at once and leave the run in
    # progress going on without its time limit: it stops the runs first, as Ctrl-C does
    signal.signal(signal.SIGTERM, _terminated)
    session = run_session(Session(settings, planners, instances))
    report.write_csv(session.runs, out / "runs.csv")
    plots = _draw(session, out, args.brief)
    (out / "report.md").write_text(report.render(session, plots, brief=args.brief))
    if args.results:
        results = Path(args.results)
        prefix = os.path.relpath(out, results.parent)
        report.splice(results, out.name, report.render(
            session, plots, level=2, brief=args.brief, link=lambda name: f"{prefix}/{name}"))
    print(f"wrote {out / 'runs.csv'}, {out / 'report.md'} and {len(plots)} plot(s)"
          + (f"; updated {args.results}" if args.results else ""), file=sys.stderr)
    contradicted = [r for r in session.runs if r.confirmed == "no"]
    for r in contradicted:
        print(f"casplan bench: DISAGREEMENT: casplan found no plan for {r.family}/{r.instance}, but "
              f"{r.confirm_reason}", file=sys.stderr)
    rejected = [r for r in session.runs if r.planner == "casplan" and r.verdict == "invalid"]
    return 1 if rejected or contradicted else 0


def optimise_within(limit: float) -> float:
    """casplan's own time limit when optimising under the session's ``limit``:
    room to print, validate and exit before the session would kill it."""
    return max(limit * 0.5, limit - max(2.0, limit * 0.1))


def _terminated(signum, frame) -> None:
    raise SystemExit(128 + signum)


def _draw(session, out: Path, brief: bool) -> list[tuple[str, str]]:
    from ..bench.plot import draw
    try:
        return draw(session, out, brief)
    except ImportError:
        warn("matplotlib is not installed: no plots drawn (pip install 'casplan[bench]')")
        return []
