"""A process that switches off, and another on, where a flow carries a fluent
across their common bound, with no happening there: the plan must be found (a
"no plan" here would be wrong) under each reading, with and without symmetry
breaking, and its printed text must validate in that reading."""
from pathlib import Path

import pytest

from casplan.planner import PlannerOptions, format_plan, plan
from casplan.semantics import semantics
from casplan.task import load_task
from casplan.validate import read_plan, validate

DATA = Path(__file__).parent / "data" / "switching"


@pytest.mark.parametrize("problem", ["up", "down"])
@pytest.mark.parametrize("reading", ["val", "exact"])
@pytest.mark.parametrize("symmetry", [True, False])
def test_a_flow_carries_the_fluent_across_the_bound(problem, reading, symmetry):
    task = load_task(DATA / "domain.pddl", DATA / f"{problem}-problem.pddl")
    result = plan(task, PlannerOptions(max_steps=6, time_limit=60, semantics=reading,
                                       symmetry=symmetry))
    assert result.status == "plan", result.message
    text = format_plan(result.plan)
    printed = read_plan(text, task, semantics=semantics(reading))
    assert validate(task, printed, 0.01, semantics(reading)).valid, text
