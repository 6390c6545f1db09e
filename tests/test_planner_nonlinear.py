"""Non-linear change through the planner: closed-form flows, the Z3 theory and
its nogoods, the expansion at instants inside a step, discretised flows;
end-to-end runs on small instances of the non-linear benchmark folders, every
plan checked again by casplan's validator from its printed text. (The solvers'
own unit tests: test_solve_numeric.py, test_solve_z3check.py, test_solve_system.py.)"""
import re

import pytest

from casplan.encode.facts import Options, encode
from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from tests.corpus import BENCHMARKS
from tests.helpers import assert_valid, casplan, solve

DIP_DOMAIN = """(define (domain dip)
(:requirements :fluents :durative-actions :time :negative-preconditions)
(:predicates (running) (ok) (ready) (boosted) (done))
(:functions (x) (c))
(:durative-action wait :parameters () :duration (= ?duration 10)
 :condition (at start (not (running)))
 :effect (and (at start (running)) (at end (not (running))) (at end (done))))
(:process drift :parameters () :precondition (running)
 :effect (and (increase (c) (* #t 1)) (increase (x) (* #t (- (* 2 (c)) 10)))))
(:event alarm :parameters () :precondition (and (running) (ok) (<= (x) 0))
 :effect (not (ok)))
(:action prepare :parameters () :precondition (and) :effect (ready))
(:action boost :parameters () :precondition (and (ready) (not (boosted)))
 :effect (and (boosted) (increase (x) 10))))
"""
DIP_PROBLEM = """(define (problem dip1) (:domain dip)
(:init (ok) (= (x) 20) (= (c) 0))
(:goal (and (done) (ok))))
"""

COAST_DOMAIN = """(define (domain coast)
(:requirements :fluents :time)
(:predicates (moving) (stopped))
(:functions (d) (v))
(:process coasting :parameters () :precondition (moving)
 :effect (and (increase (d) (* #t (v))) (decrease (v) (* #t (* 0.1 (^ (v) 2))))))
(:action stop :parameters () :precondition (and (moving) (>= (d) 10))
 :effect (and (not (moving)) (stopped))))
"""
COAST_PROBLEM = """(define (problem coast1) (:domain coast)
(:init (moving) (= (d) 0) (= (v) 5))
(:goal (stopped)))
"""


def write(tmp_path, domain, problem):
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    return load_task(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def nogoods(result) -> int:
    return result.progress[-1].stats["z3 nogoods"]


@pytest.mark.shared
def test_closed_form_encoding_of_the_car():
    """v' = a is linear once estim tracks a; d' = v is the exact polynomial
    d0 + v0*t + a/2*t^2 for the theory: the plan needs no approximation."""
    task, result = solve("car-linear", "p01")
    encoding = encode(task, Options(variant="estim"))
    assert "moving: (v)" in encoding.flows.kinds["linear in tracked fluents"]
    [ctx] = encoding.flows.contexts.values()
    assert str(ctx.fluent) == "(d)" and ctx.exact and len(ctx.poly) == 3
    assert_valid(task, result)
    assert result.flows == "exact"


@pytest.mark.shared
def test_theory_learns_nogoods_when_the_first_answer_is_infeasible(tmp_path):
    """To clingo-lpx a refuel's cubic contribution is free, so the first answer
    refuels all four tanks at once, and with a capacity of 1000 the fuel then
    overflows (890 + 4 * 100/3 - 10): each failed check comes back as a
    nogood until the refuels are spread out."""
    folder = BENCHMARKS / "generator-nonlinear"
    text = (folder / "p04.pddl").read_text().replace("(= (capacity gen)  1600)", "(= (capacity gen) 1000)")
    assert "(capacity gen) 1000" in text
    task = write(tmp_path, (folder / "domain.pddl").read_text(), text)
    result = plan(task, PlannerOptions(time_limit=60))
    assert_valid(task, result)
    assert nogoods(result) > 0


def test_expansion_where_an_event_condition_is_crossed_inside_a_step(tmp_path):
    """x = 20 + t^2 - 10t is 20 at both ends of the 10-unit wait but dips below 0
    in between: the alarm the validator sees at 2.76 becomes a checkpoint. With
    two steps nothing else fits; with three, x is boosted first."""
    task = write(tmp_path, DIP_DOMAIN, DIP_PROBLEM)
    result = plan(task, PlannerOptions(time_limit=30))
    assert_valid(task, result)
    assert result.refinements["checkpoint"] >= 1
    assert "boost" in {s.name for s in result.plan.steps}
    assert any(p.outcome.startswith("rejected") for p in result.progress)


def test_discretised_flow_where_the_rate_depends_on_its_own_fluent(tmp_path):
    """Drag: v' = -0.1 v^2 has no polynomial closed form; the discretised
    flow gives a plan the validator accepts (d reaches 10 at 2(e - 1))."""
    task = write(tmp_path, COAST_DOMAIN, COAST_PROBLEM)
    result = plan(task, PlannerOptions(time_limit=60))
    assert_valid(task, result)
    assert result.flows.startswith("approximate")
    assert result.plan.steps[0].time >= 3.436


@pytest.mark.parametrize("folder,problem", [
    ("car-linear", "p10"), ("generator-nonlinear", "p01"), ("car-linear-enhsp", "p01"),
    ("generator-torricelli", "p01"), ("generator-nonlinear-rate", "p01"),
    ("generator-nonlinear-enhsp", "p07"), ("descent", "p01"),
    ("solar-rover-nonlinear", "p01"),      # charging E' = 0.0025 E^2 from a timed literal on
    ("generator-nonlinear-rate", "p08"),
])
@pytest.mark.shared
def test_plans_are_valid(folder, problem):
    assert_valid(*solve(folder, problem))


@pytest.mark.slow
@pytest.mark.parametrize("problem", ["p06", "p07"])
def test_generator_with_a_rising_refuel_rate(problem):
    """Every tank must be nearly emptied and the fuel dips inside steps: many
    Z3 refutations and expansions at checkpoints (5-15 s)."""
    assert_valid(*solve("generator-nonlinear-rate", problem))


@pytest.mark.shared
def test_generator_events_with_ptime_initialised(tmp_path):
    """generator-events as SMTPlan+ reads it (ptime starts at 0): the tank
    empties at a cube root, an event at an irrational time."""
    folder = BENCHMARKS / "generator-events"
    text = (folder / "p02.pddl").read_text()
    tanks = re.findall(r"\(= \(fuelInTank (\w+)\)", text)
    text = text.replace("(:init", "(:init " + " ".join(f"(= (ptime {t}) 0)" for t in tanks), 1)
    task = write(tmp_path, (folder / "domain.pddl").read_text(), text)
    assert_valid(task, plan(task, PlannerOptions(time_limit=60)))


@pytest.mark.parametrize("folder", ["generator-events", "car-linear-patty", "linear-race",
                                    "generator-nonlinear-enhsp"])
@pytest.mark.shared
def test_folders_without_a_plan_under_val_semantics(folder):
    """generator-events reads (ptime ?t), which its problems never initialise;
    in car-linear-patty and linear-race, VAL's slack makes (< (a) 0) true at
    a = 0, so the idle event fires when the engine starts and, its effect
    keeping its condition true, would fire twice; in generator-nonlinear-enhsp
    p01-p06 the goal (generator_running = 1000) is reached only while waiting
    after the last action: every tank is needed before that, and turn_on
    happens once."""
    task, result = solve(folder, "p01", max_steps=6)
    assert result.status == "bound"
    assert result.message.startswith("no plan with at most 6 steps"), result.message


@pytest.mark.shared
def test_no_plan_is_not_claimed_where_the_theory_skipped_assignments():
    """hvac's temperature follows temp' = air_flow (temp_sa - temp): a closed
    form with exprel, which bounds refute up to horizon 3 but on which the
    numerical method fails at horizon 4 and proves nothing; the answer must
    not say that 4 steps have no plan."""
    folder = BENCHMARKS / "hvac"
    done = casplan("plan", folder / "domain.pddl", folder / "p01.pddl", "--semantics", "exact",
                   "--max-steps", "4")
    assert done.returncode == 1
    assert "casplan: no plan found with at most 4 steps (on the horizon of 4 steps " in done.stderr
    assert "so a plan there is not ruled out" in done.stderr


@pytest.mark.shared
@pytest.mark.parametrize("folder", ["hvac", "hvac-patty"])
def test_bounds_prove_that_three_steps_cannot_warm_the_room(folder):
    """p01's room starts at 15 and must be at 18 or more at time 10, while the
    supply air starts at 10 and rises by one degree per action: in continuous
    time the room moves towards the supply air and never passes it, so a plan
    needs 10 happenings or more. With a change's terms bounded together (the
    lag's shape times the distance to the supply air), bounds refute every
    assignment of 3 steps, and the answer says so without reservation."""
    folder = BENCHMARKS / folder
    done = casplan("plan", folder / "domain.pddl", folder / "p01.pddl", "--semantics", "exact",
                   "--max-steps", "3")
    assert done.returncode == 1
    assert done.stderr.rstrip().endswith("casplan: no plan with at most 3 steps"), done.stderr


@pytest.mark.slow
@pytest.mark.shared
def test_convoys_under_exact_semantics_with_proven_nogoods(tmp_path):
    """convoys p03: the convoys roll at speed / traffic^2, constant within a
    step but a division by discrete fluents: an integral, not a polynomial.
    Its conflicts go to Z3 and are kept; skipped as unproven, they left the
    search to rediscover them and it ran out of time."""
    folder, out = BENCHMARKS / "convoys", tmp_path / "plan.txt"
    domain, problem = folder / "domain.pddl", folder / "p03.pddl"
    done = casplan("plan", domain, problem, "--semantics", "exact", "--time-limit", "60",
                   "--stats", "-o", out)
    assert done.returncode == 0, done.stderr
    assert "casplan: plan flows: closed form" in done.stderr
    checked = casplan("validate", domain, problem, out, "--semantics", "exact")
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout


@pytest.mark.shared
def test_stats_say_what_was_exact_and_what_the_theory_learned():
    folder = BENCHMARKS / "generator-nonlinear"
    done = casplan("plan", folder / "domain.pddl", folder / "p02.pddl", "--stats")
    assert done.returncode == 0
    lines = [line for line in done.stderr.splitlines() if line.startswith("casplan: ")]
    assert any(line.startswith("casplan: contributions: polynomial (exact)") for line in lines)
    assert any(re.match(r"casplan: refinements: \d+ expansions at checkpoints, \d+ finer "
                        r"discretisations, \d+ candidates forbidden", line) for line in lines)
    assert any(re.match(r"casplan: non-linear theory: \d+ checks, \d+ nogoods learned \(\d+ of "
                        r"them unproven", line) for line in lines)
    assert "casplan: plan flows: exact" in lines


@pytest.mark.slow
def test_car_with_drag():
    assert_valid(*solve("car-nonlinear", "p01"))


@pytest.mark.slow
def test_planetary_lander_plans():
    """10 steps: the supply crossing the demand, two nightfalls, a daybreak
    and the six snap actions each end one (the margin this needs of the
    numerical solver: test_solve_numeric.py)."""
    task, result = solve("planetary-lander", "p01")
    assert_valid(task, result)
    assert result.steps == 10


@pytest.mark.slow
@pytest.mark.shared
def test_zermelo_ship_turns_before_it_sails(tmp_path):
    """zermelo p19: the ship must turn for minutes before sailing on brings it
    closer to its goal; the numerical method finds such turns only from a
    restart with random step durations (test_solve_numeric.py; without, the
    search ran out of 60 s)."""
    folder, out = BENCHMARKS / "zermelo", tmp_path / "plan.txt"
    domain, problem = folder / "domain.pddl", folder / "p19.pddl"
    done = casplan("plan", domain, problem, "--semantics", "exact", "--time-limit", "60", "-o", out)
    assert done.returncode == 0, done.stderr
    checked = casplan("validate", domain, problem, out, "--semantics", "exact")
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout
