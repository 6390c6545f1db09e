"""plan --threads: clingo's parallel search with the theories kept per solver thread.

Several threads race for the first answer, so their plans may differ from one
run to the next; what must not differ is that the plan printed is valid, the
first horizon with a plan (each horizon's search is complete where the flows
are exact), and every "no plan"."""
from __future__ import annotations

import os

import pytest

from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.validate import read_plan, validate

from .corpus import BENCHMARKS
from .helpers import casplan

pytestmark = pytest.mark.shared


def task(folder, problem):
    path = BENCHMARKS / folder
    return load_task(str(path / "domain.pddl"), str(path / f"{problem}.pddl"))


@pytest.mark.parametrize("folder, problem, exact", [
    ("generator-linear", "p03", True),      # linear: clingo-lpx alone
    ("car-linear", "p02", True),            # polynomial flows: the non-linear theory's values
    ("generator-nonlinear", "p02", True),
    ("intercept", "p01", True),             # Z3 calls from the solver threads
    ("descent", "p01", False),              # discretised flows, refined
])
def test_two_threads_find_plans_that_validate_as_printed(folder, problem, exact):
    problem_task = task(folder, problem)
    one = plan(problem_task, PlannerOptions(threads=1))
    two = plan(problem_task, PlannerOptions(threads=2))
    assert one.status == two.status == "plan"
    assert validate(problem_task, read_plan(two.text, problem_task), 0.01).valid
    if exact:       # every horizon's search is complete: the first plan is at the same one
        assert one.steps == two.steps


@pytest.mark.parametrize("folder, problem, steps", [
    ("generator-linear", "p05", 2),
    ("car-linear", "p02", 3),           # the theory's nogoods end the horizons
    ("intercept", "p01", 1),            # ... and Z3's
    ("baxter", "p01", 3),
    ("solar-rover", "p01", 2),
])
def test_one_and_two_threads_agree_that_there_is_no_plan(folder, problem, steps):
    problem_task = task(folder, problem)
    answers = [plan(problem_task, PlannerOptions(threads=threads, max_steps=steps))
               for threads in (1, 2)]
    assert [a.status for a in answers] == ["bound", "bound"]
    assert answers[0].message == answers[1].message
    assert plan(problem_task, PlannerOptions(threads=2, max_steps=steps + 1)).status == "plan"


def test_the_command_line_takes_every_core_by_default(tmp_path):
    path = BENCHMARKS / "car-linear"
    cores = len(os.sched_getaffinity(0))
    assert f"here {cores};" in " ".join(casplan("plan", "--help").stdout.split())
    out = tmp_path / "p02.plan"
    done = casplan("plan", path / "domain.pddl", path / "p02.pddl", "--stats", "-o", out)
    assert done.returncode == 0, done.stderr
    checked = casplan("validate", path / "domain.pddl", path / "p02.pddl", out)
    assert checked.stdout.startswith("Plan valid")
    one = casplan("plan", path / "domain.pddl", path / "p02.pddl", "--stats", "--threads", "1")
    assert one.returncode == 0 and "where the time went (1 solver thread)" in one.stderr


@pytest.mark.parametrize("after, threads", [(1e-9, 2), (1e9, 1)])
def test_more_threads_from_the_search_after_a_long_one(after, threads):
    problem_task = task("car-linear", "p02")       # four searches, the last with a plan
    found = plan(problem_task, PlannerOptions(threads=2, parallel_after=after))
    assert found.status == "plan" and found.threads == threads
    assert validate(problem_task, read_plan(found.text, problem_task), 0.01).valid
