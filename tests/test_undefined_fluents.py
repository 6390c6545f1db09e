"""Fluents that never have a value (casplan/task/analysis.py): the warning when
a task is loaded, `casplan check`'s line, and the planner's "no plan" saying
why where the reason is certain."""
import json
import os

import pytest

from casplan.expr import TRUE, And, Atom, Compare, Fluent, Not, Num, Or
from casplan.task.analysis import never_true
from casplan.validate import validate
from casplan.plan import Plan
from tests.corpus import BENCHMARKS
from tests.helpers import casplan, task_of

pytestmark = pytest.mark.shared

HASP = BENCHMARKS / "hasp"
NEVER = "never has a value"


def warnings_of(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines()
            if "warning:" in line and (NEVER in line or "never have a value" in line)]


def test_hasp_p01_warns_about_each_fluent_and_says_why_there_is_no_plan():
    result = casplan("plan", HASP / "domain.pddl", HASP / "p01.pddl", "--semantics", "exact",
                     "--max-steps", "2")
    assert result.returncode == 1, result.stderr          # no plan: not bad input
    warned = warnings_of(result.stderr)
    assert len(warned) == 4
    assert (f"{HASP / 'domain.pddl'}:152:5: warning: (bound_north static_obs2) never has a value "
            "(the problem does not initialise it, and no effect assigns it), but the precondition "
            "of process (increase_cost_static_obstacle static_obs2) reads it (and 1 more read): "
            "(< (relative_position_north) (+ (bound_north static_obs2) 50))") in warned
    last = result.stderr.strip().splitlines()[-1]
    assert last == ("casplan: no plan with at most 2 steps; no plan exists at all: the constraint "
                    "static_obstacles static_obs2 can never hold (every plan must meet it from "
                    "time 0), for it reads (bound_east static_obs2), (bound_north static_obs2), "
                    "(bound_south static_obs2), (bound_west static_obs2), which never have a value")


def test_the_reason_hasp_p01_gives_holds_in_the_validator():
    report = validate(task_of(HASP), Plan(()))
    assert not report.valid and report.category == "undefined-value" and report.time == 0


def test_a_problem_that_defines_every_fluent_it_reads_gets_no_such_warning():
    result = casplan("check", HASP / "domain.pddl", HASP / "p02.pddl", "--json")
    assert result.returncode == 0
    assert warnings_of(result.stderr) == [] and json.loads(result.stdout)["undefined"] == []
    torricelli = BENCHMARKS / "generator-torricelli"   # assigned at the start of the refuelling
    result = casplan("check", torricelli / "domain.pddl", torricelli / "p01.pddl")
    assert warnings_of(result.stderr) == [] and "never defined      none" in result.stdout


def test_generator_events_names_the_fluent_but_claims_no_reason_it_cannot_prove():
    folder = BENCHMARKS / "generator-events"
    result = casplan("plan", folder / "domain.pddl", folder / "p01.pddl", "--semantics", "exact",
                     "--max-steps", "3")
    assert result.returncode == 1
    assert warnings_of(result.stderr) == [
        f"{folder / 'domain.pddl'}:21:1: warning: (ptime tank1) never has a value (the problem "
        "does not initialise it, and no effect assigns it), but the rate of process (refuelling "
        "gen tank1) reads it (and 2 more reads): d(fuelintank tank1)/dt += (- (* 0.001 (ptime "
        "tank1) (ptime tank1)))"]
    assert result.stderr.strip().splitlines()[-1] == "casplan: no plan with at most 3 steps"


def test_many_undefined_fluents_take_a_few_lines():
    folder = BENCHMARKS / "generator-events"
    result = casplan("check", folder / "domain.pddl", folder / "p08.pddl")
    warned = warnings_of(result.stderr)
    assert len(warned) == 6 and warned[-1] == (
        f"{folder / 'p08.pddl'}: warning: 3 more fluents never have a value and are read (9 reads "
        "in all): (ptime tank6), (ptime tank7), (ptime tank8)")
    assert "never defined      8 fluents: (ptime tank1), " in result.stdout


def test_a_fluent_whose_only_assignments_cannot_happen_never_has_a_value():
    folder = BENCHMARKS / "automatic-transmission-at1"
    # under this hash seed, taking its long rates apart as affine ones took
    # minutes (casplan/task/dynamics.py, _linear tests the degree first)
    result = casplan("check", folder / "domain.pddl", folder / "p02.pddl", "--json",
                     env={**os.environ, "PYTHONHASHSEED": "1"})
    assert result.returncode == 0
    assert json.loads(result.stdout)["undefined"] == [
        "(lb_factork)", "(lb_speedratio)", "(lb_torqueratio)", "(ub_factork)", "(ub_speedratio)",
        "(ub_torqueratio)"]
    assert any("(lb_speedratio) never has a value (the problem does not initialise it, and no "
               "effect that assigns it can take place), but the precondition of event "
               "(update_converterdatainterval cdp1 cdp2 gear1) reads it" in line
               for line in warnings_of(result.stderr))


def test_a_goal_atom_that_only_actions_reading_undefined_fluents_add(tmp_path):
    folder = BENCHMARKS / "drive"
    text = (folder / "p01.pddl").read_text()
    assert "(= (distance start end) 100)" in text
    problem = tmp_path / "p01.pddl"
    problem.write_text(text.replace("(= (distance start end) 100)", ""))
    result = casplan("plan", folder / "domain.pddl", problem, "--max-steps", "3")
    assert result.returncode == 1
    assert result.stderr.strip().splitlines()[-1] == (
        "casplan: no plan with at most 3 steps; no plan exists at all: the goal needs (at car end), "
        "and every happening that could make it true ((drive car start end), (drive car end end)) "
        "reads (distance end end), (distance start end), which never have a value")


X, Y = Fluent("x"), Fluent("y")
READS_X = Compare("<", X, Num(1))
READS_Y = Compare("<", Y, Num(1))


@pytest.mark.parametrize("cond, expected", [
    (READS_X, True), (READS_Y, False), (Not(READS_X), True), (TRUE, False),
    (And((READS_Y, READS_X)), True), (Or((READS_Y, READS_X)), False), (Or((READS_X, READS_X)), True),
    (Not(And((READS_X, Atom("p")))), False), (Not(And((READS_X, READS_X))), True),
    (Not(Or((Atom("p"), READS_X))), True), (Not(Not(READS_X)), True),
])
def test_a_condition_that_reads_an_undefined_fluent_is_never_true(cond, expected):
    assert never_true(cond, {X}) is expected
