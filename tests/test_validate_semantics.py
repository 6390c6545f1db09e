"""The validator's semantic rules, one hand-written domain each
(tests/data/validator/), plus the pieces they rest on."""
from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path

import pytest

from casplan.cli import main
from casplan.task import load_task
from casplan.expr import Fluent, Op, num
from casplan.validate import read_plan, validate
from casplan.validate.flow import Flow
from casplan.validate.poly import FloatPoly, real_roots

DATA = Path(__file__).parent / "data" / "validator"


def task_of(name: str, problem: str | None = None):
    return load_task(DATA / f"{name}-domain.pddl", DATA / f"{problem or name + '-problem'}.pddl")


def run(name: str, plan: str, tolerance: float = 0.001, problem: str | None = None):
    task = task_of(name, problem)
    return validate(task, read_plan(plan, task), tolerance)


def trace_times(report, what: str) -> list:
    return [(entry.time, entry.names) for entry in report.trace if entry.what == what]


# ---------------------------------------------------------------- processes and events

def test_process_starts_when_its_threshold_is_crossed():
    report = run("threshold", "0: (open-valve)\n10: (inspect)\n")
    assert report.valid, report.message
    # level = 2t passes 10 at t = 5; the overflow runs from then on, basin = 5 at 10
    assert trace_times(report, "process start")[-1] == (5.0, ("(overflow)",))


def test_process_that_has_not_run_long_enough():
    report = run("threshold", "0: (open-valve)\n6: (inspect)\n")
    assert (report.category, report.time) == ("precondition", 6)
    assert str(report.condition) == "(>= (basin) 4.9)"
    assert report.state[Fluent("basin")] == pytest.approx(1.0)


def test_event_in_mid_interval_on_a_polynomial_trajectory():
    report = run("threshold", "0: (open-valve)\n10: (inspect)\n")
    (time, names), = trace_times(report, "events")
    assert names == ("(alarm)",) and time == pytest.approx(3.5, abs=1e-12)


def test_event_in_mid_interval_on_an_integrated_trajectory():
    report = run("growth", "0: (plant)\n2: (pick)\n")
    assert report.valid
    (time, _), = trace_times(report, "events")
    assert time == pytest.approx(math.log(7), abs=1e-9)
    assert run("growth", "0: (plant)\n1.9: (pick)\n").category == "precondition"


def test_event_that_would_fire_twice_at_one_instant():
    report = run("pingpong", "0: (serve)\n1: (finish)\n")
    assert (report.verdict, report.category, report.time) == ("invalid", "event-twice", 0)
    assert report.source == "(hit-ping)"


def test_event_that_does_not_falsify_its_precondition():
    report = run("pingpong", "0: (jam)\n1: (finish)\n")
    assert (report.category, report.source) == ("event-twice", "(note)")


# ---------------------------------------------------------------- happenings

def test_commuting_increases_at_one_happening_are_fine():
    report = run("counter", "0: (bump)\n0: (bump-also)\n1: (finish)\n")
    assert report.valid and report.state[Fluent("c")] == 3


def test_mutex_when_one_reads_what_another_writes():
    report = run("counter", "0: (bump)\n0: (read-and-bump)\n1: (finish)\n")
    assert (report.category, report.time) == ("mutex", 0)
    assert "(c)" in report.message


def test_mutex_when_one_assigns_what_another_increases():
    assert run("counter", "0: (bump)\n0: (reset)\n").category == "mutex"


def test_snaps_within_a_tenth_of_the_tolerance_form_one_happening():
    close = "0: (bump)\n0.00005: (read-and-bump)\n1: (finish)\n"
    assert run("counter", close, tolerance=0.001).category == "mutex"
    apart = "0: (bump)\n0.0002: (read-and-bump)\n0.0004: (bump)\n1: (finish)\n"
    assert run("counter", apart, tolerance=0.001).valid


def test_invariant_violated_only_between_two_happenings():
    report = run("ball", "0: (throw)\n0: (watch) [10]\n")
    assert (report.category, report.source) == ("invariant", "(watch)")
    assert report.time == 10                      # detected at the end of the interval, as VAL
    assert report.interval == (0, 10)
    assert report.instant == pytest.approx(4 - math.sqrt(6), abs=1e-9)
    assert str(report.condition) == "(<= (h) 5)"
    assert report.state[Fluent("h")] == pytest.approx(5.0)


def test_duration_constraint():
    report = run("ball", "0: (throw)\n0: (watch) [9]\n")
    assert (report.category, report.source) == ("duration", "start of (watch)")


def test_timed_initial_literal():
    report = run("shop", "6: (sell)\n5.5: (restock) [3]\n")
    assert report.valid, report.message
    assert report.metric == 3                     # no metric: 2 plan steps + 1 timed literal
    too_early = run("shop", "4: (sell)\n5.5: (restock) [3]\n")
    assert (too_early.category, too_early.time) == ("precondition", 4)


def test_plan_ends_at_its_last_happening():
    # bloom would happen at ln 7, but the plan is over at its last step, time 0
    report = run("growth", "0: (plant)\n", problem="growth-bloom-problem")
    assert (report.category, report.time) == ("goal-not-satisfied", 0)
    # a durative action's end is a happening of the plan: stock is 3 at 8.5
    ends_late = run("shop", "6: (sell)\n5.5: (restock) [3]\n")
    assert ends_late.valid and ends_late.time == Fraction(17, 2)


def test_undefined_fluent_is_an_error():
    report = run("counter", "0: (bump)\n", problem="counter-undefined-problem")
    assert (report.verdict, report.category) == ("error", "undefined-value")


# ---------------------------------------------------------------- building blocks

def test_real_roots_of_polynomials():
    assert real_roots(FloatPoly.of(-2.0, 0.0, 0.5), 0.0, 10.0) == [2.0]
    cubic = FloatPoly.of(-6.0, 11.0, -6.0, 1.0)        # (t-1)(t-2)(t-3)
    assert real_roots(cubic, 0.0, 10.0) == pytest.approx([1.0, 2.0, 3.0])
    assert real_roots(FloatPoly.of(1.0, 0.0, 1.0), -5.0, 5.0) == []


def test_flow_is_exact_for_triangular_systems_and_accurate_otherwise():
    x, v, a = Fluent("x"), Fluent("v"), Fluent("a")
    car = Flow({x: 0.0, v: 1.0, a: 2.0}, {x: v, v: a}, 10.0)
    assert car.polys is not None and car.at(3.0)[x] == pytest.approx(3.0 + 9.0)
    decay = Flow({x: 1.0}, {x: Op("*", (num(-1), x))}, 10.0)
    assert decay.polys is None and decay.at(10.0)[x] == pytest.approx(math.exp(-10), abs=1e-10)


def test_cli_exit_status_and_json(capsys, tmp_path):
    args = [str(DATA / "counter-domain.pddl"), str(DATA / "counter-problem.pddl")]
    good, bad, broken = (tmp_path / "good.plan", tmp_path / "bad.plan", tmp_path / "broken.plan")
    good.write_text("0: (bump)\n0: (bump-also)\n1: (finish)\n")
    bad.write_text("0: (bump)\n0: (reset)\n")
    broken.write_text("0 (bump)\n")
    assert main(["validate", *args, str(good)]) == 0
    assert "Plan valid\nFinal value: 3" in capsys.readouterr().out
    assert main(["validate", *args, str(bad), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["category"] == "mutex"
    assert main(["validate", *args, str(broken)]) == 2
    assert "broken.plan:1:2: error" in capsys.readouterr().err
    assert main(["validate", *args, str(good), "-v"]) == 0
    assert "happening: (bump), (bump-also)" in capsys.readouterr().out
