"""plan --threads: clingo's parallel search with the theories kept per solver thread."""
from __future__ import annotations

import pytest

from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.validate import read_plan, validate

from .corpus import BENCHMARKS

pytestmark = pytest.mark.shared


@pytest.mark.parametrize("folder, problem", [
    ("generator-linear", "p03"),        # linear: clingo-lpx alone
    ("car-linear", "p02"),              # polynomial flows: the non-linear theory's values
    ("generator-nonlinear", "p02"),
    ("descent", "p01"),                 # discretised flows, refined
])
def test_two_threads_find_plans_that_validate_as_printed(folder, problem):
    path = BENCHMARKS / folder
    task = load_task(str(path / "domain.pddl"), str(path / f"{problem}.pddl"))
    one = plan(task, PlannerOptions(threads=1))
    two = plan(task, PlannerOptions(threads=2))
    assert one.status == two.status == "plan"
    assert validate(task, read_plan(two.plan.format(9), task), 0.01).valid


def test_two_threads_agree_that_there_is_no_plan():
    path = BENCHMARKS / "generator-linear"
    task = load_task(str(path / "domain.pddl"), str(path / "p05.pddl"))
    first = plan(task, PlannerOptions()).steps
    for threads in (1, 2):
        result = plan(task, PlannerOptions(threads=threads, steps=first - 1))
        assert result.status == "bound"
