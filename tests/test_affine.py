"""Flows whose rate is affine in their own fluent (x' = c0 + c1*x, a room that
warms towards its supply air): exprel and exprel2 against exact series, the
closed-form contribution against a numerical integration, their bounds, and
a plan on a small hand-written domain under both semantics, checked again by
the validator from the text that ``casplan plan`` printed."""
import math
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from casplan.expr import INTERNAL, Fluent, Op, evaluate, num
from casplan.solve import interval
from casplan.solve import polynomial as P
from casplan.solve.system import EQ, GE, LE, System
from casplan.task.dynamics import TIME, linear_antiderivative, linear_flows
from casplan.validate.flow import Flow
from tests.helpers import casplan, integrate

DATA = Path(__file__).parent / "data" / "affine"
TEMP, SUPPLY, FAN, OTHER = (Fluent(n) for n in ("temp", "supply", "fan", "other"))
# temp' = fan * (supply - temp)
WARMING = Op("*", (FAN, Op("-", (SUPPLY, TEMP))))


def series(z: Fraction, skip: int) -> Fraction:
    """sum z^k / (k + skip)! to 40 digits: exprel (skip 1), exprel2 (skip 2)."""
    total, term, k = Fraction(0), Fraction(1, math.factorial(skip)), 0
    while k < 3 * abs(z) + 10 or abs(term) > abs(total) * Fraction(1, 10 ** 40):
        total += term
        k += 1
        term = term * z / (k + skip)
    return total


POINTS = [0.0, 5e-324, -1e-300, 1e-17, 3e-9, -3e-9, 0.25, -0.5, 0.999999, -0.999999, 1.0, -1.0,
          1.0000001, -1.0000001, 1.6, 2.5, -2.5, 7.0, -12.0, 30.0, -45.0]


@pytest.mark.parametrize("name, skip", [("exprel", 1), ("exprel2", 2)])
def test_exprel_and_exprel2_are_accurate_to_the_last_bits(name, skip):
    """Near 0, where e^z - 1 - z cancels, and on either side of the switch to it."""
    for z in POINTS:
        exact = series(Fraction(z), skip)
        assert abs(Fraction(INTERNAL[name](z)) - exact) <= exact * Fraction(1, 10 ** 15), z


def test_exprel_and_exprel2_beyond_the_range_of_exp():
    """exp(705) overflows nothing but exp(712) / 712 is still a double."""
    assert INTERNAL["exprel"](712.0) == pytest.approx(math.exp(356) / 712 * math.exp(356), rel=1e-14)
    assert INTERNAL["exprel2"](705.0) == pytest.approx((math.exp(352.5) / 705) ** 2, rel=1e-14)
    assert INTERNAL["exprel2"](-1e300) == pytest.approx(1e-300, rel=1e-14)


@pytest.mark.parametrize("fan", [0.0, 0.5, 4.0])
def test_contribution_in_closed_form_against_integration(fan):
    """temp' = fan * (supply - temp) and a source that reads temp, 3 - 2 temp:
    exact for every fan, 0 (the flow stands still) included."""
    rates = {TEMP: WARMING, OTHER: Op("neg", (OTHER,))}
    start = {TEMP: 15.0, SUPPLY: 24.0, FAN: fan, OTHER: 2.0}
    for rate in (WARMING, Op("-", (num(3), Op("*", (num(2), TEMP)))), Op("+", (TEMP, OTHER))):
        found = linear_antiderivative(rate, rates)
        assert found is not None
        total = integrate({**rates, Fluent("x"): rate}, {**start, Fluent("x"): 0.0}, 3.0,
                          steps=4000)[Fluent("x")]
        assert evaluate(found, {**start, TIME: 3.0}) == pytest.approx(total, rel=1e-10, abs=1e-10)


def test_coupled_or_quadratic_rates_have_no_affine_closed_form():
    """x' = y, y' = x (they drive each other without turning), x' = -x^2 and
    x' = fan * y, y' = -fan * x (a turn rate that is no number) need another
    method; x' = fan (supply - x) has one."""
    x, y = Fluent("x"), Fluent("y")
    assert linear_flows({x: y, y: x}) is None
    assert linear_flows({x: Op("neg", (Op("*", (x, x)),))}) is None
    assert linear_antiderivative(Op("*", (x, x)), {x: Op("neg", (x,))}) is None
    assert linear_flows({x: Op("*", (FAN, y)), y: Op("neg", (Op("*", (FAN, x)),))}) is None
    assert linear_flows({x: Op("*", (FAN, Op("-", (SUPPLY, x))))}).values[x] is not None


def test_validator_follows_the_closed_form():
    """The validator's flow of temp' = fan (supply - temp) and clock' = 1 is
    supply - (supply - temp) e^(-fan t) to the last bits, a fan of 0 and a
    room already at its supply air included; no Dormand-Prince steps."""
    clock = Fluent("clock")
    for fan, temp in ((0.5, 15.0), (0.0, 15.0), (3.0, 24.0), (40.0, 10.0)):
        flow = Flow({TEMP: temp, SUPPLY: 24.0, FAN: fan, clock: 0.0},
                    {TEMP: WARMING, clock: num(1)}, 10.0)
        for t in (0.0, 1e-9, 0.37, 10.0):
            values = flow.at(t)
            assert values[TEMP] == pytest.approx(24 - (24 - temp) * math.exp(-fan * t),
                                                 rel=1e-15, abs=1e-14)
            assert values[clock] == t
        assert flow.polys is None and not hasattr(flow, "_steps")


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["exprel", "exprel2"]), st.fractions(-40, 40, max_denominator=7),
       st.fractions(0, 1, max_denominator=9), st.sampled_from([EQ, GE, LE]))
def test_bounds_of_exprel_hold_their_value(op, x0, width, op2):
    """u = x with x in [x0 - width/2, x0 + width], f(u) op f(x0): never refuted."""
    system = System()
    x, u = P.variable("x"), P.variable("u")
    system.add(P.add(x, P.constant(-(x0 - width / 2))), GE, 1)
    system.add(P.add(x, P.constant(-(x0 + width))), LE, 2)
    system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
    system.add(P.add(P.call(op, "u"), P.constant(-Fraction(INTERNAL[op](float(x0))))), op2, 8)
    assert interval.refute(system.reduce().constraints) is None


def test_bounds_of_exprel_refute_what_is_out_of_reach():
    """u in [0, 1]: exprel2(u) <= (e - 2) < 0.72, so exprel2(u) >= 0.75 is refuted
    with the reasons of u's bounds; exprel(u) >= 1 alone is not."""
    system = System()
    x, u = P.variable("x"), P.variable("u")
    system.add(x, GE, 1)
    system.add(P.add(x, P.constant(-1)), LE, 2)
    system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
    system.add(P.add(P.call("exprel", "u"), P.constant(-1)), GE, 8)
    assert interval.refute(system.reduce().constraints) is None
    system.add(P.add(P.call("exprel2", "u"), P.constant(Fraction(-3, 4))), GE, 16)
    assert interval.refute(system.reduce().constraints) == 1 | 2 | 4 | 16


@pytest.mark.parametrize("semantics", ["val", "exact"])
def test_room_warmed_into_a_band_at_a_given_time(tmp_path, semantics):
    """temp' = fan (setpoint - temp): heated at h, the fan up at f, temp(3) =
    30 - 20 e^-(0.5 (f - h) + 3 - f) lies in [26, 28]. The context is
    integrated in closed form (no sub-steps), and the printed plan validates."""
    domain, problem = DATA / "cooling-domain.pddl", DATA / "cooling-problem.pddl"
    done = casplan("plan", domain, problem, "--stats", "--semantics", semantics,
                   "--time-limit", "60", "-o", tmp_path / "plan.txt")
    assert done.returncode == 0, done.stderr
    assert "closed form (integral) (1): exchange: (temp)" in done.stderr
    checked = casplan("validate", domain, problem, tmp_path / "plan.txt", "--semantics", semantics)
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout
    steps = {line.split(": ")[1].split()[0]: float(line.split(":")[0])
             for line in (tmp_path / "plan.txt").read_text().splitlines()}
    exponent = 0.5 * (steps["(fan_up)"] - steps["(heat)"]) + 3 - steps["(fan_up)"]
    assert 26 <= 30 - 20 * math.exp(-exponent) <= 28 and steps["(report)"] == 3
