"""Malformed input: each error names file:line:col, what was found and what was expected."""
import pytest

from casplan.errors import CasplanError, UnsupportedError
from casplan.pddl.parser import parse_domain, parse_problem
from casplan.expr import Fluent

DOMAIN = """(define (domain gen)
  (:requirements :typing :fluents)
  (:types generator tank)
  (:predicates (available ?t - tank) (refueling ?g - generator) (generator-ran))
  (:functions (fuel ?g - generator))
  (:action refuel
    :parameters (?g - generator ?t - tank)
    :precondition (available ?t)
    :effect (and (not (available ?t)) (increase (fuel ?g) 10))))
"""

PROBLEM = """(define (problem p) (:domain gen)
  (:objects g - generator t1 - tank)
  (:init (available t1) (= (fuel g) 0))
  (:goal (generator-ran)))
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def domain_error(tmp_path, text, kind=CasplanError):
    path = write(tmp_path, "d.pddl", text)
    with pytest.raises(kind) as info:
        parse_domain(path)
    return path, info.value


def problem_error(tmp_path, text, kind=CasplanError):
    domain = parse_domain(write(tmp_path, "d.pddl", DOMAIN))
    path = write(tmp_path, "p.pddl", text)
    with pytest.raises(kind) as info:
        parse_problem(path, domain)
    return path, info.value


def check(error, path, line, col, *words):
    assert error.location == f"{path}:{line}:{col}"
    assert str(error).startswith(f"{path}:{line}:{col}: error: ")
    for w in words:
        assert w in error.message, (w, error.message)


def test_the_fixtures_are_valid(tmp_path):
    domain = parse_domain(write(tmp_path, "d.pddl", DOMAIN))
    assert parse_problem(write(tmp_path, "p.pddl", PROBLEM), domain).goal is not None


def test_unbalanced_parentheses(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.rstrip()[:-1])
    check(e, path, 9, 64, "expected ')' to close '(' opened at 1:1, found end of file")


def test_unbalanced_parentheses_inside(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(= (fuel g) 0))", "(= (fuel g) 0)"))
    check(e, path, 5, 1, "expected ')' to close '(' opened at 1:1, found end of file")


def test_unknown_predicate(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(available t1)", "(availble t1)"))
    check(e, path, 3, 11, "unknown predicate 'availble'",
          "(declared: available, generator-ran, refueling)", "did you mean 'available'?")


def test_unknown_predicate_in_domain(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(available ?t)\n", "(free ?t)\n"))
    check(e, path, 8, 20, "unknown predicate 'free'", "declared: available")


def test_unknown_function(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(increase (fuel ?g)", "(increase (fule ?g)"))
    check(e, path, 9, 50, "unknown function 'fule'", "(declared: fuel)")


def test_wrong_arity(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(available ?t)\n", "(available ?t ?g)\n"))
    check(e, path, 8, 19, "wrong number of arguments for predicate 'available': expected 1, found 2")


def test_wrong_arity_of_a_function_in_init(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(= (fuel g) 0)", "(= (fuel) 0)"))
    check(e, path, 3, 28, "wrong number of arguments for function 'fuel': expected 1, found 0")


def test_undeclared_type_in_parameters(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("?t - tank)\n", "?t - tnk)\n"))
    check(e, path, 7, 38, "undeclared type 'tnk'", "(declared: generator, tank)")


def test_undeclared_type_of_an_object(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("t1 - tank", "t1 - bucket"))
    check(e, path, 2, 32, "undeclared type 'bucket'")


def test_undefined_object_in_init(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(available t1)", "(available t2)"))
    check(e, path, 3, 21, "undefined object 't2'", "(declared: g, t1)")


def test_undefined_object_in_goal(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(generator-ran)))", "(refueling g2)))"))
    check(e, path, 4, 21, "undefined object 'g2'")


def test_bad_number(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(= (fuel g) 0)", "(= (fuel g) 1.2.3)"))
    check(e, path, 3, 37, "bad number '1.2.3'", "expected digits")


def test_bad_number_in_domain(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(fuel ?g) 10)", "(fuel ?g) 10x)"))
    check(e, path, 9, 59, "bad number '10x'")


def test_missing_file(tmp_path):
    path = str(tmp_path / "nowhere.pddl")
    with pytest.raises(CasplanError) as info:
        parse_domain(path)
    assert info.value.location == path and "cannot read the domain" in info.value.message


@pytest.mark.parametrize("text", ["", "  \n; only a comment\n"])
def test_empty_file(tmp_path, text):
    path, e = domain_error(tmp_path, text)
    check(e, path, 1, 1, "empty file", "expected '(define ...)'")


def test_text_before_define(tmp_path):
    path, e = domain_error(tmp_path, "qq" + DOMAIN)
    check(e, path, 1, 1, "expected '(define ...)' at the start of the file, found 'qq'")


def test_unsupported_derived_predicates(tmp_path):
    text = DOMAIN.replace("  (:action", "  (:derived (generator-ran) (refueling ?g))\n  (:action")
    path, e = domain_error(tmp_path, text, UnsupportedError)
    check(e, path, 6, 3, "derived predicates are not supported")


def test_unknown_section_keyword(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(:functions", "(:function"))
    check(e, path, 5, 4, "unknown domain section ':function'", "expected one of", ":functions")


def test_unknown_keyword_in_action(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace(":precondition", ":pre"))
    check(e, path, 8, 5, "unknown keyword ':pre' in action 'refuel'", ":precondition")


def test_variable_not_among_the_parameters(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(available ?t)\n", "(available ?x)\n"))
    check(e, path, 8, 30, "variable '?x' is not a parameter", "(in scope: ?g, ?t)")


def test_problem_for_another_domain(tmp_path):
    """A different :domain name alone is only a warning (benchmarks do it), but
    symbols the domain lacks are errors."""
    other = """(define (problem q) (:domain car)
  (:objects c - car)
  (:init (= (v c) 0))
  (:goal (stopped c)))
"""
    path, e = problem_error(tmp_path, other)
    check(e, path, 2, 17, "undeclared type 'car'", "(declared: generator, tank)")
    path, e = problem_error(tmp_path, other.replace(" - car", ""))
    check(e, path, 4, 11, "unknown predicate 'stopped'")


def test_continuous_effect_in_an_action(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(fuel ?g) 10)", "(fuel ?g) (* #t 10))"))
    check(e, path, 9, 39, "continuous effect (#t) outside a process or durative action")


def test_duration_outside_a_durative_action(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(fuel ?g) 10)", "(fuel ?g) ?duration)"))
    check(e, path, 9, 59, "'?duration' outside a durative action")


def test_missing_goal(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("\n  (:goal (generator-ran))", ""))
    check(e, path, 1, 1, "problem has no (:goal ...) section")


def test_type_cycle(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(:types generator tank)", "(:types a - b b - a)"))
    check(e, path, 3, 3, "is its own ancestor")


def test_repeated_section(tmp_path):
    path, e = problem_error(tmp_path, PROBLEM.replace("(:goal", "(:init) (:goal"))
    check(e, path, 4, 4, "section ':init' given twice")


def test_discrete_effect_in_a_process(tmp_path):
    text = DOMAIN.replace("(:action refuel", "(:process refuel").replace(
        "(increase (fuel ?g) 10)", "(increase (fuel ?g) (* #t 10))")
    path, e = domain_error(tmp_path, text)
    check(e, path, 9, 13, "process 'refuel' has a discrete effect")


def test_hash_t_in_a_condition(tmp_path):
    path, e = domain_error(tmp_path, DOMAIN.replace("(available ?t)\n", "(> (fuel ?g) #t)\n"))
    check(e, path, 8, 32, "'#t' may only appear in a continuous effect")


def test_misspelt_init_name_is_an_error_other_undeclared_names_a_warning(tmp_path, capsys):
    """Choice: an undeclared function given a value in :init (ENHSP's uptime) is declared for
    that problem with a warning, unless it looks like a typo of a declared name."""
    path, e = problem_error(tmp_path, PROBLEM.replace("(= (fuel g) 0)", "(= (fule g) 0)"))
    check(e, path, 3, 29, "unknown function 'fule'", "did you mean 'fuel'?")
    domain = parse_domain(write(tmp_path, "d.pddl", DOMAIN))
    problem = parse_problem(write(tmp_path, "p.pddl", PROBLEM.replace("(= (fuel g) 0)", "(= (uptime g) 0)")),
                            domain)
    assert problem.init_values == {Fluent("uptime", ("g",)): 0}
    assert ("p.pddl:3:29: warning: undeclared function 'uptime' is declared from its value in :init"
            in capsys.readouterr().err)


@pytest.mark.shared
def test_fact_without_arguments_names_the_only_objects_of_its_types(tmp_path, capsys):
    """Choice: zermelo's '(ahead)' for '(ahead ?s - ship)' with one ship is read as
    '(ahead the_boat)', with a warning; with two tanks '(available)' stays an error."""
    from casplan.expr import Atom
    from tests.corpus import BENCHMARKS
    folder = BENCHMARKS / "zermelo"
    problem = parse_problem(str(folder / "p01.pddl"), parse_domain(str(folder / "domain.pddl")))
    assert Atom("ahead", ("the_boat",)) in problem.init_true
    assert ("p01.pddl:23:9: warning: '(ahead)' has no arguments, but 'ahead' takes 1: read as "
            "'(ahead the_boat)', the only ship there is" in capsys.readouterr().err)
    two = PROBLEM.replace("t1 - tank", "t1 t2 - tank").replace("(available t1)", "(available)")
    path, e = problem_error(tmp_path, two)
    check(e, path, 3, 10, "wrong number of arguments for predicate 'available': expected 1, found 0")


@pytest.mark.parametrize("replace, line, col, words", [
    # the action refuel (line 6): a power the derived values cannot state
    (":precondition (available ?t)", 6, 3, ["the comparison (>= (^ (fuel g) 1.5) 1)", "natural powers"]),
    # a process (line 10) with a rate the discretised flows cannot state
    (None, 10, 3, ["the rate (^ (fuel g) 1.5) of (burn(g)) on (fuel g)", "natural powers"]),
])
def test_unsupported_ground_construct_names_its_schema(tmp_path, replace, line, col, words):
    """What only the encoder finds unsupported (ground expressions have no
    positions) is reported at the definition of the operator it is in."""
    from casplan.encode.facts import encode
    from casplan.task import load_task
    text = DOMAIN.replace(":fluents)", ":fluents :time :negative-preconditions)")
    if replace is None:
        text = text.rstrip()[:-1] + """
  (:process burn
    :parameters (?g - generator)
    :precondition (not (generator-ran))
    :effect (increase (fuel ?g) (* #t (^ (fuel ?g) 1.5)))))
"""
    else:
        text = text.replace(replace, ":precondition (and (available ?t) (>= (^ (fuel ?g) 1.5) 1))")
    domain = write(tmp_path, "d.pddl", text)
    task = load_task(domain, write(tmp_path, "p.pddl", PROBLEM))
    with pytest.raises(UnsupportedError) as info:
        encode(task)
    check(info.value, domain, line, col, *words)


def test_unsupported_goal_is_reported_in_the_problem(tmp_path):
    from casplan.encode.facts import encode
    from casplan.task import load_task
    problem = write(tmp_path, "p.pddl", PROBLEM.replace("(:goal (generator-ran))",
                                                        "(:goal (> (^ (fuel g) 1.5) 4))"))
    with pytest.raises(UnsupportedError) as info:
        encode(load_task(write(tmp_path, "d.pddl", DOMAIN), problem))
    assert info.value.location == problem
    assert "the power (^ (fuel g) 1.5)" in info.value.message
