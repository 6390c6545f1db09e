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


def files(name: str, problem: str = "") -> tuple[Path, Path]:
    return DATA / f"{name}-domain.pddl", DATA / f"{name}{problem}-problem.pddl"


def task_of(name: str, problem: str = ""):
    return load_task(*files(name, problem))


def judge(name: str, text: str, semantics, problem: str = ""):
    task = task_of(name, problem)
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


def test_val_refuses_every_plan_with_a_happening_if_an_event_is_enabled_at_0():
    """VAL (Validate -t 0.001) on these files: "Event preconditions are not
    permitted to be satisfied in the initial state!" for each one-step plan;
    the empty plan is judged by the goal in the initial state alone."""
    for text in ("0: (open)\n", "2.5: (open)\n"):
        val = judge("alarm", text, VAL)
        assert (val.category, val.source, val.time) == ("execution-failed", "(ring)", 0)
        assert "enabled in the initial state" in val.message
    # crash's (> (gap) 0) holds at gap = 0 only within VAL's slack: refused too
    quiet = judge("alarm", "0: (open)\n", VAL, "-quiet")
    assert (quiet.category, quiet.source) == ("execution-failed", "(crash)")
    assert judge("alarm", "0: (open)\n", EXACT, "-quiet").category == "precondition"
    assert judge("alarm", "0: (widen)\n", VAL, "-opened").category == "execution-failed"
    empty = judge("alarm", "", VAL, "-opened")
    assert empty.valid and [e.what for e in empty.trace] == ["initial state"]
    assert judge("alarm", "", VAL).category == "goal-not-satisfied"
    assert judge("alarm", "", EXACT, "-opened").valid         # ring fires, opened stays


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
    opened = plan(task_of("alarm"), PlannerOptions(semantics="exact", max_steps=3))
    assert opened.status == "plan" and [s.name for s in opened.plan.steps] == ["open"]
    drained = plan(task_of("strict"), PlannerOptions(semantics="exact", max_steps=3))
    assert [s.name for s in drained.plan.steps] == ["fill", "drain"]


def test_under_exact_a_process_starts_where_its_condition_starts_to_hold():
    """follow starts where grow's flow reaches x = 2, refill right after open
    (its strict level < 10 sits on the bound at that instant): a plan each,
    where the encoding used to allow neither and answered "no plan". Both
    need the process's open interval; a goal that holds only strictly past
    where grow stops stays without a plan."""
    for problem in ("", "-refill"):
        task = task_of("follow", problem)
        found = plan(task, PlannerOptions(semantics="exact", max_steps=4))
        assert found.status == "plan", (problem, found.message)
        assert validate(task, found.plan, 0.01, EXACT).valid
    never = plan(task_of("follow", "-never"), PlannerOptions(semantics="exact", max_steps=5))
    assert (never.status, never.message) == ("bound", "no plan with at most 5 steps")


def test_under_val_an_event_enabled_at_0_leaves_the_empty_plan_or_none(tmp_path, capsys):
    refused = plan(task_of("alarm"), PlannerOptions(max_steps=3))
    assert (refused.status, refused.plan, refused.progress) == ("bound", None, [])
    assert "(ring) is enabled in the initial state" in refused.message
    empty = plan(task_of("alarm", "-opened"), PlannerOptions(max_steps=3, optimise=True))
    assert (empty.status, empty.plan.steps, empty.text, empty.metric) == ("plan", (), "", 0)
    out = tmp_path / "empty.plan"
    assert main(["plan", *map(str, files("alarm", "-opened")), "-o", str(out)]) == 0
    assert out.read_text() == "" and "the empty plan" in capsys.readouterr().err
    assert main(["plan", *map(str, files("alarm", "-quiet"))]) == 1
    assert "(crash) is enabled in the initial state" in capsys.readouterr().err


def test_under_exact_events_changing_instances_of_a_watched_function_fire_together():
    """Both releases fire at time 0 and change queue a and queue b, which drain
    compares; VAL would then consider one instance only, the exact reading
    has no such rule, so the encoding must not keep them apart."""
    found = plan(task_of("buffers"), PlannerOptions(semantics="exact", max_steps=3))
    assert found.status == "plan", found.message
    assert plan(task_of("buffers"), PlannerOptions(max_steps=3)).status == "bound"


def test_vals_trigger_rule_is_vals_only():
    """utc p02, three signals switched at once (tests/test_val_agreement.py):
    VAL starts the green of one intersection only; the exact reading all."""
    folder = BENCHMARKS / "utc"
    task = load_task(folder / "domain.pddl", folder / "p02.pddl")
    text = "".join(f"5: (switchtrafficsignal {i})\n" for i in ("ter1", "ter2", "ter3"))
    assert validate(task, read_plan(text, task), 0.001, VAL).category == "val-trigger"
    exact = validate(task, read_plan(text, task, semantics=EXACT), 0.001, EXACT)
    assert exact.category == "goal-not-satisfied", exact.message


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
