"""``--semantics val|exact``: each difference between VAL's reading and the exact
one on a small hand-made task (tests/data/exact/), judged by the validator and
planned for by the planner, and an ENHSP-style benchmark planned end to end."""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from casplan.bench.check import sequence
from casplan.bench.extract import Vocabulary, extract
from casplan.cli import main
from casplan.errors import CasplanError
from casplan.planner import PlannerOptions, plan
from casplan.semantics import EXACT, VAL
from casplan.task import load_task
from casplan.validate import read_plan, validate

from .corpus import BENCHMARKS

DATA = Path(__file__).parent / "data" / "exact"


def files(name: str) -> tuple[Path, Path]:
    return DATA / f"{name}-domain.pddl", DATA / f"{name}-problem.pddl"


def task_of(name: str):
    return load_task(*files(name))


def judge(name: str, text: str, semantics):
    task = task_of(name)
    return validate(task, read_plan(text, task, semantics=semantics), 0.001, semantics)


# ---------------------------------------------------------------- the validator

def test_a_strict_comparison_fails_at_equality_only_under_exact():
    assert judge("strict", "0: (drain)\n", VAL).valid          # 0 > 0 within VAL's slack
    report = judge("strict", "0: (drain)\n", EXACT)
    assert (report.category, report.source, report.time) == ("precondition", "(drain)", 0)
    assert str(report.condition) == "(> (level) 0)"
    assert judge("strict", "0: (fill)\n0.01: (drain)\n", EXACT).valid


def test_events_enabled_in_the_initial_state_fire_before_the_first_happening():
    exact = judge("alarm", "0: (open)\n", EXACT)
    assert exact.valid, exact.message
    order = [(e.time, e.what, e.names) for e in exact.trace if e.what in ("events", "happening")]
    assert order == [(0, "events", ("(ring)",)), (0, "happening", ("(open)",))]
    # crash's (> (gap) 0) holds at gap = 0 within VAL's slack: it fires at 0 too
    val = judge("alarm", "0: (open)\n", VAL)
    assert (val.category, str(val.condition)) == ("precondition", "(not (crashed))")


def test_events_enabled_just_at_a_happening_fire_before_it_under_exact():
    exact = judge("timer", "5: (answer)\n", EXACT)
    assert exact.valid, exact.message
    val = judge("timer", "5: (answer)\n", VAL)                   # ring fires after the answer
    assert (val.category, str(val.condition)) == ("precondition", "(rang)")
    for semantics in ("val", "exact"):                            # the planner leaves room
        found = plan(task_of("timer"), PlannerOptions(semantics=semantics, max_steps=3))
        assert found.status == "plan" and found.plan.steps[0].time > 5


def test_a_plan_may_end_by_waiting_under_exact_only():
    waited = judge("fill", "0: (open)\n5: @PlanEND\n", EXACT)
    assert waited.valid and waited.time == 5, waited.message        # full fires at 5, then the goal
    early = judge("fill", "0: (open)\n4.5: @PlanEND\n", EXACT)
    assert (early.category, early.time) == ("goal-not-satisfied", Fraction(9, 2))
    for semantics in (VAL, EXACT):                 # without an end, the plan ends at its last happening
        assert judge("fill", "0: (open)\n", semantics).category == "goal-not-satisfied"
    task = task_of("fill")
    with pytest.raises(CasplanError, match="does not allow") as refused:
        read_plan("0: (open)\n5: @PlanEND\n", task)
    assert refused.value.location == "plan:2:4"
    with pytest.raises(CasplanError, match="nothing may follow"):
        read_plan("5: @PlanEND\n6: (open)\n", task, semantics=EXACT)
    with pytest.raises(CasplanError, match="before its last happening"):
        validate(task, read_plan("6: (open)\n5: @PlanEND\n", task, semantics=EXACT), 0.001, EXACT)


def test_validate_command_takes_the_semantics(tmp_path, capsys):
    plan_file = tmp_path / "fill.plan"
    plan_file.write_text("0: (open)\n5: @PlanEND\n")
    args = [*map(str, files("fill")), str(plan_file)]
    assert main(["validate", *args, "--semantics", "exact"]) == 0
    assert main(["validate", *args]) == 2
    assert f"{plan_file}:2:4: error: the plan states its end (@PlanEND)" in capsys.readouterr().err


# ---------------------------------------------------------------- the planner

def test_the_planner_ends_a_plan_by_waiting_only_under_exact():
    task = task_of("fill")
    found = plan(task, PlannerOptions(semantics="exact", max_steps=4))
    assert found.status == "plan" and found.plan.end == 5
    assert validate(task, found.plan, 0.01, EXACT).valid
    refused = plan(task, PlannerOptions(max_steps=2))     # (explained at the last horizon)
    assert refused.status == "bound" and "only by waiting" in refused.message
    with pytest.raises(ValueError, match="semantics"):
        PlannerOptions(semantics="enhsp")


def test_the_planner_keeps_strict_comparisons_strict_and_fires_initial_events():
    assert plan(task_of("alarm"), PlannerOptions(max_steps=3)).status == "bound"   # crash at 0
    opened = plan(task_of("alarm"), PlannerOptions(semantics="exact", max_steps=3))
    assert opened.status == "plan" and [s.name for s in opened.plan.steps] == ["open"]
    drained = plan(task_of("strict"), PlannerOptions(semantics="exact", max_steps=3))
    assert [s.name for s in drained.plan.steps] == ["fill", "drain"]


def test_ot_car_is_planned_under_exact_and_its_printed_plan_validates(tmp_path, capsys):
    """ot-car p01: crash_1 of the car with itself, (> (- (d c) (d c)) 0), holds
    at time 0 within VAL's slack, so that no plan is valid under VAL's reading."""
    folder = BENCHMARKS / "ot-car"
    args = [str(folder / "domain.pddl"), str(folder / "p01.pddl")]
    out = tmp_path / "p01.plan"
    assert main(["plan", *args, "--semantics", "exact", "-o", str(out), "--time-limit", "60"]) == 0
    assert capsys.readouterr().out == out.read_text()
    assert main(["validate", *args, str(out), "--semantics", "exact"]) == 0
    assert main(["validate", *args, str(out)]) == 1


# ---------------------------------------------------------------- bench: ENHSP's plans

ENHSP_OUTPUT = """Found Plan:
0: (start_car car1)
0: (accelerate car1)
0: (accelerate car1)
0: -----waiting---- [1.0]
1.0: (decelerate car1)
1.0: -----waiting---- [8.0]
8.0: (idle car1)
8.0: -----waiting---- [9.5]

Plan-Length:9
"""


def test_enhsp_plans_keep_their_end_and_their_order_at_one_instant():
    folder = BENCHMARKS / "ot-car"
    vocabulary = Vocabulary.of_domain(folder / "domain.pddl")
    assert extract(ENHSP_OUTPUT, vocabulary).end is None          # val: the plan ends at 1.0
    found = extract(ENHSP_OUTPUT, vocabulary, ends=True)
    assert found.end == "9.5" and found.text().endswith("1.0: (decelerate car1)\n9.5: @PlanEND\n")
    task = load_task(folder / "domain.pddl", folder / "p01.pddl")
    spaced = sequence(task, read_plan(found.text(), task, semantics=EXACT), Fraction(1, 1000))
    # start_car gives what accelerate reads, and the two accelerates write one fluent
    assert [(s.time, s.name) for s in spaced.steps] == [
        (0, "start_car car1"), (Fraction(1, 1000), "accelerate car1"),
        (Fraction(2, 1000), "accelerate car1"), (1, "decelerate car1")]
    assert spaced.end == Fraction(19, 2)
