#!/usr/bin/env python3
"""casplan and its peers over benchmark folders as a Downward Lab experiment
(``pip install 'casplan[lab]'``), for campaigns larger than one machine.

Every run is one ``python -m casplan.bench.one``: the planner measured, its plan
extracted (casplan's ``--json``, or a peer's text) and checked by casplan's
validator exactly as in a ``casplan bench`` session; Lab schedules the runs
(locally, or on a Slurm cluster), collects their properties and writes its
tables (``report.html``) and, with a peer, a scatter plot of the wall times.

    .venv/bin/python bench/lab_experiment.py --folders generator-linear car-linear --all
    .venv/bin/python bench/lab_experiment.py --folders car-linear \\
        --peer enhsp='java -jar ENHSP.jar -o {domain} -f {problem}' --all
    .venv/bin/python bench/lab_experiment.py --folders ... --slurm PARTITION --all

Steps (``--all`` runs them in order, or name some): build, start, parse, fetch,
report. The experiment goes to --path (default bench/lab/NAME), its evaluation
(``properties``, ``report.html``) to PATH-eval.
"""
from __future__ import annotations

import shlex
import sys
from pathlib import Path

from downward.reports.absolute import AbsoluteReport
from downward.reports.scatter import ScatterPlotReport
from lab.environments import LocalEnvironment, SlurmEnvironment
from lab.experiment import ARGPARSER, Experiment
from lab.parser import Parser
from lab.reports import Attribute, geometric_mean

from casplan.bench.session import DEFAULT_CASPLAN, casplan_planner, peer_planner
from casplan.bench.suite import instances

HERE = Path(__file__).resolve().parent
ATTRIBUTES = ["coverage", Attribute("wall", min_wins=True, function=geometric_mean),
              Attribute("memory", min_wins=True, function=geometric_mean),
              "plan_length", "makespan", "horizon", "status", "verdict", "reason"]


class Cluster(SlurmEnvironment):
    """A Slurm cluster whose nodes see this checkout and its virtual environment
    at the same paths (the runs call this python): --slurm PARTITION, with
    --qos, --memory-per-cpu and --time-per-task as the cluster wants them."""
    MAX_TASKS = 1000
    DEFAULT_EXPORT = ["PATH", "PYTHONPATH", "JAVA_HOME"]

    @classmethod
    def is_present(cls) -> bool:
        return True


def arguments():
    ARGPARSER.add_argument("--folders", nargs="+", required=True, metavar="FOLDER",
                           help="benchmark folders: paths, or names under ../shared/benchmarks")
    ARGPARSER.add_argument("--only", metavar="GLOB", help="only the problems matching, e.g. 'p0[1-3]'")
    ARGPARSER.add_argument("--peer", action="append", default=[],
                           metavar="NAME='COMMAND {domain} {problem}'",
                           help="another planner, as for casplan bench; repeatable")
    ARGPARSER.add_argument("--mode", choices=("cumulative", "fixed"), default="cumulative")
    ARGPARSER.add_argument("--steps", type=int, metavar="K")
    ARGPARSER.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                           help="wall seconds per run, planner and validator alike (default 60)")
    ARGPARSER.add_argument("--tolerance", type=float, default=0.001)
    ARGPARSER.add_argument("--jobs", type=int, default=None, metavar="N",
                           help="runs at a time on this machine (default: the number of cores)")
    ARGPARSER.add_argument("--path", type=Path, help="the experiment directory")
    ARGPARSER.add_argument("--slurm", metavar="PARTITION", help="run on this Slurm partition")
    ARGPARSER.add_argument("--qos", help="Slurm quality of service")
    ARGPARSER.add_argument("--memory-per-cpu", default="4G", help="Slurm memory per task (default 4G)")
    ARGPARSER.add_argument("--time-per-task", default="0", help="Slurm time limit of a task")
    return ARGPARSER.parse_args()


def read_run(content: str, props) -> None:
    """The run's row (one JSON object on stdout) as Lab properties."""
    import json
    row = json.loads(content)
    props.update({key: value for key, value in row.items()
                  if key not in ("family", "instance", "planner") and value is not None})
    props["coverage"] = int(row["verdict"] == "valid")
    props["error"] = row["status"]


def main() -> None:
    args = arguments()
    environment = (Cluster(partition=args.slurm, qos=args.qos, memory_per_cpu=args.memory_per_cpu,
                           time_limit_per_task=args.time_per_task) if args.slurm
                   else LocalEnvironment(processes=args.jobs))
    name = "-".join(Path(f).name for f in args.folders)
    experiment = Experiment(path=str(args.path or HERE / "lab" / name), environment=environment)
    planners = [casplan_planner(DEFAULT_CASPLAN, args.mode, args.steps)]
    planners += [peer_planner(spec) for spec in args.peer]
    for instance in instances(args.folders, args.only):
        for planner in planners:
            run = experiment.add_run()
            command = [sys.executable, "-m", "casplan.bench.one", str(instance.domain.resolve()),
                       str(instance.problem.resolve()), "--planner", planner.name,
                       "--command", planner.command, "--time-limit", str(args.time_limit),
                       "--tolerance", str(args.tolerance), "--mode", args.mode, "--logs", "logs"]
            command += ["--casplan"] if planner.is_casplan else []
            command += ["--steps", str(args.steps)] if args.steps else []
            # Lab fills in {resources} in every argument: the planner's {domain} stays
            # for casplan.bench.one; the run limits itself, Lab's limit is a backstop
            run.add_command("run", [part.replace("{", "{{").replace("}", "}}") for part in command],
                            wall_time_limit=2 * args.time_limit + 60)
            run.set_property("algorithm", planner.name)
            run.set_property("domain", instance.family)
            run.set_property("problem", instance.name)
            run.set_property("id", [planner.name, instance.family, instance.name])
            run.set_property("command", shlex.join(command))
    parser = Parser()
    parser.add_function(read_run, file="run.log")
    experiment.add_parser(parser)
    experiment.add_step("build", experiment.build)
    experiment.add_step("start", experiment.start_runs)
    experiment.add_step("parse", experiment.parse)
    experiment.add_fetcher(name="fetch")
    experiment.add_report(AbsoluteReport(attributes=ATTRIBUTES, format="html"), outfile="report.html")
    for peer in planners[1:]:
        experiment.add_report(
            ScatterPlotReport(attributes=["wall"], filter_algorithm=["casplan", peer.name],
                              format="png"),
            outfile=f"wall-casplan-{peer.name}.png")
    experiment.run_steps()


if __name__ == "__main__":
    main()
