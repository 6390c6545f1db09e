"""Closed-form flows against a numerical integration of the same ODE system."""
from fractions import Fraction

import pytest

from casplan.task.dynamics import closed_form, evaluate_poly, total_rates
from casplan.expr import Fluent, Num, Op, evaluate, num

from tests.helpers import integrate, task_of

A, V, D, P, F = (Fluent(n) for n in ("a", "v", "d", "ptime", "fuel"))


def check_against_integration(rates, start, duration):
    flows = closed_form(rates)
    assert flows is not None
    exact = {f: evaluate(evaluate_poly(p, num(duration)), {k: float(v) for k, v in start.items()})
             for f, p in flows.items()}
    numeric = integrate(rates, start, duration)
    for f in flows:
        assert exact[f] == pytest.approx(numeric[f], rel=1e-9, abs=1e-9)
    return flows


def test_car_chain_a_to_v_to_d_is_exact():
    rates = {V: A, D: V}
    flows = check_against_integration(rates, {A: 2, V: 3, D: 1}, 2.5)
    assert len(flows[D]) == 3                      # d is quadratic in t


def test_nonlinear_generator_refuel_is_cubic():
    # refuel: ptime' = 1, fuel' = 0.1 * ptime^2 (and -1 from the generator)
    rates = {P: num(1), F: Op("+", (Op("*", (Num(Fraction(1, 10)), Op("^", (P, num(2))))), num(-1)))}
    flows = check_against_integration(rates, {P: 0, F: 500}, 11)
    assert len(flows[F]) == 4


def test_drag_feeds_back_and_has_no_closed_form():
    drag = {V: Op("-", (A, Op("*", (Num(Fraction(1, 10)), Op("^", (V, num(2)))))))}
    assert closed_form(drag) is None


def test_division_by_a_changing_fluent_has_no_closed_form():
    assert closed_form({D: Op("/", (num(1), V)), V: num(1)}) is None
    assert closed_form({D: Op("/", (V, A))}) is not None       # a is constant in the step


@pytest.mark.shared
def test_flows_of_the_benchmark_car():
    task = task_of("car-linear")
    moving = task.processes[0]
    rates = total_rates(moving.rates)
    flows = closed_form(rates)
    assert set(flows) == {Fluent("v"), Fluent("d"), Fluent("running_time")}
