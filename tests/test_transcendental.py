"""Rates with sin, cos and exp: their closed-form integrals where the argument
changes linearly, and plans on small hand-written domains, each checked again
by the validator from the text that ``casplan plan`` printed. (Calls that only
the numerical solver evaluates: test_solve_numeric.py.)"""
import math
from pathlib import Path

import pytest

from casplan.task.dynamics import TIME, antiderivative, closed_form
from casplan.expr import Fluent, Op, evaluate, num
from tests.corpus import BENCHMARKS
from tests.helpers import assert_valid, casplan, integrate, solve

DATA = Path(__file__).parent / "data" / "transcendental"
THETA, RATE, V, X, CLOCK = (Fluent(n) for n in ("theta", "rate", "v", "x", "clock"))


def check_antiderivative(rate, rates, start, duration):
    """The closed-form integral of ``rate`` against RK4 on the same system."""
    found = antiderivative(rate, closed_form(rates))
    assert found is not None
    exact = evaluate(found, {**start, TIME: duration})
    numeric_x = integrate({**rates, X: rate}, {**start, X: 0.0}, duration, steps=2000)[X]
    assert exact == pytest.approx(numeric_x, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("turn", [0.0, 0.3, -2.0])
def test_heading_that_turns_at_a_rate_read_at_the_start(turn):
    """x' = v cos(theta) + 1, theta' = rate: exact for every rate, 0 included."""
    rate = Op("+", (Op("*", (V, Op("cos", (THETA,)))), num(1)))
    check_antiderivative(rate, {THETA: RATE}, {THETA: 0.7, RATE: turn, V: 2.0}, 5.0)
    check_antiderivative(Op("-", (Op("sin", (THETA,)),)), {THETA: RATE},
                         {THETA: 0.7, RATE: turn, V: 2.0}, 3.0)


def test_decay_read_off_a_clock():
    rate = Op("*", (num(2), Op("exp", (Op("*", (num("-0.5"), CLOCK)),))))
    check_antiderivative(rate, {CLOCK: num(1)}, {CLOCK: 1.5}, 4.0)


def test_products_of_waves_have_no_closed_form_here():
    """cos^2 and t cos(t) are left to the discretised flows."""
    flows = closed_form({THETA: num(1)})
    assert antiderivative(Op("*", (Op("cos", (THETA,)), Op("cos", (THETA,)))), flows) is None
    assert antiderivative(Op("*", (THETA, Op("cos", (THETA,)))), flows) is None


def plan_and_validate(tmp_path, name: str, flows: str, kind: str) -> list[str]:
    """The plan ``casplan plan`` prints for DATA/name-*.pddl, accepted by
    ``casplan validate``; --stats says its plan's ``flows`` and the ``kind``
    of its contexts."""
    domain, problem = DATA / f"{name}-domain.pddl", DATA / f"{name}-problem.pddl"
    done = casplan("plan", domain, problem, "--stats", "-o", tmp_path / "plan.txt")
    assert done.returncode == 0, done.stderr
    assert f"casplan: plan flows: {flows}" in done.stderr
    assert f"({kind})" in done.stderr
    checked = casplan("validate", domain, problem, tmp_path / "plan.txt")
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, done.stdout + checked.stdout
    return (tmp_path / "plan.txt").read_text().splitlines()


def test_boat_turns_onto_its_mooring(tmp_path):
    """x' = v cos(theta), y' = v sin(theta) while theta turns at 0.2 rad/s."""
    lines = plan_and_validate(tmp_path, "boat", "closed form", "integral")
    assert [line.split(": ")[1] for line in lines] == ["(helm_over)", "(helm_amidships)", "(moor)"]


def test_tank_that_fills_at_a_decaying_rate(tmp_path):
    """level' = 2 exp(-0.5 clock): 3 is reached at 2 ln 4."""
    lines = plan_and_validate(tmp_path, "decay", "closed form", "integral")
    assert float(lines[-1].split(":")[0]) >= 2 * math.log(4)


def test_pendulum_discretised_with_sin_at_every_sub_step(tmp_path):
    """omega' = -4 sin(angle) feeds back through angle' = omega: Heun's method
    with sin at every sub-step, refined until the validator accepts."""
    plan_and_validate(tmp_path, "pendulum", "approximate", "approximate")


@pytest.mark.shared
def test_haps_without_obstacles():
    """hasp p08: heading' = heading_rate, the position follows v cos(heading)
    and v sin(heading) plus the wind. From the linear solution the numerical
    method turns the heading back by a negative duration and stays there; kept
    inside the order of the steps it finds the plan."""
    assert (BENCHMARKS / "hasp").is_dir()
    task, result = solve("hasp", "p08")
    assert_valid(task, result)
    assert result.flows == "closed form"
