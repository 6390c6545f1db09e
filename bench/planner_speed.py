"""Whole-process wall time of `casplan plan` per instance, as a user sees it.

    .venv/bin/python bench/planner_speed.py [--encoding V] [--solver S] [--limit SECONDS]
                                            [--repeat N] FOLDER ...

FOLDER is a folder of ../shared/benchmarks or ../shared/scaled (e.g.
generator-linear, scaled/generator-linear). Each problem is planned in a fresh
process (start-up, parsing, grounding, solving, validation and printing all
count); the best of --repeat runs is kept, since the machine is shared and
noisy. Prints one markdown table row per folder: the times, the total, and how
many plans were found and accepted by casplan's validator.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

from casplan.bench.session import compile_bytecode

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
CASPLAN = ROOT / ".venv" / "bin" / "casplan"      # the command a user runs


def run_one(domain: Path, problem: Path, extra: list[str], limit: float) -> tuple[float, str]:
    started = time.perf_counter()
    try:
        done = subprocess.run([str(CASPLAN), "plan", str(domain), str(problem),
                               "--time-limit", str(limit), *extra],
                              capture_output=True, text=True, timeout=limit + 30, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return limit, "TO"
    elapsed = time.perf_counter() - started
    if done.returncode == 0:
        return elapsed, "plan"
    if "time limit" in done.stderr:
        return elapsed, "TO"
    if "no plan with at most" in done.stderr:
        return elapsed, "none"
    return elapsed, "error: " + (done.stderr.strip().splitlines() or ["?"])[-1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--encoding", choices=("basic", "heur", "estim"))
    parser.add_argument("--solver", choices=("lpx", "ezcsp"))
    parser.add_argument("--limit", type=float, default=60.0)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--max-steps", type=int)
    args = parser.parse_args()
    compile_bytecode()
    extra = []
    for flag in ("encoding", "solver", "max_steps"):
        value = getattr(args, flag)
        if value is not None:
            extra += [f"--{flag.replace('_', '-')}", str(value)]
    for folder in args.folders:
        path = SHARED / folder if folder.startswith("scaled/") else SHARED / "benchmarks" / folder
        cells, total, solved = [], 0.0, 0
        problems = sorted(path.glob("p*.pddl"), key=lambda p: (len(p.stem), p.stem))
        for problem in problems:
            runs = [run_one(path / "domain.pddl", problem, extra, args.limit) for _ in range(args.repeat)]
            elapsed, outcome = min(runs)
            total += elapsed
            solved += outcome == "plan"
            cells.append(f"{elapsed:.2f}" if outcome == "plan" else f"{outcome} ({elapsed:.1f})")
            print(f"{folder}/{problem.stem}: {outcome} {elapsed:.3f} s", file=sys.stderr)
        label = " ".join(f"{k}={v}" for k, v in zip(extra[::2], extra[1::2])) or "default"
        print(f"| {folder} | {label} | {' '.join(cells)} | {total:.2f} | {solved}/{len(problems)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
