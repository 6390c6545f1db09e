"""What the encoding adds to prune the search without losing valid plans
(events that would refire at once, cascades.py; net rates, facts.py), and
constants beyond clingo's integers (names.py)."""
from fractions import Fraction

import pytest

from casplan.encode.cascades import refiring
from casplan.encode.facts import encode
from casplan.encode.names import rational
from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.expr import Atom, Compare, Fluent, num
from casplan.task.model import Assignment, Effect, Event
from tests.corpus import BENCHMARKS
from tests.helpers import assert_valid, generator_task, solve

SLACK = Fraction(1, 10_000)
X = Fluent("x")


def event(name, cond, value):
    return Event(name, name, (), cond, Effect(numeric=(Assignment("assign", X, num(value)),)))


def with_events(*events):
    task = generator_task()
    task.events = events
    return task


def test_events_that_reset_each_other_at_the_slack_refire():
    # x > 360 sets 0, x < 0 sets 360: within VAL's slack each enables the other
    wrap_up = event("up", Compare(">", X, num(360)), 0)
    wrap_down = event("down", Compare("<", X, num(0)), 360)
    assert refiring(with_events(wrap_up, wrap_down), SLACK) == [wrap_up, wrap_down]


def test_an_event_that_falsifies_its_condition_does_not_refire():
    reset = event("reset", Compare(">", X, num(360)), 0)
    floor = event("floor", Compare("<", X, num(-1)), 360)
    assert refiring(with_events(reset, floor), SLACK) == []


def test_an_event_whose_successor_reads_unknown_values_does_not_refire():
    guarded = Event("g", "g", (), Atom("on"), Effect(numeric=(Assignment("assign", X, num(0)),)))
    reset = event("reset", Compare("<", X, num(0)), 360)
    assert refiring(with_events(guarded, reset), SLACK) == []


@pytest.mark.shared
def test_baxter_wraps_refire_and_are_forbidden():
    folder = BENCHMARKS / "baxter"
    task = load_task(folder / "domain.pddl", folder / "p01.pddl")
    assert len(refiring(task, SLACK)) == len(task.events) > 0
    assert encode(task).facts.count("refires(") == len(task.events)


def test_fluents_changed_only_by_constant_rates_get_a_scale():
    facts = encode(generator_task()).facts
    assert "rate_scale(fuellevel(gen),1)." in facts


@pytest.mark.parametrize("problem", ["p11", "p12"])
@pytest.mark.shared
def test_baxter_plans(problem):
    assert_valid(*solve("baxter", problem))


@pytest.mark.slow
@pytest.mark.parametrize("problem", ["p14", "p15"])
def test_baxter_long_plans(problem):
    # p15's twelve steps take about 35 s of CPU: the limit leaves room for a
    # loaded machine, where its wall time doubles
    assert_valid(*solve("baxter", problem, time_limit=300))


def test_integers_beyond_32_bits_are_decimal_strings():
    assert rational(Fraction("24000.00001")) == '"2400000001",100000'
    assert rational(Fraction(-3, 4)) == "-3,4"


def test_a_constant_beyond_32_bits_plans():
    # 960.0000001 = 9600000001/10^7: its numerator overflows clingo's integers
    task = generator_task(fuel=Fraction("960.0000001"))
    result = plan(task, PlannerOptions(time_limit=60))
    assert_valid(task, result)


@pytest.mark.slow
def test_coop_robots_with_large_margins_plans():
    assert_valid(*solve("coop-robots", "p07"))
