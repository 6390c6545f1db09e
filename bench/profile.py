"""Where casplan's time goes, per benchmark folder: one markdown table row each.

    .venv/bin/python bench/profile.py [--limit SECONDS] [--problems N] [--only GLOB]
        [--threads N] [--output FILE.md] [--exact FOLDER]... [--logs DIR] FOLDER ...

Each problem is planned in its own process (`casplan plan --json`, the time
limit given to casplan, its wall time and peak memory as the OS measures
them), one at a time, with one solver thread unless told (with several, the
theory's checks run beside the search and have no share of their own). The
row adds up the folder's runs from the profile in their JSON
(casplan/profile.py, casplan/bench/profiling.py): the share of the wall time
of each part, the dominant one, and the counts behind them. The shares say
which stage to work on for that folder (issue 15); they are not comparable
across machines.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from casplan.bench.profiling import HEADER, row, run, write_table
from casplan.bench.session import compile_bytecode
from casplan.bench.suite import instances


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--limit", type=float, default=60.0, help="casplan's --time-limit per problem")
    parser.add_argument("--problems", type=int, help="only the first N problems of each folder")
    parser.add_argument("--only", help="only the problems whose name matches this glob")
    parser.add_argument("--threads", type=int, default=1, help="casplan's --threads (default 1)")
    parser.add_argument("--output", type=Path, help="also write the table, with notes, to this file")
    parser.add_argument("--exact", action="append", default=[], metavar="FOLDER",
                        help="plan (and validate) this folder under --semantics exact (repeatable)")
    parser.add_argument("--logs", type=Path, help="keep each run's JSON and stderr in this folder")
    args = parser.parse_args()
    compile_bytecode()
    rows = []
    print(HEADER, flush=True)
    with tempfile.TemporaryDirectory() as scratch:
        logs = args.logs or Path(scratch)
        logs.mkdir(parents=True, exist_ok=True)
        for path in args.folders:
            folder, runs = Path(path).name, []
            for instance in instances([path], args.only)[:args.problems]:
                semantics = "exact" if folder in args.exact else "val"
                runs.append(run(instance.family, instance.domain, instance.problem, args.limit,
                                logs, args.threads, f"--semantics {semantics}"))
                print(f"{folder}/{instance.name}: {runs[-1].status} {runs[-1].wall:.1f} s",
                      file=sys.stderr, flush=True)
            rows.append(row(folder, runs))
            print(rows[-1], flush=True)
    if args.output:
        write_table(args.output, "Where the time goes",
                    f"`bench/profile.py {' '.join(sys.argv[1:])}`", rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
