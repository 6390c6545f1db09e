"""Several copies of one durative action in progress at once: each adds its own
rates, each end is paired with its own start, and plans with overlapping copies
are found and validated (tests/data/fill-*.pddl needs two pumps at once,
descent p18-p20 two thrusts)."""
from fractions import Fraction
from pathlib import Path

import clingo
import pytest

from casplan.encode.facts import encode
from casplan.encode.overlap import overlapping
from casplan.planner import PlannerOptions, format_plan, plan
from casplan.refine.answer import decode, timed_plan
from casplan.solve.lpx import Answer
from casplan.task import load_task
from casplan.validate import read_plan, validate
from tests.corpus import BENCHMARKS

DATA = Path(__file__).parent / "data"


def fill_task():
    return load_task(DATA / "fill-domain.pddl", DATA / "fill-problem.pddl")


def overlaps(found, name: str) -> bool:
    """Whether two steps of ``name`` in ``found`` run at the same time."""
    runs = sorted((s.time, s.time + s.duration) for s in found.steps if s.name == name)
    return any(later[0] < earlier[1] for earlier, later in zip(runs, runs[1:]))


def assert_valid_with_overlap(task, result, name):
    assert result.status == "plan", result.message
    text = format_plan(result.plan)
    again = read_plan(text, task)
    assert validate(task, again, 0.01).valid, text
    assert overlaps(again, name), text


@pytest.mark.shared
def test_only_actions_that_do_not_exclude_themselves_overlap():
    generator = load_task(BENCHMARKS / "generator-linear" / "domain.pddl",
                          BENCHMARKS / "generator-linear" / "p02.pddl")
    # a refuel takes its tank's (available), which nothing gives back
    assert [d.name for d in overlapping(generator)] == ["generate gen"]
    descent = load_task(BENCHMARKS / "descent" / "domain.pddl", BENCHMARKS / "descent" / "p18.pddl")
    # falling needs (not (in_progress)), which it adds and only its end deletes
    assert [d.name for d in overlapping(descent)] == ["thrust"]
    assert "overlaps(thrust)." in encode(descent).facts
    assert "overlaps(falling)." not in encode(descent).facts


@pytest.mark.shared
def test_copies_are_bounded():
    descent = load_task(BENCHMARKS / "descent" / "domain.pddl", BENCHMARKS / "descent" / "p18.pddl")
    encoding = encode(descent)
    flows = encoding.flows
    assert "max_copies(thrust,2)." in encoding.facts
    # thrust's own flow and falling's flow with thrust: once per number of thrusts
    copies = sorted((c.source, c.copies) for c in flows.contexts.values() if c.copies)
    assert copies == [("falling", (("thrust", 1),)), ("falling", (("thrust", 2),)),
                      ("thrust", (("thrust", 1),)), ("thrust", (("thrust", 2),))]


def test_the_validator_adds_the_rates_of_every_copy():
    task = fill_task()
    one = "0.000: (window) [12.000]\n0.500: (pump) [10.000]\n"
    two = one + "1.000: (pump) [10.000]\n"
    report = validate(task, read_plan(one, task), 0.01)
    assert not report.valid and report.category == "precondition"
    report = validate(task, read_plan(two, task), 0.01)
    assert report.valid, report.message
    assert report.state[next(f for f in report.state if f.name == "level")] == pytest.approx(20)


def test_a_plan_that_needs_two_copies_at_once():
    task = fill_task()
    result = plan(task, PlannerOptions(time_limit=60))
    assert_valid_with_overlap(task, result, "pump")
    # the encoding counted both pumps: the first candidate was the plan
    assert [p.outcome for p in result.progress if p.outcome.startswith("rejected")] == []


def test_each_end_is_paired_with_its_own_start():
    """Copies may end in another order than they started (the second pump first
    here): each printed duration runs from the copy's own start to its own end."""
    encoding = encode(fill_task())
    ends = [("window", 0, 4), ("pump", 1, 4), ("pump", 2, 3)]
    atoms = [clingo.Function("ends", [clingo.Function(d), clingo.Number(s), clingo.Number(e)])
             for d, s, e in ends]
    ends = [Fraction(0), Fraction(1, 2), Fraction(1), Fraction(9), Fraction(12)]
    times = {**{f"tend({i})": t for i, t in enumerate(ends)},
             **{f"tstart({i})": t for i, t in enumerate([Fraction(0)] + ends[:-1])}}
    found = timed_plan(encoding, decode(Answer(atoms, times)))
    assert [(s.name, s.time, s.duration) for s in found.steps] == [
        ("window", 0, 12), ("pump", Fraction(1, 2), Fraction(23, 2)), ("pump", 1, 8)]


@pytest.mark.slow
@pytest.mark.parametrize("problem", ["p18", "p19", "p20"])
def test_descent_needs_two_thrusts_at_once(problem):
    folder = BENCHMARKS / "descent"
    task = load_task(folder / "domain.pddl", folder / f"{problem}.pddl")
    assert_valid_with_overlap(task, plan(task, PlannerOptions(time_limit=300)), "thrust")
