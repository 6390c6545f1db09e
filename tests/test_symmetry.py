"""Symmetry breaking keeps every plan: objects are ordered only where swapping
them maps the whole ground task onto itself (issue 12). The small domains in
tests/data/symmetry have goals that tell some objects apart."""
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from casplan.encode.symmetry import interchangeable
from casplan.planner import PlannerOptions, plan
from casplan.record import record
from casplan.task import load_task
from casplan.expr import Atom, Compare, Fluent, Not, Num, make_and
from casplan.task.model import Effect, Invariant, Metric, TimedLiteral
from casplan.validate import validate

DATA = Path(__file__).parent / "data" / "symmetry"

# problem -> (domain, the classes of interchangeable objects)
PROBLEMS = {
    "blocks-chain": ("blocks", []),
    "blocks-handempty": ("blocks", []),
    "blocks-nested": ("blocks", []),
    "blocks-either": ("blocks", [("a", "b")]),
    "gripper-two-of-three": ("gripper", [("b2", "b3"), ("left", "right")]),
    "logistics-one-package": ("logistics", [("t1", "t2")]),
    "tanks-one-full": ("tanks", []),
    "ovens-one-hot": ("ovens", []),
}


def load(problem):
    return load_task(DATA / f"{PROBLEMS[problem][0]}-domain.pddl", DATA / f"{problem}.pddl")


@pytest.mark.parametrize("problem", PROBLEMS)
def test_only_objects_the_whole_task_cannot_tell_apart_are_interchangeable(problem):
    assert interchangeable(load(problem)) == PROBLEMS[problem][1]


@pytest.mark.parametrize("problem", PROBLEMS)
def test_symmetry_breaking_finds_a_plan_as_short_as_without_it(problem):
    task = load(problem)
    without = plan(task, PlannerOptions(symmetry=False, max_steps=12))
    assert without.status == "plan", without.message
    found = plan(task, PlannerOptions(max_steps=12))
    assert found.status == "plan", found.message
    assert found.steps == without.steps
    assert validate(task, found.plan, 0.01).valid


@pytest.mark.parametrize("problem", ["blocks-chain", "blocks-handempty"])
def test_the_blocks_of_issue_12_plan_from_the_command_line(problem):
    run = subprocess.run([sys.executable, "-m", "casplan", "plan", str(DATA / "blocks-domain.pddl"),
                          str(DATA / f"{problem}.pddl")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "(stack" in run.stdout


def _either():
    """blocks-either, where a and b are interchangeable, and how to tell them apart."""
    return load("blocks-either"), Atom("clear", ("a",))


def test_a_timed_literal_tells_objects_apart():
    task, fact = _either()
    task.timed_literals = (TimedLiteral(Fraction(1), Effect(delete=(fact,))),)
    assert interchangeable(task) == []


def test_an_invariant_tells_objects_apart():
    task, fact = _either()
    task.invariants = (Invariant("keep", make_and([Not(Atom("on", ("c", "a"))), Atom("ontable", ("c",))])),)
    assert interchangeable(task) == []


def test_the_metric_tells_objects_apart():
    task, _ = _either()
    task.metric = Metric("minimize", Fluent("weight", ("b",)))
    assert interchangeable(task) == []


def test_goals_are_compared_as_sets_of_conjuncts():
    task, fact = _either()
    low = Compare("<=", Fluent("weight", ("a",)), Num(Fraction(3)))
    high = Compare(">=", Num(Fraction(3)), Fluent("weight", ("b",)))
    task.goal = make_and([task.goal, make_and([low, high])])
    assert interchangeable(task) == [("a", "b")]
    task.goal = make_and([task.goal, fact])
    assert interchangeable(task) == []


@record(frozen=True)
class _Target:
    """A record the symmetry test does not know, naming an object in a plain string."""
    where: str


def test_what_the_symmetry_test_cannot_read_makes_it_find_no_symmetry():
    task, _ = _either()
    task.metric = Metric("minimize", _Target("somewhere"))
    assert interchangeable(task) == [("a", "b")]
    task.metric = Metric("minimize", _Target("(near a)"))
    assert interchangeable(task) == []
