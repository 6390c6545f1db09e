"""Whole-process wall time of `casplan plan` on the non-linear folders, next
to SMTPlan+'s figures.

    .venv/bin/python bench/nonlinear_speed.py [--repeat N] [--limit SECONDS] [FOLDER ...]

Each problem is planned in a fresh process, the best of --repeat runs kept
(bench/planner_speed.py's `run_one`: the plan is printed only after casplan's
validator accepted its text). FOLDER is a folder of ../shared/benchmarks or
../shared/scaled (`scaled/NAME`); `generator-events-ptime` is generator-events
with `(= (ptime tankN) 0)` added to every problem (SMTPlan+'s reading: the
originals never initialise ptime, which VAL and casplan's validator reject).
Prints one markdown row per folder: casplan's times, their total, SMTPlan+'s
times and total from ../shared/peers/RESULTS.md and ../shared/scaled/README.md.
"""
from __future__ import annotations

import argparse
import re
import sys
import tempfile
from pathlib import Path

from casplan.bench.session import compile_bytecode
from planner_speed import SHARED, run_one

# SMTPlan+ wall seconds per instance (peers/RESULTS.md, scaled/README.md); None: timeout
SMTPLAN = {
    "generator-nonlinear": [.03, .03, .04, .05, .10, .17, .35, .74],
    "car-linear": [.04] * 10,
    "generator-events-ptime": [.07, .42, 21.8, None, None, None, None, None],
    "scaled/generator-nonlinear": [4.46, 34.16, None, None, None, None],
    "scaled/car-linear": [.04] * 7,
}
DEFAULT = ["generator-nonlinear", "car-linear", "generator-events-ptime", "car-nonlinear",
           "car-linear-enhsp", "generator-nonlinear-enhsp", "generator-torricelli",
           "generator-nonlinear-rate", "descent", "solar-rover-nonlinear", "planetary-lander",
           "scaled/generator-nonlinear", "scaled/car-linear", "scaled/generator-nonlinear-enhsp"]


def folder_path(name: str, scratch: Path) -> Path:
    if name == "generator-events-ptime":
        return ptime_variant(scratch)
    return SHARED / name if name.startswith("scaled/") else SHARED / "benchmarks" / name


def ptime_variant(scratch: Path) -> Path:
    source = SHARED / "benchmarks" / "generator-events"
    out = scratch / "generator-events-ptime"
    out.mkdir(exist_ok=True)
    (out / "domain.pddl").write_text((source / "domain.pddl").read_text())
    for problem in source.glob("p*.pddl"):
        text = problem.read_text()
        tanks = re.findall(r"\(= \(fuelInTank (\w+)\)", text)
        init = "(:init " + " ".join(f"(= (ptime {t}) 0)" for t in tanks)
        (out / problem.name).write_text(text.replace("(:init", init, 1))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="*", default=DEFAULT)
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    compile_bytecode()
    print("| folder | casplan (s) | total | plans | SMTPlan+ (s) | total |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as scratch:
        for name in args.folders:
            path = folder_path(name, Path(scratch))
            problems = sorted(path.glob("p*.pddl"), key=lambda p: (len(p.stem), p.stem))
            cells, total, solved = [], 0.0, 0
            for problem in problems:
                runs = [run_one(path / "domain.pddl", problem, [], args.limit)
                        for _ in range(args.repeat)]
                elapsed, outcome = min(runs)
                total += elapsed
                solved += outcome == "plan"
                cells.append(f"{elapsed:.2f}" if outcome == "plan" else f"{outcome[:5]} ({elapsed:.0f})")
                print(f"{name}/{problem.stem}: {outcome} {elapsed:.3f} s", file=sys.stderr)
            peer = SMTPLAN.get(name)
            peer_cells = " ".join("TO" if t is None else f"{t:g}" for t in peer) if peer else "-"
            peer_total = (f"{sum(peer):.2f}" if peer and None not in peer else
                          ("-" if not peer else f"{sum(t for t in peer if t):.2f} + TO"))
            print(f"| {name} | {' '.join(cells)} | {total:.2f} | {solved}/{len(problems)} "
                  f"| {peer_cells} | {peer_total} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
