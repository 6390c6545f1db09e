"""solve/numeric.py: the numerical solver of the residual systems that are not
linear (polynomials, calls of sin, cos, exp), on systems built by hand."""
import math
from fractions import Fraction

import pytest

from casplan.solve import numeric
from casplan.solve import polynomial as P
from casplan.solve.system import EQ, GE, LE, System


def test_numeric_solution_is_strictly_inside_its_bounds():
    """Inequalities hold without any violation (a fuel level of -1e-10 at the
    bottom of its curve is a root the validator finds); y = x^2 is computed
    forward from x."""
    x, y = P.variable("x"), P.variable("y")
    constraints = [(P.add(y, P.mul(x, x), Fraction(-1)), EQ, 1, "y"),
                   (P.add(y, P.constant(-2)), GE, 2, None), (P.add(y, P.constant(-3)), LE, 4, None)]
    found = numeric.solve(constraints, {"x": Fraction(1)})
    assert found is not None and 2 <= float(found["x"]) ** 2 <= 3


def test_numeric_solver_evaluates_calls():
    """u = t; w = sin(u); w = 0.5 with t in [0, 1]: t = pi/6. A call is not
    linear, so the residual never goes to the linear solver."""
    system = System()
    system.add(P.add(P.variable("u"), P.variable("t"), -1), EQ, 1, "u")
    system.add(P.add(P.variable("w"), P.call("sin", "u"), -1), EQ, 2, "w")
    system.add(P.add(P.variable("w"), P.constant("0.5"), -1), EQ, 4)
    system.add(P.variable("t"), GE, 8)
    system.add(P.add(P.constant(1), P.variable("t"), -1), GE, 16)
    residual = system.reduce()
    assert not residual.linear
    found = numeric.solve(residual.constraints, {"t": 0})
    assert float(found["t"]) == pytest.approx(math.pi / 6, abs=1e-8)
    assert float(found["call(sin,u)"]) == pytest.approx(0.5, abs=1e-8)


def test_margin_fits_between_close_bounds():
    """y = t^3 with y = 4 and the bounds 3.99991 <= y <= 4.0001 beside it (a
    discretised flow meeting a bound at a process switch: the bound with its
    slack, demand - supply >= -1e-4, and its exact form in the next step, <= 0,
    leave 1e-4 of room, as in planetary-lander): aimed 1e-3 * 4 inside, the
    bounds would pull the method off y = 4; the margin shrinks to fit."""
    y, t = P.variable("y"), P.variable("t")
    system = System()
    system.add(P.add(y, P.power(t, 3), -1), EQ, 1, "y")
    for bound, op in (("4", GE), ("4", LE), ("4.0001", LE), ("3.99991", GE)):
        system.add(P.add(y, P.constant(bound), -1), op, 2)
    found = numeric.solve(system.reduce().constraints, {"t": 1}, margin=1e-3)
    assert found is not None
    assert float(found["t"]) == pytest.approx(4 ** (1 / 3), abs=1e-8)
