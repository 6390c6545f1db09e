"""Inputs at the edges (issue 19): each one once crashed casplan or made it hang.
Now each is a clear message with exit status 2 (or a correct answer), and the
limits of a run hold: --time-limit over every phase, --memory-limit, Ctrl-C."""
from __future__ import annotations

import contextlib
import io
import itertools
import signal
import subprocess
import sys
import time
from pathlib import Path

import clingo
import pytest

from casplan import limits
from casplan.cli import main
from casplan.encode import interference
from casplan.encode.facts import encode
from casplan.task import load_task
from casplan.expr import Num, Op, simplify
from tests.corpus import BENCHMARKS, VALIDATION
from tests.helpers import casplan

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
from many_tanks import problem as many_tanks  # noqa: E402

GENERATOR = BENCHMARKS / "generator-linear"
DOMAIN, P02 = GENERATOR / "domain.pddl", GENERATOR / "p02.pddl"
LANDER = BENCHMARKS / "planetary-lander"
SHARED_PLANS = VALIDATION / "plans"


def run(*args, limit: float = 30) -> tuple[int, str, str]:
    """Exit status, stdout and stderr of ``casplan ARGS`` in this process, which
    a hang ends after ``limit`` seconds (as "time limit reached")."""
    out, err = io.StringIO(), io.StringIO()
    limits.start(limit)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main([str(a) for a in args])
    finally:
        limits.start()
    assert "time limit reached" not in err.getvalue()
    return status, out.getvalue(), err.getvalue()


def refused(args, *words, location=None):
    status, _, err = run(*args)
    assert status == 2, err
    for word in words:
        assert word in err, err
    if location is not None:
        assert err.splitlines()[-1].startswith(location), err
    return err


def edited(tmp_path, source: Path, old: str, new: str, name: str | None = None) -> Path:
    text = source.read_text()
    assert old in text
    path = tmp_path / (name or source.name)
    path.write_text(text.replace(old, new, 1))
    return path


# ---------------------------------------------------------------- crashes

def test_a_bare_undeclared_function_name_in_init_is_declared_with_a_warning(tmp_path):
    problem = edited(tmp_path, P02, "(= (capacity gen)  1000)",
                     "(= (capacity gen)  1000) (= undeclared_fn 5)")
    status, _, err = run("check", DOMAIN, problem)
    assert status == 0 and "undeclared function 'undeclared_fn'" in err


@pytest.mark.parametrize("old, new, words", [
    ("(= (fuelLevel gen)  980)", "(= (fuelLevel gen)  1e400)", "the number '1e400' is too large"),
    ("(= (capacity gen)  1000)", "(= (capacity gen)  4.9e-324)", "'4.9e-324' is too small"),
    ("(= (fuelLevel gen)  980)", "(= (fuelLevel gen)  1e-999999999)", "is too small"),
    ("(= (fuelLevel gen)  980)", "(= (fuelLevel gen)  1e999999999)", "is too large"),
    ("(= (capacity gen)  1000)", "(= (capacity gen) (* 1e300 1e300))",
     "the value about 1e600 of '(* 1e300 1e300)' is too large"),
    ("(= (capacity gen)  1000)", "(= (capacity gen) (^ 3 1000000000))",
     "the exponent 1000000000 is too large: casplan takes exponents from -1000 to 1000"),
])
def test_numbers_out_of_range_are_refused_where_they_are_written(tmp_path, old, new, words):
    problem = edited(tmp_path, P02, old, new)
    line = 1 + problem.read_text()[:problem.read_text().index(new)].count("\n")
    refused(("plan", DOMAIN, problem), words, location=f"{problem}:{line}:")


@pytest.mark.parametrize("folder, old, new, words", [
    ("generator-linear", "(at end (generator-ran))",
     "(at end (generator-ran)) (at end (assign (capacity ?g) 1e400))", "too large"),
    ("solar-rover", "(increase (roverenergy) 100)", "(increase (roverenergy) 1e400)", "too large"),
    ("generator-linear-enhsp", "(increase (fuelLevel ?g) (* #t 2.0))",
     "(increase (fuelLevel ?g) (* #t -1e400))", "'-1e400' is too large"),
    ("generator-linear", "(over all (>= (fuelLevel ?g) 0))",
     "(over all (>= (^ (fuelLevel ?g) 99999999999999999999) 0))", "the exponent"),
])
def test_numbers_out_of_range_in_domains(tmp_path, folder, old, new, words):
    domain = edited(tmp_path, BENCHMARKS / folder / "domain.pddl", old, new)
    refused(("plan", "--time-limit", 5, domain, BENCHMARKS / folder / "p01.pddl"), words,
            location=f"{domain}:")


def test_exact_powers_stop_before_their_digits_explode():
    assert simplify(Op("^", (Num(3), Num(1000)))) == Num(3 ** 1000)
    huge = Op("^", (Num(10 ** 300), Num(1000)))
    assert simplify(huge) == huge                # left to the doubles: 1e300000 is no double


def test_reading_a_stream_is_bounded():
    refused(("check", DOMAIN, "/dev/zero"), "binary file", location="/dev/zero:1:1:")


def test_a_file_larger_than_the_limit_is_refused(tmp_path):
    big = tmp_path / "big.pddl"
    with open(big, "w") as file:
        file.write("(define (problem p) " + "(x)" * (23 * 2**20) + ")")
    refused(("check", DOMAIN, big), "larger than 64 MB", location=f"{big}:")


# ---------------------------------------------------------------- hangs

def test_a_million_character_name_is_refused_at_once(tmp_path):
    problem = edited(tmp_path, P02, "(available tank2)", "(available tank2) (available t"
                     + "x" * 1_000_000 + ")")
    refused(("check", DOMAIN, problem), "a name of 1000001 characters: casplan reads names of "
            "up to 1000", location=f"{problem}:7:")


def test_names_near_the_limit_get_short_messages_and_typo_hints_still_work(tmp_path):
    problem = edited(tmp_path, P02, "(available tank2)", "(available tank2) (availablee tank2) "
                     "(available " + "t" * 999 + ")")
    err = refused(("check", DOMAIN, problem), "did you mean 'available'?")
    assert len(err) < 2000


@pytest.mark.parametrize("line, words", [
    ("1e-99999999: (generate gen) [1000]", "the time 1e-99999999 is too small"),
    ("0: (generate gen) [1e-99999999]", "the duration 1e-99999999 is too small"),
    ("0: (generate gen) [1000]" + " " * 100_000 + "x", "unexpected 'x' after the plan step"),
    ("0: (generate gen" + " " * 100_000 + "x", "unbalanced parentheses"),
    ("0: (generate " + "g" * 100_000 + ") [1]", "a name of 100000 characters"),
])
def test_plan_lines_at_the_edges(tmp_path, line, words):
    plan = tmp_path / "plan.txt"
    plan.write_text(line + "\n")
    refused(("validate", DOMAIN, P02, plan), words, location=f"{plan}:1:")


def test_a_late_planetary_lander_step_is_integrated_up_to_its_first_switch(tmp_path):
    """The lander's charging is stiff once the supply has grown for a long day;
    the flow is integrated only up to nightfall, the first switch."""
    plan = tmp_path / "plan.txt"
    plan.write_text("100.000: (fullprepare unit1) [3.000]\n")
    status, out, _ = run("validate", LANDER / "domain.pddl", LANDER / "p01.pddl", plan, limit=30)
    assert status == 1 and "the goal is not satisfied at the end of the plan (time 103)" in out


def test_interference_is_linear_in_the_tanks(tmp_path):
    """A thousand tanks refuelling one generator: no longer half a million pairs."""
    problem = tmp_path / "tanks.pddl"
    problem.write_text(many_tanks(1000))
    encoding = encode(load_task(DOMAIN, problem))
    happenings = encoding.facts.count("durative(") * 2
    facts = sum(encoding.facts.count(f"\n{name}(") for name in ("mutex", "side", "both"))
    assert happenings > 2000 and facts < 10 * happenings


@pytest.mark.parametrize("folder, problem", [("generator-linear", "p02"),
                                             ("car-linear", "p01"), ("solar-rover", "p01")])
def test_the_sides_of_resources_forbid_exactly_the_interfering_pairs(folder, problem,
                                                                     monkeypatch):
    """base.lp's rules on the sides of each resource (here every resource, as
    if each had many happenings), solved with clingo for every set of the
    happenings that have any, allow a set exactly when no two of its members
    are on opposite sides of one resource (both(R,H): on both)."""
    monkeypatch.setattr(interference, "MAX_PAIRS", 0)
    folder = BENCHMARKS / folder
    encoding = encode(load_task(folder / "domain.pddl", folder / f"{problem}.pddl"))
    facts = [line for line in encoding.facts.split("\n") if line.startswith(("side(", "both("))]
    sides: dict[str, tuple[set, set]] = {}
    for fact in facts:
        resource, rest = fact[fact.index("(") + 1:-2].split(",", 1)
        term, side = rest.rsplit(",", 1) if fact.startswith("side(") else (rest, "ab")
        for s in side:
            sides.setdefault(resource, (set(), set()))["ab".index(s)].add(term)
    clashing = {frozenset((x, y)) for a, b in sides.values() for x in a for y in b if x != y}
    terms = sorted(set().union(*(a | b for a, b in sides.values())))
    assert len(terms) >= 4 and clashing
    rules = [line for line in encoding.base.split("\n") if "busy(" in line or "crowded(" in line]
    for size in range(len(terms) + 1):
        for chosen in itertools.combinations(terms, size):
            control = clingo.Control(["--warn=none"])
            control.add("base", [], "\n".join(facts + rules + [f"occurs({h},t)." for h in chosen]))
            control.ground([("base", [])])
            expected = not any(frozenset(p) in clashing for p in itertools.combinations(chosen, 2))
            assert control.solve().satisfiable == expected, chosen


# ---------------------------------------------------------------- found by the fuzzer

def test_an_empty_list_as_an_effect_atom_is_an_error(tmp_path):
    domain = edited(tmp_path, BENCHMARKS / "sleeping-beauty" / "domain.pddl",
                    "(not (alarmdisabled))", "(not ())")
    refused(("check", domain, BENCHMARKS / "sleeping-beauty" / "p01.pddl"),
            "expected an atom '(p ...)', found '()'", location=f"{domain}:")


@pytest.mark.parametrize("old, new", [("(= a 0)", "(= a -1e300)"),
                                      ("(= a 0)", "(= a 1.7976931348623157e308)")])
def test_huge_values_in_range_reach_the_numerical_method_without_a_crash(tmp_path, old, new):
    """The numerical method once wrote inf into the Python it generates, and
    converted nan and too large rationals to floats and back."""
    car = BENCHMARKS / "car-linear"
    problem = edited(tmp_path, car / "p01.pddl", old, new)
    status, _, err = run("plan", "--time-limit", 10, "--max-steps", 3, car / "domain.pddl",
                         problem)
    assert status == 1 and "Traceback" not in err


def test_interval_bounds_of_a_rational_beyond_doubles_hold_every_real_past_them(tmp_path):
    """generator-nonlinear with ptime = 1e300 (the fuzz test's mutation): the
    non-linear theory's interval bounds took float() of a coefficient near
    1e600 (OverflowError: integer division result too large for a float)."""
    folder = BENCHMARKS / "generator-nonlinear"
    problem = edited(tmp_path, folder / "p01.pddl", "(= (ptime tank1) 0)", "(= (ptime tank1) 1e300)")
    status, _, err = run("plan", "--time-limit", 20, "--max-steps", 4, folder / "domain.pddl",
                         problem)
    assert status == 1 and "Traceback" not in err
    assert err.strip().splitlines()[-1] == "casplan: no plan with at most 4 steps"


def test_a_validation_that_reads_a_value_nowhere_given_names_the_problem(tmp_path):
    tank = BENCHMARKS / "tank-typed"
    problem = edited(tmp_path, tank / "p01.pddl", "(= (sqrtvolinit tank1) 10)", "(= (tank1) 10)")
    plan = SHARED_PLANS / "tank-typed" / "p01.upstream.plan"
    err = refused(("validate", tank / "domain.pddl", problem, plan),
                  location=f"{problem}: error: the fluent (sqrtvolinit tank1) is read at time 0")
    assert "but has no value" in err


def test_a_durative_action_ending_beyond_the_range_of_numbers_is_an_error_in_the_plan(tmp_path):
    """Its end, 1e308 + 1.8e308, once met float() in the validator
    (OverflowError: integer division result too large for a float)."""
    coffee = BENCHMARKS / "coffee"
    plan = tmp_path / "plan.txt"
    plan.write_text("0: (heatwater water1)\n"
                    "1e308: (makecoffee coffee1 water1) [1.7976931348623157e308]\n")
    refused(("validate", coffee / "domain.pddl", coffee / "p01.pddl", plan),
            "(makecoffee coffee1 water1) ends beyond the largest number casplan takes, about "
            "1.8e308 (a double's): its time plus its duration is about 2.8e308",
            location=f"{plan}:2:")


def test_a_plan_whose_printed_end_leaves_the_doubles_is_not_printed(tmp_path):
    """generator-linear with durations of 1.7976931348623157e308 (the fuzz
    test's mutation): printed as a double, the duration rounds up to the
    largest one, and a start after 0 ends beyond it; the planner once crashed
    (OverflowError), then took its own text for bad input."""
    domain = edited(tmp_path, DOMAIN, "(= ?duration  1000)", "(= ?duration  1.7976931348623157e308)")
    domain.write_text(domain.read_text().replace("(= ?duration  10)",
                                                 "(= ?duration  1.7976931348623157e308)"))
    status, _, err = run("plan", "--time-limit", 20, "--max-steps", 4, domain,
                         GENERATOR / "p01.pddl")
    assert status == 1 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith(
        "casplan: no plan with at most 4 steps stays valid once its times are printed in decimal")
    assert "(generate gen) ends beyond the largest number casplan takes" in err


def test_a_negative_number_to_a_fractional_power_is_nan_as_in_val(tmp_path):
    """Python's ** gave a complex number, which no comparison takes (TypeError);
    C's pow, VAL's, gives nan, and a comparison with nan is false."""
    car = BENCHMARKS / "car-nonlinear"
    domain = edited(tmp_path, car / "domain.pddl", "(>= (v) (* -1 (max_speed)))",
                    "(>= (^ (- (v) 1) 0.5) -1)")
    plan = tmp_path / "plan.txt"
    plan.write_text("0: (start_car)\n")
    status, out, err = run("validate", domain, car / "p01.pddl", plan)
    assert status == 1 and "Traceback" not in err
    assert ("invariant: the invariant (>= (^ (- (v) 1) 0.5) -1) (where (v) = 0) of speed_limit "
            "is false at time 0") in out


def test_a_cubic_condition_over_a_horizon_beyond_doubles_gets_a_verdict(tmp_path):
    """The validator's root finder scaled its zero test by hi ** degree, which
    overflows for a cubic over 1e200 s (OverflowError: Numerical result out of range)."""
    car = BENCHMARKS / "car-linear"
    domain = edited(tmp_path, car / "domain.pddl", "(>= (v) 100)", "(>= (* (d) (v)) 1e300)")
    plan = tmp_path / "plan.txt"
    plan.write_text("0: (accelerate)\n1e200: (decelerate)\n")
    status, out, err = run("validate", domain, car / "p01.pddl", plan)
    assert status == 1 and "Traceback" not in err, err
    assert "Plan invalid" in out


@pytest.mark.parametrize("power, acceleration", [("(^ (v) 999)", "0"), ("(^ (v) (a))", "1e300")])
def test_a_power_of_a_changing_fluent_too_high_for_a_polynomial_gets_a_verdict(
        tmp_path, power, acceleration):
    """A polynomial in time of degree 999 overflowed the stack of the root
    finder (RecursionError); one of degree 1e300 (the exponent a fluent the
    plan changes, which no limit on the files sees) was multiplied out for ever."""
    car = BENCHMARKS / "car-linear"
    domain = edited(tmp_path, car / "domain.pddl", "(>= (v) 100)", f"(>= {power} 100)")
    problem = edited(tmp_path, car / "p01.pddl", "(= a 0)", f"(= a {acceleration})")
    plan = tmp_path / "plan.txt"
    plan.write_text("0: (decelerate)\n1: (decelerate)\n" if acceleration != "0" else
                    "0: (accelerate)\n1: (decelerate)\n")
    done = casplan("validate", domain, problem, plan)
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    assert "Plan invalid" in done.stdout


def test_an_exponent_too_large_from_the_values_of_the_problem_is_an_error(tmp_path):
    """(^ (v) (up_limit)) with up_limit = 1e300: as (^ (v) 1e300) in a file,
    refused (the planner's polynomials multiplied it out for ever)."""
    car = BENCHMARKS / "car-linear"
    domain = edited(tmp_path, car / "domain.pddl", "(>= (v) 100)", "(>= (^ (v) (up_limit)) 100)")
    problem = edited(tmp_path, car / "p01.pddl", "(= (up_limit) 1)", "(= (up_limit) 1e300)")
    refused(("plan", domain, problem), "'(^ (v) (up_limit))' has the exponent 1e+300 with the "
            "values of the problem: casplan takes exponents from -1000 to 1000",
            location=f"{problem}: error:")


@pytest.mark.slow
def test_a_flow_that_blows_up_in_finite_time_is_given_up(tmp_path):
    """car-nyx with a thousand times the acceleration: the wind resistance
    v' = -0.1 (v - 50)^2 on v < 50 reaches minus infinity at t = 0.2."""
    car = BENCHMARKS / "car-nyx"
    domain = edited(tmp_path, car / "domain.pddl", "(increase (a) 1))", "(increase (a) 1e6))")
    status, out, _ = run("validate", domain, car / "p01.pddl",
                         SHARED_PLANS / "car-nyx" / "p01.upstream.plan", limit=60)
    assert status == 1 and "Plan invalid" in out


# ---------------------------------------------------------------- file names

@pytest.mark.parametrize("name", ["plan(1).txt", "plan\nwith a newline.txt"])
def test_a_plan_path_is_a_path_whatever_it_holds(tmp_path, name):
    plan = tmp_path / name
    plan.write_text("0.0: (generate gen) [1000]\n0.0: (refuel gen tank1) [10]\n")
    assert run("validate", DOMAIN, P02, plan)[0] == 0


def test_missing_and_empty_plan_paths_are_errors_naming_them():
    refused(("validate", DOMAIN, P02, " "), "cannot read the plan", location="' ': error:")
    refused(("validate", DOMAIN, P02, ""), "error: the name of the plan is empty")
    refused(("check", "", P02), "error: the name of the domain is empty")
    refused(("check", DOMAIN, ""), "error: the name of the problem is empty")


def test_an_object_named_with_a_bracket_survives_its_printed_plan(tmp_path):
    problem = edited(tmp_path, P02, "tank1 tank2 - tank", "tank]1 - tank")
    problem.write_text(problem.read_text().replace("(available tank1)", "(available tank]1)")
                       .replace("(available tank2)", "").replace("980", "990"))
    plan = tmp_path / "plan.txt"
    status, out, _ = run("plan", DOMAIN, problem, "-o", plan)
    assert status == 0 and "(refuel gen tank]1)" in out
    assert run("validate", DOMAIN, problem, plan)[0] == 0


# ---------------------------------------------------------------- -o

def test_with_no_plan_the_output_file_is_left_as_it_was_and_the_user_is_told(tmp_path):
    plan = tmp_path / "plan.txt"
    plan.write_text("an old plan\n")
    status, _, err = run("plan", "--max-steps", 1, DOMAIN, P02, "-o", plan)
    assert status == 1 and plan.read_text() == "an old plan\n"
    assert f"nothing was written to {plan} (it keeps what it held before)" in err
    fresh = tmp_path / "fresh.txt"
    status, _, err = run("plan", "--max-steps", 1, DOMAIN, P02, "-o", fresh)
    assert status == 1 and not fresh.exists() and "nothing was written" in err


def test_a_plan_replaces_the_output_file_whole_and_keeps_its_permissions(tmp_path):
    plan = tmp_path / "plan.txt"
    plan.write_text("an old plan\n")
    plan.chmod(0o640)
    status, out, _ = run("plan", DOMAIN, P02, "-o", plan)
    assert status == 0 and plan.read_text() == out
    assert plan.stat().st_mode & 0o777 == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.txt"]     # no temporary left


# ---------------------------------------------------------------- limits

def _casplan(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "casplan", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.fixture(scope="module")
def two_thousand_tanks(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("tanks") / "tanks2000.pddl"
    path.write_text(many_tanks(2000))
    return path


def test_the_time_limit_covers_reading_and_grounding(two_thousand_tanks):
    """The limit ends the run before its first horizon is solved (no horizon
    ends with or without a plan): reading, encoding and grounding two
    thousand tanks take longer than 0.5 s."""
    run_ = _casplan("plan", "--time-limit", 0.5, DOMAIN, two_thousand_tanks)
    _, err = run_.communicate(timeout=60)
    assert run_.returncode == 1 and "casplan: time limit reached" in err, err
    assert "Traceback" not in err and ": no plan" not in err and ": plan" not in err, err


def test_stats_of_two_thousand_tanks_stay_readable(two_thousand_tanks):
    """--stats names the first contributions of a kind and counts the rest."""
    done = subprocess.run([sys.executable, "-m", "casplan", "plan", "--stats", "--max-steps", "1",
                           DOMAIN, two_thousand_tanks], capture_output=True, text=True, timeout=120)
    line = next(x for x in done.stderr.splitlines() if x.startswith("casplan: contributions:"))
    assert line.startswith("casplan: contributions: constant (2001): ") and \
        line.endswith("; and 1991 more") and len(line) < 1000, line


def test_the_memory_limit_ends_a_run_cleanly(two_thousand_tanks):
    run_ = _casplan("plan", "--memory-limit", 80, DOMAIN, two_thousand_tanks)
    _, err = run_.communicate(timeout=120)
    assert run_.returncode == 1 and "casplan: memory limit of 80 MB reached" in err, err


def test_ctrl_c_ends_a_run_inside_clingo_at_once(two_thousand_tanks):
    run_ = _casplan("plan", DOMAIN, two_thousand_tanks)
    time.sleep(3)
    run_.send_signal(signal.SIGINT)
    _, err = run_.communicate(timeout=30)      # a guard: the run alone takes minutes
    assert run_.returncode == 130 and err.endswith("casplan: interrupted\n"), err


@pytest.mark.slow
def test_a_thousand_tanks_plan_ends_within_its_time_limit(tmp_path):
    problem = tmp_path / "tanks1000.pddl"
    problem.write_text(many_tanks(1000))
    done = subprocess.run([sys.executable, "-m", "casplan", "plan", "--time-limit", "10",
                           DOMAIN, problem], capture_output=True, text=True, timeout=60)
    assert "Traceback" not in done.stderr
    assert (done.returncode, "casplan: time limit reached" in done.stderr) in ((0, False), (1, True))
