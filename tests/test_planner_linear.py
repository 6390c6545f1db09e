"""`casplan plan` end to end on small instances of the linear benchmark folders;
every plan is checked again with casplan's validator, from its printed text."""
import json
import re
import shutil
import time

import pytest

from casplan.encode.facts import encode
from casplan.planner import PlannerOptions, plan
from casplan.solve.lpx import IncrementalSolver
from casplan.task import load_task
from casplan.validate import validate
from tests.corpus import BENCHMARKS, SCALED
from tests.helpers import assert_valid, casplan, generator_task, solve


@pytest.mark.parametrize("folder,problem", [
    ("generator-linear", "p01"), ("generator-linear", "p04"), ("generator-linear-dino", "p02"),
    ("solar-rover", "p01"), ("baxter", "p01"), ("sleeping-beauty", "p01"), ("sleeping-beauty", "p02"),
    ("solar-rover-enhsp", "p01"),      # an event with a disjunctive condition
])
@pytest.mark.shared
def test_plans_are_valid(folder, problem):
    assert_valid(*solve(folder, problem))


@pytest.mark.parametrize("variant", ["basic", "heur", "estim"])
@pytest.mark.shared
def test_every_variant_plans(variant):
    assert_valid(*solve("generator-linear", "p03", variant=variant))


@pytest.mark.shared
def test_generate_and_test_solver():
    task, result = solve("generator-linear", "p02", solver="ezcsp")
    assert_valid(task, result)


@pytest.mark.shared
def test_fixed_mode_solves_one_horizon_for_plans_up_to_it():
    task, result = solve("generator-linear", "p02", steps=6)
    assert_valid(task, result)
    assert [p.steps for p in result.progress] == [6]
    assert solve("generator-linear", "p02", steps=2)[1].message == "no plan with at most 2 steps"


@pytest.mark.shared
def test_horizons_growing_by_several_steps():
    task, result = solve("generator-linear", "p08", step=3)
    assert_valid(task, result)
    assert [p.steps for p in result.progress] == [1, 4]


def test_hand_built_task():
    task = generator_task(fuel=940)
    result = plan(task, PlannerOptions(time_limit=30))
    assert result.status == "plan" and validate(task, result.plan, 0.01).valid
    assert len(result.plan.steps) == 4           # generate and all three refuels


@pytest.mark.parametrize("folder", ["generator-linear-enhsp", "generator-linear-patty",
                                    "generator-linear-processes-nyx"])
@pytest.mark.shared
def test_folders_without_a_plan_under_val_semantics(folder):
    """These need the fuel to last exactly (1000 - 20N + 20N): with VAL's plan end
    (the last action) and its 1e-4 slack on event conditions no plan exists; the
    planner says so within its bound, and where a plan that ends by waiting for
    the generator would reach the goal, it says that too."""
    task, result = solve(folder, "p01", max_steps=6)
    assert result.status == "bound" and result.message.startswith("no plan with at most 6 steps")
    waiting = "the goal is reached only by waiting after the last happening" in result.message
    assert waiting == (folder == "generator-linear-enhsp")


@pytest.mark.shared
def test_no_plan_at_the_default_bound_is_explained_within_the_planning_limit():
    """At the default bound of 40 steps, whether waiting would reach the goal is
    a search of its own, which could take far longer than the planning: it is
    bounded by what the planning took, so the answer is "no plan", not a timeout."""
    task, result = solve("generator-linear-patty", "p01")
    assert result.status == "bound" and result.message == "no plan with at most 40 steps"


@pytest.mark.slow
def test_scaled_generator_32_tanks():
    assert_valid(*solve("generator-linear", "p32", root=SCALED))


@pytest.mark.shared
def test_no_plan_within_the_default_bound(tmp_path):
    folder = BENCHMARKS / "generator-linear"
    problem = tmp_path / "p01.pddl"
    # a refuel adds 10 net over its 10 units of time, more than a capacity of 5 allows
    text = re.sub(r"\(capacity gen\)\s+1000", "(capacity gen) 5", (folder / "p01.pddl").read_text())
    assert "(capacity gen) 5" in text
    problem.write_text(text)
    # the default bound, within a time limit far above what it takes (copies of
    # `generate` may overlap, and each further copy widens the search)
    done = casplan("plan", folder / "domain.pddl", problem, "--time-limit", 60)
    assert done.returncode == 1
    assert "no plan with at most 40 steps" in done.stderr and done.stdout == ""


@pytest.mark.shared
def test_command_line(tmp_path):
    folder = BENCHMARKS / "generator-linear"
    out = tmp_path / "plan.txt"
    done = casplan("plan", folder / "domain.pddl", folder / "p02.pddl", "-o", out, "--stats")
    assert done.returncode == 0 and out.read_text() == done.stdout
    assert done.stdout.startswith("0.000: (generate gen) [1000.000]")
    assert "3 steps" in done.stderr and "times" in done.stderr
    left_out = re.search(r"casplan: encoding: (\d+) statements of base.lp left out", done.stderr)
    assert left_out and int(left_out.group(1)) > 0       # no events, TILs, numeric effects
    done = casplan("validate", folder / "domain.pddl", folder / "p02.pddl", out, "-t", "0.01")
    assert done.returncode == 0, done.stdout
    done = casplan("plan", folder / "domain.pddl", folder / "p02.pddl", "--json")
    assert json.loads(done.stdout)["status"] == "plan"
    assert json.loads(done.stdout)["left_out_statements"] == int(left_out.group(1))


@pytest.mark.shared
def test_output_never_overwrites_an_input(tmp_path):
    folder = tmp_path / "g"
    shutil.copytree(BENCHMARKS / "generator-linear", folder)
    done = casplan("plan", folder / "domain.pddl", folder / "p01.pddl", "-o", folder / "p01.pddl")
    assert done.returncode == 2 and "refusing to overwrite" in done.stderr
    assert "generator" in (folder / "p01.pddl").read_text()


@pytest.mark.shared
def test_unsupported_task_is_a_one_line_error():
    folder = BENCHMARKS / "car-linear"
    done = casplan("plan", folder / "domain.pddl", folder / "p01.pddl", "--solver", "ezcsp")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "non-linear change" in done.stderr


@pytest.mark.shared
def test_encode_command():
    folder = BENCHMARKS / "generator-linear"
    done = casplan("encode", folder / "domain.pddl", folder / "p01.pddl", "--steps", 3)
    assert done.returncode == 0 and "#program base." in done.stdout and "&sum{" in done.stdout
    done = casplan("encode", folder / "domain.pddl", folder / "p01.pddl", "--steps", 3, "--format", "ezcsp")
    assert done.returncode == 0 and "cspdomain(r)." in done.stdout and "required(" in done.stdout


@pytest.mark.parametrize("options", [dict(steps=0), dict(max_steps=-1), dict(step=0),
                                     dict(time_limit=float("nan")), dict(tolerance=0),
                                     dict(variant="fast"), dict(solver="z3")])
def test_the_python_api_refuses_options_that_plan_nothing(options):
    with pytest.raises(ValueError, match="PlannerOptions"):
        PlannerOptions(**options)


@pytest.mark.shared
def test_time_limit_stops_grounding_a_large_horizon():
    """clingo cannot stop inside a grounding, so the solver stops between steps
    once the deadline has passed (utc2 p20 at 30 steps grounds for minutes)."""
    task = load_task(BENCHMARKS / "utc2" / "domain.pddl", BENCHMARKS / "utc2" / "p20.pddl")
    result = plan(task, PlannerOptions(steps=30, time_limit=0.5))
    assert result.status == "timeout" and result.progress[-1].outcome == "timeout"
    solver = IncrementalSolver(encode(generator_task()))
    solver.extend(29, deadline=time.perf_counter())       # steps 0..29, past the deadline
    assert solver.horizon == -1                          # not one of them grounded
    solver.extend(2)
    assert solver.horizon == 2
