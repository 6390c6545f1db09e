"""The Python API at the top level: casplan.load_task, casplan.plan_task and
casplan.validate_plan, imported on first use; plans that iterate, count and print
their exact times (on the project's own tank fixture)."""
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import casplan
from casplan.plan import Plan, PlanStep
from casplan.validate import read_plan

TANK = Path(__file__).parent / "data" / "tank"


def test_load_plan_validate_from_the_top_level():
    task = casplan.load_task(TANK / "domain.pddl", TANK / "problem.pddl")
    result = casplan.plan_task(task, max_steps=6)
    assert result.status == "plan" and len(result.plan) == 3
    assert [step.name for step in result.plan] == ["open-valve", "stir", "close-valve"]
    assert casplan.validate_plan(task, result.plan).valid
    again = read_plan(str(result.plan), task)
    assert [(s.time, s.name, s.duration) for s in again] == [(s.time, s.name, s.duration) for s in result.plan]


def test_importing_casplan_imports_nothing_else():
    done = subprocess.run([sys.executable, "-c", "import sys, casplan; "
                           "print(sorted(m for m in sys.modules if m.startswith('casplan')))"],
                          capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['casplan']"


def test_str_of_a_plan_has_its_exact_times():
    plan = Plan((PlanStep(Fraction(1, 3), "run g", Fraction(5, 8)), PlanStep(Fraction(0), "pour g c1")))
    assert str(plan) == "0: (pour g c1)\n1/3: (run g) [0.625]\n"
    assert [s.name for s in plan] == ["pour g c1", "run g"] and len(plan) == 2


def test_the_package_says_it_is_typed():
    assert (Path(casplan.__file__).parent / "py.typed").exists()
