"""Non-linear conditions, effects and duration bounds (derived values,
casplan/encode/derived.py): small hand-made tasks planned by ``casplan plan``
and checked again by ``casplan validate`` from the printed file."""
from pathlib import Path

import pytest

from tests.test_planner_linear import casplan

DATA = Path(__file__).parent / "data" / "nonlinear-expressions"


def plan_and_validate(tmp_path, name: str) -> tuple[str, str]:
    """The printed plan of task ``name`` and the planner's progress lines,
    after ``casplan validate`` accepted the plan file."""
    domain, problem = DATA / f"{name}-domain.pddl", DATA / f"{name}-problem.pddl"
    out = tmp_path / "plan.txt"
    done = casplan("plan", domain, problem, out)
    assert done.returncode == 0, done.stderr
    checked = casplan("validate", domain, problem, out)
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout
    return out.read_text(), done.stderr


def times(text: str, action: str) -> list[float]:
    return [float(line.split(":")[0]) for line in text.splitlines() if f"({action}" in line]


def test_polynomial_precondition_decided_by_the_theory(tmp_path):
    """catch: within 0.5 of (5, 3) from y = 2.6, moving at 2 from 0: x in
    [4.7, 5.3], so the catch comes between 2.35 and 2.65 after the start."""
    text, _ = plan_and_validate(tmp_path, "catch")
    (go,), (catch,) = times(text, "go"), times(text, "catch")
    assert 2.35 - 1e-6 <= catch - go <= 2.65 + 1e-6


def test_quotients_of_changing_fluents_in_a_precondition(tmp_path):
    """ratio: a/b <= 1/2 and 24/(a+b) <= 1.4 hold for a in [5.14, 6] only."""
    text, _ = plan_and_validate(tmp_path, "ratio")
    (begin,), (valve,) = times(text, "begin-drain"), times(text, "open-valve")
    assert 4 - 1e-6 <= valve - begin <= 10 - 24 / 1.4 + 12 + 1e-6


def test_square_root_and_sine_decided_numerically(tmp_path):
    """root: sqrt(level) >= 2 and sin(clock) >= 1/2: between pi/3 and 2."""
    text, _ = plan_and_validate(tmp_path, "root")
    (begin,), (light,) = times(text, "begin-run"), times(text, "light")
    assert 3.14159 / 3 - 1e-4 <= light - begin <= 2 + 1e-4


def test_event_condition_crossed_inside_a_step_needs_the_nonlinear_effect(tmp_path):
    """crossing: driving from -3 to 4 crosses x^2 <= 1 inside the step (false
    at both ends): the validator finds the crash there, the planner rejects
    that candidate, and the only plan jumps (x := x*x/3) first."""
    text, progress = plan_and_validate(tmp_path, "crossing")
    assert "rejected" in progress
    (jump,), (go,) = times(text, "jump"), times(text, "go")
    assert jump < go


def test_invariant_false_inside_a_step_gets_a_checkpoint(tmp_path):
    """invariant: x^2 >= 1 holds at both ends of the drive from -3 and fails
    inside it: the validator says where, and the plan jumps first."""
    text, progress = plan_and_validate(tmp_path, "invariant")
    assert "rejected (invariant: the global invariant (>= (* (x) (x)) 1)" in progress
    (jump,), (go,) = times(text, "jump"), times(text, "go")
    assert jump < go


def test_nonlinear_duration_bound_and_duration_in_an_effect(tmp_path):
    """pour: at most level^2/4 = 9 long, and total += ?duration must reach 8.5."""
    text, _ = plan_and_validate(tmp_path, "pour")
    (line,) = text.splitlines()
    assert 8.5 - 1e-6 <= float(line.split("[")[1].rstrip("]")) <= 9 + 1e-6


@pytest.mark.shared
@pytest.mark.parametrize("folder, problem", [("intercept", "p01"), ("drive", "p01"),
                                             ("tanks-torricelli", "p01")])
def test_benchmarks_once_refused_plan_and_validate(tmp_path, folder, problem):
    from tests.corpus import BENCHMARKS
    domain, task = BENCHMARKS / folder / "domain.pddl", BENCHMARKS / folder / f"{problem}.pddl"
    out = tmp_path / "plan.txt"
    done = casplan("plan", domain, task, out)
    assert done.returncode == 0, done.stderr
    checked = casplan("validate", domain, task, out)
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout


def test_check_lists_every_refused_construct_at_its_place(tmp_path):
    """Three constructs the encoding refuses, in two actions and the goal: all
    three are errors of ``casplan check`` at once (exit status 2)."""
    domain = tmp_path / "domain.pddl"
    domain.write_text((DATA / "pour-domain.pddl").read_text().replace(
        "(at start (done))", "(at start (done)) (at start (increase (level) ?duration))")
        .replace("(:durative-action pour", """(:action tilt
    :parameters ()
    :precondition (>= (^ (level) 1.5) 2)
    :effect (done))
  (:durative-action pour"""))
    problem = tmp_path / "problem.pddl"
    problem.write_text((DATA / "pour-problem.pddl").read_text().replace(
        "(>= (total) 8.5)", "(>= (^ (total) 0.25) 8.5)"))
    done = casplan("check", domain, problem)
    assert done.returncode == 2
    errors = [line for line in done.stderr.splitlines() if ": error: " in line]
    assert len(errors) == 3, done.stderr
    assert errors[0].startswith(f"{domain}:8:3: error: the comparison") and "1.5" in errors[0]
    assert errors[1].startswith(f"{domain}:12:3: error: the effect (increase (level) ?duration)")
    assert "only at-end effects" in errors[1]
    assert errors[2].startswith(f"{problem}: error: the comparison") and "0.25" in errors[2]


def test_rate_read_of_a_fluent_that_many_sources_change(tmp_path):
    """heaters: the melt's rate reads the temperature, which seven heaters
    change: one switched context (casplan/encode/flows.py) instead of 2^7."""
    text, _ = plan_and_validate(tmp_path, "heaters")
    assert times(text, "finish") and times(text, "switch-on")
