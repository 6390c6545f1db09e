"""Grounding, simplification and fluent/linearity classification on the benchmark domains."""
from fractions import Fraction

import pytest

from casplan.task import load_task
from casplan.task.analysis import summarize
from casplan.expr import (Compare, Fluent, Num, Op, linear_form, linearity, num, simplify)

from tests.corpus import expected_failure, problem_pairs
from tests.helpers import task_of


def rate_of(task, source_name, fluent_name):
    for src in (*task.durative_actions, *task.processes):
        if src.name == source_name:
            return next(r.rate for r in src.rates if r.fluent.name == fluent_name)
    raise KeyError(source_name)


# ---------------------------------------------------------------- simplification

X, Y = Fluent("x"), Fluent("y")


@pytest.mark.parametrize("expr, expected", [
    (Op("+", (num(1), num(2), X)), Op("+", (X, num(3)))),
    (Op("*", (num(2), Op("*", (num(3), X)))), Op("*", (num(6), X))),
    (Op("*", (num(0), X)), num(0)),
    (Op("-", (X, num(0))), X),
    (Op("-", (num(0), X)), Op("neg", (X,))),
    (Op("neg", (Op("neg", (X,)),)), X),
    (Op("/", (X, num(1))), X),
    (Op("^", (X, num(1))), X),
    (Op("^", (num(2), num(3))), num(8)),
    (Op("/", (num(1), num(3))), Num(Fraction(1, 3))),
    (Op("+", (Op("+", (X, num(1))), Op("+", (Y, num(-1))))), Op("+", (X, Y))),
])
def test_simplify(expr, expected):
    assert simplify(expr) == expected


def test_simplify_keeps_division_by_zero_and_irrational_values():
    assert simplify(Op("/", (num(1), num(0)))) == Op("/", (num(1), num(0)))
    assert isinstance(simplify(Op("sqrt", (num(2),))), Op)


def test_linear_form_and_linearity():
    e = Op("-", (Op("*", (num(2), X)), Op("/", (Y, num(4)))))
    assert linear_form(e) == ({X: 2, Y: Fraction(-1, 4)}, 0)
    assert linearity(e) == "linear"
    assert linearity(Op("*", (X, Y))) == "nonlinear"
    assert linearity(Op("^", (X, num(2)))) == "nonlinear"
    assert linearity(Op("sin", (num(1),))) == "constant"
    assert linearity(Op("/", (num(1), X))) == "nonlinear"
    assert linear_form(Op("*", (X, Y))) is None


# ---------------------------------------------------------------- grounding

@pytest.mark.shared
def test_generator_linear_grounds_refuels_per_tank_and_folds_the_capacity():
    task = task_of("generator-linear", "p02.pddl")
    names = sorted(d.name for d in task.durative_actions)
    assert names == ["generate gen", "refuel gen tank1", "refuel gen tank2"]
    refuel = next(d for d in task.durative_actions if d.name == "refuel gen tank1")
    assert refuel.over_all == Compare("<", Fluent("fuellevel", ("gen",)), num(1000))
    assert task.fluents == (Fluent("fuellevel", ("gen",)),)
    assert task.fluent_class[Fluent("fuellevel", ("gen",))] == "continuous"
    assert rate_of(task, "generate gen", "fuellevel") == num(-1)
    assert rate_of(task, "refuel gen tank1", "fuellevel") == num(2)


@pytest.mark.shared
def test_car_linear_classifies_acceleration_discrete_and_motion_continuous():
    task = task_of("car-linear", "p02.pddl")
    cls = {f.name: c for f, c in task.fluent_class.items()}
    assert cls["a"] == "discrete"
    assert cls["v"] == "continuous" and cls["d"] == "continuous"
    assert "up_limit" not in cls          # static: folded into the conditions
    assert linearity(rate_of(task, "moving", "d")) == "linear"
    assert rate_of(task, "moving", "d") == Fluent("v")
    summary = summarize(task)
    assert summary.processes == 1 and summary.events == 1 and summary.actions == 3
    assert "non-linear terms" not in summary.features


@pytest.mark.shared
def test_car_nonlinear_drag_makes_the_speed_rate_nonlinear():
    task = task_of("car-nonlinear")
    rates = [r for p in task.processes for r in p.rates if r.fluent.name == "v"]
    assert any(linearity(r.rate) == "nonlinear" for r in rates)
    summary = summarize(task)
    assert "non-linear terms" in summary.features
    assert "^" in summary.functions


@pytest.mark.shared
def test_plan_step_for_a_pruned_action_is_grounded_on_demand():
    task = task_of("generator-linear", "p02.pddl")
    op = task.operator("refuel gen tank2")
    assert op is not None and op.name == "refuel gen tank2"
    assert task.operator("fly gen") is None


@pytest.mark.shared
def test_every_benchmark_pair_grounds():
    """(How long that takes: bench/corpus_speed.py.)"""
    grounded = 0
    for domain, problem in problem_pairs():
        if expected_failure(domain, problem) is None:
            task = load_task(domain, problem)
            assert task.goal is not None
            grounded += 1
    assert grounded > 600


QUANTIFIED = """(define (domain q) (:requirements :typing :adl)
  (:types tank)
  (:predicates (full ?t - tank) (done))
  (:action drain-all :parameters ()
    :precondition (and (exists (?t - tank) (full ?t)) (not (done)))
    :effect (and (done) (forall (?t - tank) (not (full ?t)))))
  (:action check :parameters ()
    :precondition (forall (?t - tank) (not (full ?t)))
    :effect (done)))"""

PROBLEM = """(define (problem p) (:domain q) (:objects a b - tank)
  (:init (full a)) (:goal (done)))"""


def ground_text(domain_text, problem_text=PROBLEM):
    from casplan.pddl.parser import parse_domain_text, parse_problem_text
    from casplan.task.analysis import classify_fluents
    from casplan.task.ground import ground
    domain = parse_domain_text(domain_text, "q.pddl")
    task = ground(domain, parse_problem_text(problem_text, domain, "p.pddl"))
    classify_fluents(task)
    return task


def test_quantifiers_and_universal_effects_are_expanded():
    from casplan.expr import Atom, Not, Or
    task = ground_text(QUANTIFIED)
    drain = next(a for a in task.actions if a.name == "drain-all")
    assert drain.precondition.args[0] == Or((Atom("full", ("a",)), Atom("full", ("b",))))
    assert set(drain.effect.delete) == {Atom("full", ("a",)), Atom("full", ("b",))}
    check = next(a for a in task.actions if a.name == "check")
    assert set(check.precondition.args) == {Not(Atom("full", ("a",))), Not(Atom("full", ("b",)))}


def test_conditional_effects_are_rejected_with_the_construct_and_its_place():
    from casplan.errors import UnsupportedError
    text = QUANTIFIED.replace("(done) (forall (?t - tank) (not (full ?t)))",
                              "(done) (forall (?t - tank) (when (full ?t) (not (full ?t))))")
    with pytest.raises(UnsupportedError) as e:
        ground_text(text)
    assert e.value.location == "q.pddl:6:45"          # the (when ...) itself
    assert "conditional effects ('when') are not supported" in e.value.message
