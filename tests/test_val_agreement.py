"""Where casplan's validator read a model differently from VAL (issue 12, item
4): plans casplan printed that VAL rejects, checked here with VAL's verdicts
(Validate -t 0.001, VAL built from its public source)."""
from __future__ import annotations

from pathlib import Path

from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.validate import read_plan, validate

BENCHMARKS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"
COFFEE = BENCHMARKS / "coffee"
UTC = BENCHMARKS / "utc"


def check(folder: Path, problem: str, text: str, tolerance: float = 0.001):
    task = load_task(folder / "domain.pddl", folder / f"{problem}.pddl")
    return validate(task, read_plan(text, task), tolerance)


def test_a_linear_invariant_off_at_the_start_of_its_interval():
    """The water is at 80.000125 as makecoffee starts and cools below 80 at
    once; VAL tests a linear invariant at the ends of its interval within a
    tenth of its tolerance (1e-4 at -t 0.001), and rejects the plan; at -t
    0.01 it accepts it."""
    text = ("0.000000000: (heatwater water1)\n"
            "100.166416667: (makecoffee coffee1 water1) [1.000000000]\n")
    report = check(COFFEE, "p01", text)
    assert not report.valid and report.category == "invariant"
    assert abs(report.instant - 100.166416667) < 1e-9
    assert check(COFFEE, "p01", text, 0.01).valid


def test_coffee_is_planned_with_room():
    task = load_task(COFFEE / "domain.pddl", COFFEE / "p01.pddl")
    result = plan(task, PlannerOptions(time_limit=60))
    assert result.status == "plan" and result.message == ""
    printed = read_plan(result.text, task)
    assert validate(task, printed, 0.001).valid
    assert validate(task, printed, 0.001, strict=True).valid


def test_signals_switched_at_once_start_the_green_of_one_only():
    """Switching three signals at one happening changes three tokens; VAL
    then starts the processes of one intersection only (and fails the plan
    at 11.250025, where the green time of another is still 0)."""
    text = "".join(f"{t}: (switchtrafficsignal {i})\n" for t, i in [
        ("5.000000", "ter1"), ("5.000000", "ter2"), ("5.000000", "ter3"),
        ("11.250025", "ter1"), ("11.250025", "ter2"), ("26.250030", "ter1"),
        ("26.250030", "ter2"), ("26.250030", "ter3"), ("47.500110", "ter2")])
    report = check(UTC, "p02", text)
    assert not report.valid and report.category == "val-trigger"
    assert report.time == 5 and report.source == "(keepgreen r2 ter1)"


def test_one_signal_switched_starts_its_green():
    """One switch alone changes one token: VAL starts its green (the plan
    then fails on the goal, as in VAL)."""
    report = check(UTC, "p02", "5.000000: (switchtrafficsignal ter1)\n")
    assert not report.valid and report.category == "goal-not-satisfied"


def test_a_process_that_would_switch_without_end():
    """At 5 the queue of r5 empties while r1 still feeds it: its outflows stop
    and their condition holds again at once. VAL switches them on and off
    without end (it runs out of memory), so the plan is not valid."""
    text = "".join(f"{t}: (switchtrafficsignal {i})\n" for t, i in [
        ("23.739890", "ter2"), ("24.989890", "ter3"), ("24.999890", "ter1"),
        ("31.239915", "ter1"), ("46.239920", "ter2")])
    report = check(UTC, "p02", text)
    assert not report.valid and report.category == "execution-failed"
    assert report.time == 5
