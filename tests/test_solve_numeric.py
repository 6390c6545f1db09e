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


def _turning_ship() -> list:
    """A ship heading away from its goal (theta0 = -1.57 rad, 5 m/s) turns at
    0.02 rad/s until tend(1), then sails straight on until tend(2), and must
    end at 500 <= x <= 1000, 3000 <= y <= 3500 (zermelo's shape: the turn's
    position is an integral of the heading's cosine and sine)."""
    v, r, th0 = Fraction(5), Fraction(1, 50), Fraction(-157, 100)
    t1, t2, var = P.variable("tend(1)"), P.variable("tend(2)"), P.variable
    system = System()
    system.add(P.add(var("th"), P.add(P.constant(th0), P.scale(t1, r)), -1), EQ, 1, "th")
    system.add(P.add(var("y1"), P.add(P.scale(P.call("cos", "th"), -v / r),
                                       P.constant(v / r * Fraction(math.cos(th0)))), -1), EQ, 2, "y1")
    system.add(P.add(var("x1"), P.add(P.scale(P.call("sin", "th"), v / r),
                                       P.constant(-v / r * Fraction(math.sin(th0)))), -1), EQ, 4, "x1")
    sailing = P.add(t2, t1, -1)
    system.add(P.add(var("y2"), P.add(var("y1"), P.scale(P.mul(P.call("sin", "th"), sailing), v)), -1),
               EQ, 8, "y2")
    system.add(P.add(var("x2"), P.add(var("x1"), P.scale(P.mul(P.call("cos", "th"), sailing), v)), -1),
               EQ, 16, "x2")
    for expr, op, bound in ((var("y2"), GE, 3000), (var("y2"), LE, 3500), (var("x2"), GE, 500),
                            (var("x2"), LE, 1000), (t1, GE, 0), (sailing, GE, 0)):
        system.add(P.add(expr, P.constant(-bound)), op, 32)
    return system.reduce().constraints


def test_random_step_durations_leave_the_shortest_steps_behind():
    """From the linear solution (every step at its shortest), turning makes
    things worse before it makes them better, and no descent leaves that
    local minimum; one of three restarts with random step durations finds a
    turn that ends heading for the goal (the planner tries one per failed
    check: ``numeric.RESTARTS``)."""
    constraints, start = _turning_ship(), {"tend(1)": Fraction(0), "tend(2)": Fraction(0)}
    assert numeric.solve(constraints, start, restarts=0) is None
    found = numeric.solve(constraints, start, restarts=3)
    assert found is not None
    values = {k: float(v) for k, v in found.items()}
    assert 500 <= values["x2"] <= 1000 and 3000 <= values["y2"] <= 3500
    assert 0 <= values["tend(1)"] <= values["tend(2)"]
    assert numeric.solve(constraints, start, restarts=3) == found   # the seed is fixed: a run repeats


def test_opposite_inequalities_are_solved_as_one_equality():
    """x^2 - 2 >= 0 and x^2 - 2 <= 0 (and the same bound written negated,
    2 - x^2 >= 0): aimed at margins inside each, they would pull apart; as
    one equality, x = sqrt(2)."""
    x2 = P.add(P.mul(P.variable("x"), P.variable("x")), P.constant(-2))
    for pair in ([(x2, GE, 1, None), (x2, LE, 2, None)],
                 [(x2, GE, 1, None), (P.scale(x2, Fraction(-1)), GE, 2, None)]):
        found = numeric.solve(pair, {"x": Fraction(1)}, margin=1e-3)
        assert found is not None and float(found["x"]) == pytest.approx(math.sqrt(2), abs=1e-8)
