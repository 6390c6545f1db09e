"""casplan as a unified-planning engine: UP's own PDDL reader on models written in
the order it reads (actions, processes, events), planning through
OneshotPlanner(name="casplan"), and every plan checked with casplan's validator
on the original files."""
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

up = pytest.importorskip("unified_planning", reason="unified-planning is not installed "
                         "(pip install 'casplan[up]')")

import casplan.up  # noqa: E402
from casplan.task import load_task  # noqa: E402
from casplan.validate import read_plan, validate  # noqa: E402
from tests.corpus import BENCHMARKS  # noqa: E402
from unified_planning.engines import (PlanGenerationResultStatus,  # noqa: E402
                                      ValidationResultStatus)
from unified_planning.io import PDDLReader, PDDLWriter  # noqa: E402
from unified_planning.plans import TimeTriggeredPlan  # noqa: E402
from unified_planning.shortcuts import OneshotPlanner, PlanValidator  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TANK = ROOT / "tests" / "data" / "tank"
GENERATOR = ROOT / "examples" / "generator"
MODELS = [pytest.param(TANK / "domain.pddl", TANK / "problem.pddl", id="tank"),
          pytest.param(GENERATOR / "domain.pddl", GENERATOR / "problem.pddl", id="generator")] + [
    pytest.param(BENCHMARKS / folder / "domain.pddl", BENCHMARKS / folder / "p01.pddl",
                 id=f"{folder}/p01", marks=pytest.mark.shared)
    for folder in ("generator-linear", "generator-nonlinear", "generator-linear-dino")]


def solve(domain, problem_file):
    problem = PDDLReader().parse_problem(str(domain), str(problem_file))
    with OneshotPlanner(name="casplan") as planner:
        return problem, planner.solve(problem, timeout=120)


@pytest.mark.parametrize("domain,problem_file", MODELS)
def test_plans_through_up_are_valid_on_the_original_files(domain, problem_file):
    problem, result = solve(domain, problem_file)
    assert result.status == PlanGenerationResultStatus.SOLVED_SATISFICING, result.log_messages
    assert isinstance(result.plan, TimeTriggeredPlan)
    assert all(isinstance(start, Fraction) for start, _, _ in result.plan.timed_actions)
    task = load_task(domain, problem_file)
    text = PDDLWriter(problem).get_plan(result.plan)
    assert validate(task, read_plan(text, task)).valid, text
    with PlanValidator(name="casplan") as validator:
        assert validator.validate(problem, result.plan).status == ValidationResultStatus.VALID


def test_validator_engine_rejects_a_broken_plan():
    problem, result = solve(TANK / "domain.pddl", TANK / "problem.pddl")
    early = TimeTriggeredPlan([(start, action, duration) for start, action, duration
                               in result.plan.timed_actions if action.action.name != "stir"])
    with PlanValidator(name="casplan") as validator:
        checked = validator.validate(problem, early)
    assert checked.status == ValidationResultStatus.INVALID
    assert "goal-not-satisfied" in checked.log_messages[0].message


def test_no_plan_within_the_bound_is_not_a_proof():
    problem = PDDLReader().parse_problem(str(TANK / "domain.pddl"), str(TANK / "problem.pddl"))
    with OneshotPlanner(name="casplan", params={"max_steps": 2}) as planner:
        result = planner.solve(problem)
    assert result.status == PlanGenerationResultStatus.UNSOLVABLE_INCOMPLETELY
    assert "no plan with at most 2 steps" in result.log_messages[0].message


def test_what_the_kinds_cannot_say_is_unsupported_with_the_reason(tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text((TANK / "domain.pddl").read_text().replace(
        ":precondition (not (open))", ":precondition (and (not (open)) " + " ".join(
            f"(or (>= (level) {k}) (<= (level) -{k}))" for k in range(1, 8)) + ")"))
    problem, result = solve(domain, TANK / "problem.pddl")
    assert result.status == PlanGenerationResultStatus.UNSUPPORTED_PROBLEM
    message = result.log_messages[0].message
    assert message.startswith("unified-planning's PDDL domain.pddl:") and "too many disjuncts" in message


def test_supported_kind_is_what_casplan_handles():
    from unified_planning.model import ProblemKind
    engine = casplan.up.CasplanEngine
    problem = PDDLReader().parse_problem(str(TANK / "domain.pddl"), str(TANK / "problem.pddl"))
    assert engine.supports(problem.kind)
    assert problem.kind.has_processes() and problem.kind.has_events()
    conditional = ProblemKind(version=3)
    conditional.set_problem_class("ACTION_BASED")
    conditional.set_effects_kind("CONDITIONAL_EFFECTS")
    assert not engine.supports(conditional)


def test_registered_in_a_new_environment():
    from unified_planning.environment import Environment
    environment = Environment()
    assert "casplan" not in environment.factory.engines
    casplan.up.register(environment)
    assert "casplan" in environment.factory.engines


def test_ten_line_script_prints_a_plan_casplan_validate_accepts(tmp_path):
    domain, problem_file = TANK / "domain.pddl", TANK / "problem.pddl"
    done = subprocess.run([sys.executable, ROOT / "examples" / "up_plan.py", domain, problem_file],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    plan = tmp_path / "tank.plan"
    plan.write_text(done.stdout)
    checked = subprocess.run([sys.executable, "-m", "casplan", "validate", domain, problem_file,
                              plan], capture_output=True, text=True, timeout=120)
    assert checked.returncode == 0 and checked.stdout.startswith("Plan valid"), done.stdout
    assert len((ROOT / "examples" / "up_plan.py").read_text().splitlines()) <= 11
