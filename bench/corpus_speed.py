"""Time to read, ground and validate the whole benchmark corpus, in one process.

    .venv/bin/python bench/corpus_speed.py

Three measurements, over ../shared as the tests see it (tests/corpus.py):
parsing every (domain, problem) pair, grounding every pair (reading included),
and validating every plan of ../shared/validation/cases.tsv (its task grounded
once, not counted). The tests check what these do (tests/test_reader_parser.py,
test_ground.py, test_validate_corpus.py); how long they take is measured here,
since a timed test fails on a loaded machine. Prints a markdown table.
"""
from __future__ import annotations

import csv
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from casplan.errors import CasplanError  # noqa: E402
from casplan.pddl.parser import parse_domain, parse_problem  # noqa: E402
from casplan.task import load_task  # noqa: E402
from casplan.validate import read_plan, validate  # noqa: E402
from tests.corpus import SHARED, VALIDATION, problem_pairs  # noqa: E402


def timed(function, *args) -> float:
    started = time.perf_counter()
    try:
        function(*args)
    except CasplanError:            # the pairs listed as broken in tests/corpus.py
        pass
    return time.perf_counter() - started


def main() -> None:
    pairs = list(problem_pairs())
    parsing = [timed(lambda d, p: parse_problem(str(p), parse_domain(str(d))), d, p) for d, p in pairs]
    grounding = [timed(load_task, d, p) for d, p in pairs]
    with open(VALIDATION / "cases.tsv", encoding="utf-8") as file:
        cases = list(csv.DictReader(file, delimiter="\t"))
    tasks: dict = {}
    checking = []
    for case in cases:
        key = case["domain"], case["problem"]
        if key not in tasks:
            try:
                tasks[key] = load_task(SHARED / case["domain"], SHARED / case["problem"])
            except CasplanError:
                tasks[key] = None
        if tasks[key] is not None:
            task = tasks[key]
            checking.append(timed(lambda: validate(task, read_plan(SHARED / case["plan"], task), 0.001)))
    print("| what | items | total s | median s | max s |")
    print("|---|---:|---:|---:|---:|")
    for name, seconds in (("parse a pair", parsing), ("read and ground a pair", grounding),
                          ("validate a plan of cases.tsv", checking)):
        print(f"| {name} | {len(seconds)} | {sum(seconds):.1f} | {statistics.median(seconds):.4f} "
              f"| {max(seconds):.3f} |")


if __name__ == "__main__":
    main()
