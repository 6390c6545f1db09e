"""The reader and parser on every benchmark pair, and on each spelling the benchmarks use."""
from fractions import Fraction

import pytest

from casplan.errors import CasplanError
from casplan.pddl.ast import (AddEffect, ConditionalEffect, ContinuousEffect, DeleteEffect,
                              NumericEffect, TimedLiteral, UniversalEffect)
from casplan.pddl.parser import parse_domain, parse_domain_text, parse_problem, parse_problem_text
from casplan.pddl.reader import SList, Sym, read_text
from casplan.expr import (ONE, TRUE, And, Atom, Compare, DurationVar, Equal, Fluent, Not,
                               Num, Op, Or, Quantified, num)

from .corpus import BENCHMARKS, expected_failure, problem_pairs

@pytest.mark.shared
def test_every_benchmark_pair_parses_or_is_listed_as_broken():
    pairs = list(problem_pairs())
    assert len(pairs) > 600
    unexpected = []
    for domain, problem in pairs:
        words = expected_failure(domain, problem)
        try:
            parse_problem(str(problem), parse_domain(str(domain)))
            if words is not None:
                unexpected.append(f"{problem}: parsed, but listed as broken ({words})")
        except CasplanError as exc:
            if words is None or words not in str(exc):
                unexpected.append(f"{problem} with {domain.name}: {exc}")
    assert unexpected == []


# ---------------------------------------------------------------- reader

def test_reader_keeps_positions_and_lower_cases():
    doc = read_text("; comment\n(Define\n  (Domain X))\n", "f.pddl")
    assert isinstance(doc.form, SList) and (doc.form.line, doc.form.col) == (2, 1)
    head = doc.form[0]
    assert isinstance(head, Sym) and head.text == "define" and head.where == "f.pddl:2:2"
    assert doc.form[1].where == "f.pddl:3:3"
    assert str(doc.form[1]) == "(domain x)"


def test_reader_joins_space_after_question_mark(capsys):
    doc = read_text("(a ? g ?h)", "f.pddl")
    assert [s.text for s in doc.form] == ["a", "?g", "?h"]
    assert "f.pddl:1:4: warning: space after '?'" in capsys.readouterr().err


def test_reader_ignores_an_extra_close_paren_once(capsys):
    doc = read_text("(define (problem p))\n)\n", "f.pddl")
    assert doc.trailing == ()
    err = capsys.readouterr().err
    assert err.count("warning") == 1 and "f.pddl:2:1: warning: ')' after the end" in err


# ---------------------------------------------------------------- spellings

DOMAIN = """
(define (domain Gen)
  (:requirements :typing :fluents :durative-actions)
  (:types tank - container generator container)
  (:constants Depot - container)
  (:predicates (refueling ?g - generator) (available ?t - tank) (ran) (sunny)
               (holds ?c - (either tank generator)))
  (:functions (fuel ?g - generator) (capacity ?g -generator) - number (rate) -number (total-cost))
  (:durative-action refuel
    :parameters (? g - generator ?t -tank)
    :duration (and (<= ?duration (/ (capacity ?g) 2)) (>= ?duration 0))
    :condition (and (at start (available ?t)) (over all (< (fuel ?g) (capacity ?g)))
                    (at end (> ?duration 1)))
    :effect (and (at start (refueling ?g)) (at start (not (available ?t)))
                 (increase (fuel ?g) (* #t 2))
                 (at end (increase (total-cost) ?duration))
                 (at end (not (refueling ?g)))))
  (:process flow
    :parameters (?g - generator)
    :precondition (refueling ?g)
    :effect (and (increase (fuel ?g) (* rate #t)) (decrease (capacity ?g) (#t))
                 (increase (total-cost) #t) (decrease (fuel ?g) (* #t (- rate 1)))))
  (:event empty
    :parameters (?g - generator ?h - generator)
    :precondition (and (imply (sunny) (<= (fuel ?g) 0)) (not (= ?g ?h)) (= rate 0)
                       (exists (?t - tank) (available ?t)))
    :effect (and (ran) (assign rate (^ (- (* 2 rate 3)) 2))
                 (forall (?t - tank) (when (available ?t) (not (available ?t))))))
  (:action start
    :parameters ()
    :precondition ()
    :effect (and (assign rate (+ (sin rate) (cos 1) (sqrt 4) (exp 0) (abs -1) .5 1e3)))))
"""

PROBLEM = """
(define (problem P1) (:domain other-name)
  (:objects G1 - generator T1 t2 - tank)
  (:init (available t1) (not (ran)) (= (fuel g1) 0.1) (= rate -2) (= (capacity g1) 1E1)
         (at 250.0 (sunny)) (at 300 (not (sunny))) (at 10 (= rate 3)))
  (:goal (and (ran) (forall (?t - tank) (not (available ?t)))))
  (:metric minimize (total-time)))
"""


@pytest.fixture(scope="module")
def domain():
    return parse_domain_text(DOMAIN, "gen.pddl")


@pytest.fixture(scope="module")
def problem(domain):
    return parse_problem_text(PROBLEM, domain, "p1.pddl")


def test_types_either_constants_and_return_types(domain):
    assert domain.name == "gen"
    assert domain.types == {"tank": "container", "container": "object", "generator": "object"}
    assert domain.constants == {"depot": "container"}
    assert domain.predicates["holds"] == (("?c", "either tank generator"),)
    assert domain.functions == {"fuel": (("?g", "generator"),), "capacity": (("?g", "generator"),),
                                "rate": (), "total-cost": ()}


def test_durative_action_with_duration_inequalities_and_hash_t(domain):
    (refuel,) = domain.durative_actions
    assert refuel.params == (("?g", "generator"), ("?t", "tank"))   # '? g' and '-tank' repaired
    assert [(c.op, c.value) for c in refuel.duration] == [
        ("<=", Op("/", (Fluent("capacity", ("?g",)), num(2)))), (">=", num(0))]
    assert refuel.at_start == Atom("available", ("?t",))
    assert refuel.over_all == Compare("<", Fluent("fuel", ("?g",)), Fluent("capacity", ("?g",)))
    assert refuel.at_end == Compare(">", DurationVar(), num(1))
    assert refuel.start_effects == (AddEffect(Atom("refueling", ("?g",))),
                                    DeleteEffect(Atom("available", ("?t",))))
    assert refuel.end_effects == (NumericEffect("increase", Fluent("total-cost"), DurationVar()),
                                  DeleteEffect(Atom("refueling", ("?g",))))
    assert refuel.continuous_effects == (ContinuousEffect(Fluent("fuel", ("?g",)), num(2)),)


def test_every_spelling_of_hash_t(domain):
    (flow,) = domain.processes
    rate = Fluent("rate")
    assert flow.effects == (
        ContinuousEffect(Fluent("fuel", ("?g",)), rate),                      # (* e #t)
        ContinuousEffect(Fluent("capacity", ("?g",)), num(-1)),               # (#t), decreased
        ContinuousEffect(Fluent("total-cost"), ONE),                          # #t alone
        ContinuousEffect(Fluent("fuel", ("?g",)), Op("neg", (Op("-", (rate, num(1))),))),
    )


def test_conditions_imply_equality_bare_functions_and_quantifiers(domain):
    (empty,) = domain.events
    assert empty.precondition == And((
        Or((Not(Atom("sunny")), Compare("<=", Fluent("fuel", ("?g",)), num(0)))),
        Not(Equal("?g", "?h")),
        Compare("=", Fluent("rate"), num(0)),
        Quantified("exists", (("?t", "tank"),), Atom("available", ("?t",))),
    ))
    ran, assign, forall = empty.effects
    assert ran == AddEffect(Atom("ran"))
    assert assign == NumericEffect("assign", Fluent("rate"), Op("^", (
        Op("neg", (Op("*", (num(2), Fluent("rate"), num(3))),)), num(2))))
    when, = forall.effects
    assert forall.params == (("?t", "tank"),) and isinstance(when, ConditionalEffect)
    assert when.condition == Atom("available", ("?t",))
    assert when.effects == (DeleteEffect(Atom("available", ("?t",))),)


def test_empty_precondition_functions_and_number_forms(domain):
    (start,) = domain.actions
    assert start.precondition == TRUE
    (effect,) = start.effects
    assert effect.value == Op("+", (Op("sin", (Fluent("rate"),)), Op("cos", (num(1),)),
                                    Op("sqrt", (num(4),)), Op("exp", (num(0),)),
                                    Op("abs", (num(-1),)), Num(Fraction(1, 2)), num(1000)))


def test_problem_objects_init_tils_goal_and_metric(problem):
    assert problem.name == "p1" and problem.domain_name == "other-name"
    assert problem.objects == {"g1": "generator", "t1": "tank", "t2": "tank"}
    assert problem.init_true == {Atom("available", ("t1",))}
    assert problem.init_false == {Atom("ran")}
    assert problem.init_values == {Fluent("fuel", ("g1",)): Fraction("0.1"), Fluent("rate"): -2,
                                   Fluent("capacity", ("g1",)): 10}
    assert problem.timed_literals == [
        TimedLiteral(Fraction(250), AddEffect(Atom("sunny"))),
        TimedLiteral(Fraction(300), DeleteEffect(Atom("sunny"))),
        TimedLiteral(Fraction(10), NumericEffect("assign", Fluent("rate"), num(3)))]
    assert problem.goal == And((Atom("ran"), Quantified("forall", (("?t", "tank"),),
                                                        Not(Atom("available", ("?t",))))))
    assert problem.metric.direction == "minimize" and problem.metric.expr == Fluent("total-time")


def test_tolerated_quirks_warn_once_each(capsys):
    domain = parse_domain_text(DOMAIN, "gen.pddl")
    err = capsys.readouterr().err
    assert err.count("space after '?'") == 1 and err.count("no space after '-'") == 1
    parse_problem_text(PROBLEM, domain, "p1.pddl")
    assert "p1.pddl:2:31: warning: problem is for domain 'other-name' but the domain is 'gen'" \
        in capsys.readouterr().err


def test_constraint_blocks_in_domain_and_problem():
    domain = parse_domain_text("""(define (domain c) (:predicates (on))
        (:functions (v) (limit))
        (:constraint speed :parameters () :condition (<= (v) (limit))))""", "c.pddl")
    (c,) = domain.constraints
    assert (c.name, c.params, c.condition) == ("speed", (), Compare("<=", Fluent("v"), Fluent("limit")))
    problem = parse_problem_text("""(define (problem q) (:domain c) (:init (= (v) 0))
        (:goal (on)) (:constraint low :parameters () :condition (>= (v) 0)))""", domain, "q.pddl")
    assert problem.constraints[0].name == "low" and problem.metric is None


# Quirks of the benchmark files, checked on the files themselves.

def _pair(folder, problem="p01.pddl", domain="domain.pddl"):
    d = parse_domain(str(BENCHMARKS / folder / domain))
    return d, parse_problem(str(BENCHMARKS / folder / problem), d)


@pytest.mark.shared
def test_hvac_air_flow_is_read_as_the_declared_air_hyphen_flow(capsys):
    """Choice: a used name that differs from exactly one declared name only in '_' versus
    '-' means that name (hvac's air_flow, hasp's total-cost); anything else undeclared is an error."""
    domain, _ = _pair("hvac")
    assert "air_flow" not in domain.functions
    mentioned = str([p.effects for p in domain.processes] + [a.effects for a in domain.actions])
    assert "air-flow" in mentioned and "air_flow" not in mentioned
    assert "undeclared function 'air_flow' read as the declared 'air-flow'" in capsys.readouterr().err


@pytest.mark.shared
def test_hasp_total_cost_and_implicit_process_rate(capsys):
    domain, problem = _pair("hasp")
    assert Fluent("total_cost") in problem.init_values
    cost = next(p for p in domain.processes if p.name == "increase_cost_static_obstacle")
    assert cost.effects == (ContinuousEffect(Fluent("total_cost"), Fluent("cost_static_obstacle")),)
    assert domain.functions["bound_south"] == (("?static_obs", "either static_obstacle moving_obstacle"),)
    err = capsys.readouterr().err
    assert "has no '#t': read as a rate" in err and "declared twice" in err


@pytest.mark.shared
def test_undeclared_functions_in_init_are_declared_and_undeclared_facts_ignored(capsys):
    domain, problem = _pair("generator-nonlinear-enhsp")
    assert problem.init_values[Fluent("uptime", ("gen_1",))] == 0
    assert "uptime" not in domain.functions          # declared for that problem only
    assert not any(a.name == "not_refueling" for a in problem.init_true)
    err = capsys.readouterr().err
    assert "undeclared function 'uptime' is declared from its value in :init" in err
    assert "undeclared predicate 'not_refueling' in :init is ignored" in err


@pytest.mark.shared
def test_linear_race_goal_reads_a_function_only_the_problem_gives(capsys):
    _, problem = _pair("linear-race")
    assert problem.init_values[Fluent("final_distance")] == 30000
    assert "final_distance" in str(problem.goal)
    err = capsys.readouterr().err
    assert "undeclared function 'max_speed' with 1 argument(s) is declared from this use" in err


@pytest.mark.shared
def test_negative_init_literals_and_bare_functions_in_init():
    _, problem = _pair("car-linear", "p02.pddl")
    assert problem.init_false == {Atom("engineblown")}
    _, problem = _pair("planetary-lander")
    assert problem.init_values[Fluent("a_rate")] == 4
    assert problem.timed_literals == [TimedLiteral(Fraction(0), DeleteEffect(Atom("commsopen")))]


@pytest.mark.shared
def test_til_of_the_solar_rover():
    _, problem = _pair("solar-rover")
    assert problem.timed_literals == [TimedLiteral(Fraction(50), AddEffect(Atom("sunexposure")))]


@pytest.mark.shared
def test_metric_after_the_define_is_read(capsys):
    _, problem = _pair("descent-enhsp", "p20.pddl")
    assert problem.metric.expr == Fluent("total-time")
    assert "(:metric ...) after the end of the (define ...) form: read as part" in capsys.readouterr().err


@pytest.mark.shared
def test_negated_undeclared_goal_predicate_holds(capsys):
    _, problem = _pair("descent-enhsp", "p02.pddl")
    assert problem.goal == Atom("landed")
    assert "undeclared predicate 'crashed'" in capsys.readouterr().err


@pytest.mark.shared
def test_undeclared_domain_constants_must_be_problem_objects(capsys):
    domain, problem = _pair("chasing-cars-cc1")
    assert set(domain.undeclared_constants) == {"car4", "car5"}
    assert problem.objects["car5"] == "car"
    assert "undeclared constant 'car5'" in capsys.readouterr().err


@pytest.mark.shared
def test_continuous_effects_outside_at_start_in_durative_actions():
    domain, _ = _pair("generator-nonlinear")
    refuel = next(a for a in domain.durative_actions if a.name == "refuel")
    assert {e.fluent.name for e in refuel.continuous_effects} == {"fuellevel", "ptime"}


@pytest.mark.shared
def test_duration_in_effect_of_drive():
    domain, _ = _pair("drive")
    (accelerate,) = domain.durative_actions
    assert accelerate.end_effects[0].value == DurationVar()


IMPLICIT_DOMAIN = """(define (domain race) (:requirements :fluents)
  (:types vehicle)
  (:functions (v ?x - vehicle))
  (:event limit :parameters (?x - vehicle)
    :precondition (> (v ?x) (max_speed ?x))
    :effect (assign (v ?x) (max_speed ?x))))"""


def test_a_function_used_but_never_declared_is_declared_from_its_use(capsys):
    domain = parse_domain_text(IMPLICIT_DOMAIN, "race.pddl")
    assert domain.functions["max_speed"] == (("?x", "vehicle"),)
    assert "race.pddl:5:30: warning: undeclared function 'max_speed'" in capsys.readouterr().err
    problem = parse_problem_text("""(define (problem p) (:domain race) (:objects b - vehicle)
      (:init (= (v b) 0) (= (max_speed b) 55)) (:goal (> (v b) 1)))""", domain)
    assert problem.init_values[Fluent("max_speed", ("b",))] == 55


def test_an_implicit_function_the_problem_never_gives_is_an_error():
    domain = parse_domain_text(IMPLICIT_DOMAIN, "race.pddl")
    with pytest.raises(CasplanError) as e:
        parse_problem_text("""(define (problem p) (:domain race) (:objects b - vehicle)
          (:init (= (v b) 0)) (:goal (> (v b) 1)))""", domain, "p.pddl")
    assert e.value.location == "p.pddl:1:1"
    assert "uses the function 'max_speed' (at race.pddl:5:30) without declaring it" in e.value.message
