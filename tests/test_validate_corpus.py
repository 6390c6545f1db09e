"""casplan's validator against VAL's verdicts on the shared corpus
(shared/validation/cases.tsv, 431 cases; see its README).

Every case where casplan's verdict (valid / invalid / unparsable-or-error)
differs from VAL's is listed below with the reason; the test fails when another
case disagrees or a listed one starts agreeing. Where VAL names the reason of
an invalid plan, casplan must name the same category and the same time; where
the plan is valid, the same final value.
"""
from __future__ import annotations

import csv
from pathlib import Path

import pytest

from casplan.errors import CasplanError
from casplan.task import load_task
from casplan.validate import read_plan, validate

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
CASES_FILE = SHARED / "validation" / "cases.tsv"
TOLERANCE = 0.001          # the corpus was made with Validate -t 0.001

# Disagreements by design. casplan rejects a plan line that VAL silently drops
# (with every line after it) or accepts: an unreadable plan is an error (exit 2),
# never validated. casplan's parser reads a name spelled with '_' for a declared
# one with '-' (with a warning) where VAL rejects the domain.
BY_DESIGN = {
    "car-linear/p01.bad-garbage-line": "a line of prose: VAL drops it and the rest of the plan",
    "car-linear/p01.bad-negative-time": "a step at time -1: VAL accepts negative times",
    "car-linear/p01.bad-extra-arg": "an extra argument: VAL drops it for a parameterless action",
    "generator-linear/p01.bad-garbage-line": "a line of prose: VAL drops it and the rest of the plan",
    "generator-linear/p01.bad-negative-time": "a step at time -1: VAL accepts negative times",
    "sleeping-beauty/p02.bad-garbage-line": "a line of prose: VAL drops it and the rest of the plan",
    "sleeping-beauty/p02.bad-negative-time": "a step at time -1: VAL accepts negative times",
    "sleeping-beauty/p02.bad-extra-arg": "an extra argument: VAL drops it for a parameterless action",
    "tanks-torricelli/p01.bad-garbage-line": "a line of prose: VAL drops it and the rest of the plan",
    "tanks-torricelli/p01.bad-negative-time": "a step at time -1: VAL accepts negative times",
    "tanks-torricelli/p01.bad-extra-arg": "an extra argument: VAL drops it in the untyped domain",
    "hvac-patty/p01.upstream": "the parser reads the undeclared air_flow as the declared "
                               "air-flow; VAL rejects the domain",
    "hvac-patty/p02.upstream": "as p01: air_flow read as air-flow",
    "hvac-patty/p03.upstream": "as p01: air_flow read as air-flow",
    "hvac-patty/p04.upstream": "as p01: air_flow read as air-flow",
}

# the other disagreements: each a limitation or a rounding accident of VAL
DISAGREEMENTS = {
    "descent-patty/p01.upstream": "VAL cannot integrate a rate divided by a changing fluent "
                                  "(syntax not handled); casplan integrates it numerically",
    "descent-patty/p02.upstream": "as p01: rate (/ (q) (M)) with M changing",
    "descent-patty/p03.upstream": "as p01: rate (/ (q) (M)) with M changing",
    "descent-patty/p04.upstream": "as p01: rate (/ (q) (M)) with M changing",
    "generator-torricelli/p02.smtplan.shift2+5.0": "the tank empties exactly as the refuel ends "
                                                  "(a double root); VAL's rounding puts two "
                                                  "roots just inside the action, casplan's none",
    "generator-torricelli/p07.smtplan.shift2+5.0": "as p02.smtplan.shift2+5.0",
}

# invalid plans where casplan names another reason, or another time, than VAL
CATEGORY_EXCEPTIONS: dict[str, str] = {}
TIME_EXCEPTIONS: dict[str, str] = {}


def _verdict_class(verdict: str) -> str:
    return verdict if verdict in ("valid", "invalid") else "error"


def _run(case: dict, tasks: dict) -> dict:
    key = (case["domain"], case["problem"])
    try:
        if key not in tasks:
            try:
                tasks[key] = load_task(SHARED / case["domain"], SHARED / case["problem"])
            except CasplanError as error:
                tasks[key] = error
        task = tasks[key]
        if isinstance(task, CasplanError):
            raise task
        report = validate(task, read_plan(SHARED / case["plan"], task), TOLERANCE)
        outcome = {"verdict": report.verdict, "category": report.category,
                   "time": report.time, "metric": report.metric}
    except CasplanError as error:
        outcome = {"verdict": "error", "category": "input", "time": None, "metric": None,
                   "message": str(error)}
    return outcome


@pytest.fixture(scope="module")
def results():
    if not CASES_FILE.exists():
        pytest.skip(f"no corpus at {CASES_FILE}")
    with CASES_FILE.open() as f:
        cases = list(csv.DictReader(f, delimiter="\t"))
    tasks: dict = {}
    return [(case, _run(case, tasks)) for case in cases]


def test_listed_cases_exist(results):
    ids = {case["id"] for case, _ in results}
    assert set(BY_DESIGN) <= ids and set(DISAGREEMENTS) <= ids
    assert not set(BY_DESIGN) & set(DISAGREEMENTS)


def test_verdicts_agree_with_val(results):
    disagree = {case["id"]: (case["verdict"], got["verdict"]) for case, got in results
                if _verdict_class(case["verdict"]) != got["verdict"]}
    unexpected = {k: v for k, v in disagree.items() if k not in BY_DESIGN and k not in DISAGREEMENTS}
    agreeing_now = sorted((set(BY_DESIGN) | set(DISAGREEMENTS)) - set(disagree))
    assert not unexpected, f"new disagreements with VAL (VAL, casplan): {unexpected}"
    assert not agreeing_now, f"listed disagreements that now agree: {agreeing_now}"
    # agreement on the cases whose input casplan reads as VAL does
    judged = [r for r in results if r[0]["id"] not in BY_DESIGN]
    agreeing = sum(_verdict_class(c["verdict"]) == g["verdict"] for c, g in judged)
    assert agreeing / len(judged) >= 0.98


def test_reasons_and_times_agree_with_val(results):
    wrong_reason, wrong_time = {}, {}
    for case, got in results:
        if case["verdict"] != "invalid" or got["verdict"] != "invalid" or not case["reason"]:
            continue
        if got["category"] != case["reason"] and case["id"] not in CATEGORY_EXCEPTIONS:
            wrong_reason[case["id"]] = (case["reason"], got["category"])
        if case["time"] and case["id"] not in TIME_EXCEPTIONS:
            expected = float(case["time"])
            if got["time"] is None or abs(float(got["time"]) - expected) > 1e-3 * max(1.0, abs(expected)):
                wrong_time[case["id"]] = (expected, got["time"])
    assert not wrong_reason, f"reason differs from VAL's (VAL, casplan): {wrong_reason}"
    assert not wrong_time, f"time differs from VAL's (VAL, casplan): {wrong_time}"


def test_final_values_agree_with_val(results):
    wrong = {}
    for case, got in results:
        if case["verdict"] == "valid" and got["verdict"] == "valid" and case["final_value"]:
            expected = float(case["final_value"])
            if abs(float(got["metric"]) - expected) > 1e-4 * max(1.0, abs(expected)):
                wrong[case["id"]] = (expected, got["metric"])
    assert not wrong, f"final value differs from VAL's (VAL, casplan): {wrong}"

