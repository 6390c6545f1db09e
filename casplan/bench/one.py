"""One run of a campaign, for experiment tools that schedule the runs themselves
(Downward Lab: bench/lab_experiment.py): the planner measured, its plan extracted
and validated exactly as in a ``casplan bench`` session; prints the run's row as
one JSON object (the fields of ``session.Run``).

    python -m casplan.bench.one DOMAIN PROBLEM --planner NAME --command 'CMD {domain} {problem}'
        [--casplan] [--time-limit S] [--tolerance T] [--mode M] [--steps K] [--logs DIR]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..record import as_dict
from .session import Planner, Settings, execute, vocabulary_of
from .suite import Instance


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m casplan.bench.one")
    parser.add_argument("domain", type=Path)
    parser.add_argument("problem", type=Path)
    parser.add_argument("--planner", required=True, help="the planner's name in the report")
    parser.add_argument("--command", required=True, help="shell command with {domain} and {problem}")
    parser.add_argument("--casplan", action="store_true",
                        help="the command is casplan's (its exit status says whether it found a plan)")
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--tolerance", type=float, default=0.001)
    parser.add_argument("--mode", choices=("cumulative", "fixed"), default="cumulative")
    parser.add_argument("--steps", type=int)
    parser.add_argument("--logs", type=Path, default=Path("."))
    args = parser.parse_args(argv)
    settings = Settings(args.mode, args.steps, args.time_limit, 1, args.tolerance, args.logs)
    instance = Instance(args.domain.parent.name, args.problem.stem, 0, args.domain, args.problem)
    confirm = f"{args.command} --no-symmetry" if args.casplan else ""
    run = execute(instance, Planner(args.planner, args.command, args.casplan, confirm), settings,
                  vocabulary_of(args.domain))
    print(json.dumps(as_dict(run)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
