"""clingo-lpx's bound propagation only prunes: with it and without it, each
horizon of an encoding has an answer set or has none alike, so a "no plan"
found with it is one without it too."""
import pytest

from casplan.encode.facts import encode
from casplan.solve.lpx import THEORY_OPTIONS, IncrementalSolver
from casplan.task import load_task
from tests.corpus import BENCHMARKS, SHARED

# problems whose first answer set needs a few horizons, the tight one with many
# interchangeable tanks, where the propagation prunes most
PROBLEMS = [SHARED / "scaled-tight" / "generator-linear" / "p15.pddl",
            BENCHMARKS / "generator-linear" / "p03.pddl",
            BENCHMARKS / "car-linear" / "p02.pddl",
            BENCHMARKS / "coop-robots" / "p01.pddl"]
MAX_HORIZON = 6


def outcomes(encoding, theory_options) -> list[str]:
    """'sat' or 'unsat' at each horizon up to the first answer set."""
    solver = IncrementalSolver(encoding, theory_options=theory_options)
    found = []
    for horizon in range(MAX_HORIZON):
        solver.extend(horizon)
        status = solver.solve(60)[0]
        assert status != "timeout"
        found.append(status)
        if status == "sat":
            break
    return found


@pytest.mark.shared
@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_bound_propagation_keeps_every_answer(problem):
    if not problem.exists():
        pytest.skip(f"{problem} is absent")
    encoding = encode(load_task(problem.parent / "domain.pddl", problem))
    assert outcomes(encoding, THEORY_OPTIONS) == outcomes(encoding, ())


@pytest.mark.shared
def test_bound_propagation_is_on():
    """clingo-lpx's own ``configure`` ignores the option (casplan/solve/lpx.py):
    with it on, the tight problem's search meets fewer conflicts."""
    problem = PROBLEMS[0]
    if not problem.exists():
        pytest.skip(f"{problem} is absent")
    encoding = encode(load_task(problem.parent / "domain.pddl", problem))
    conflicts = []
    for options in (THEORY_OPTIONS, ()):
        solver = IncrementalSolver(encoding, theory_options=options)
        solver.extend(3)
        assert solver.solve(60)[0] == "sat"
        conflicts.append(solver.statistics()["conflicts"])
    assert conflicts[0] < conflicts[1]
