"""planetary-lander: a process switch where a discretised flow meets a bound.

Charging (soc' = (supply - demand) * rate * (100 - soc)) is discretised and
supply crosses demand at the end of a step: the condition's bound with its
slack (demand - supply >= -1e-4) and its exact form in the next step (<= 0)
leave the numerical solver 1e-4 of room, less than its relative margin."""
import pytest

from casplan.solve import numeric
from casplan.solve import polynomial as P
from casplan.solve.system import EQ, GE, LE, System
from tests.test_planner_linear import assert_valid, solve


def test_margin_fits_between_close_bounds():
    """y = t^3 with y = 4 and the bounds 3.99991 <= y <= 4.0001 beside it:
    aimed 1e-3 * 4 inside, the bounds pulled the method off y = 4."""
    y, t = P.variable("y"), P.variable("t")
    system = System()
    system.add(P.add(y, P.power(t, 3), -1), EQ, 1, "y")
    for bound, op in (("4", GE), ("4", LE), ("4.0001", LE), ("3.99991", GE)):
        system.add(P.add(y, P.constant(bound), -1), op, 2)
    found = numeric.solve(system.reduce().constraints, {"t": 1}, margin=1e-3)
    assert found is not None
    assert float(found["t"]) == pytest.approx(4 ** (1 / 3), abs=1e-8)


@pytest.mark.slow
def test_plans():
    """10 steps: the supply crossing the demand, two nightfalls, a daybreak
    and the six snap actions each end one."""
    task, result = solve("planetary-lander", "p01")
    assert_valid(task, result)
    assert result.steps == 10
