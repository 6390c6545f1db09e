"""Whole-process `casplan plan` of two checkouts in the same run, interleaved,
so that the machine's load falls on both alike.

    .venv/bin/python bench/compare_speed.py OLD_CHECKOUT NEW_CHECKOUT [FOLDER ...]

Each checkout needs its own venv (`.venv/bin/casplan`, as the README's first
command makes it): an editable install runs the checkout its venv was made for.
Prints, per folder of ../shared/benchmarks, the best of --repeat runs per
instance for each checkout, the totals and their ratio.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"


def wall_time(checkout: Path, domain: Path, problem: Path) -> float:
    started = time.perf_counter()
    done = subprocess.run([str(checkout / ".venv" / "bin" / "casplan"), "plan", str(domain), str(problem)],
                          capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        raise SystemExit(f"{checkout}: no plan for {problem}: {done.stderr.strip()[-300:]}")
    return time.perf_counter() - started


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("folders", nargs="*", default=["generator-linear"])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print("| folder | old (s) | total | new (s) | total | new/old |")
    print("|---|---|---|---|---|---|")
    for folder in args.folders:
        problems = sorted((BENCHMARKS / folder).glob("p*.pddl"), key=lambda p: (len(p.stem), p.stem))
        times: dict[Path, list[float]] = {args.old: [], args.new: []}
        for problem in problems:
            runs: dict[Path, list[float]] = {args.old: [], args.new: []}
            for _ in range(args.repeat):
                for checkout in (args.old, args.new):
                    runs[checkout].append(wall_time(checkout, BENCHMARKS / folder / "domain.pddl", problem))
            for checkout in runs:
                times[checkout].append(min(runs[checkout]))
        old, new = times[args.old], times[args.new]
        print(f"| {folder} | {' '.join(f'{t:.3f}' for t in old)} | {sum(old):.2f} | "
              f"{' '.join(f'{t:.3f}' for t in new)} | {sum(new):.2f} | {sum(new) / sum(old):.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
