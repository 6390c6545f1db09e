"""Velocities that turn at a constant rate (p' = a p + b q, q' = -b p + a q,
agile-robot's steering while it accelerates, brakes or neither): their
closed forms against a numerical integration, what has none, the
validator's flow and the instant it finds a circling robot leaving its
surface, and a plan with every contribution integrated exactly."""
import math

import pytest

from casplan.expr import Fluent, Op, evaluate, num
from casplan.task.dynamics import TIME, linear_antiderivative, linear_flows
from casplan.validate.flow import MAX_STEPS, Flow
from tests.helpers import BENCHMARKS, casplan, integrate

X, Y, VX, VY = (Fluent(n) for n in ("x", "y", "v_x", "v_y"))


def turning(a, b):
    """v_x' = a v_x + b v_y, v_y' = -b v_x + a v_y, written as agile-robot's
    sources add up (a sum of one term per source)."""
    return {VX: Op("+", (Op("*", (num(a), VX)), Op("*", (num(b), VY)))),
            VY: Op("+", (Op("*", (num(a), VY)), Op("neg", (Op("*", (num(b), VX)),))))}


START = {VX: -1.1104, VY: 1.2604}


@pytest.mark.parametrize("a, b", [(0, 1), (0, -1), ("1/2", 1), (-2, "3/10"), ("-1/4", -3)])
def test_contributions_of_a_turning_velocity_against_integration(a, b):
    """The position's rate v_x, a steering source's k v_y, and 2 - v_x + 3 v_y
    over 3 time units, turning and growing or decaying."""
    rates = turning(a, b)
    for rate in (VX, Op("*", (num(b), VY)), Op("+", (num(2), Op("neg", (VX,)),
                                                      Op("*", (num(3), VY))))):
        found = linear_antiderivative(rate, rates)
        assert found is not None
        total = integrate({**rates, X: rate}, {**START, X: 0.0}, 3.0, steps=4000)[X]
        assert evaluate(found, {**START, TIME: 3.0}) == pytest.approx(total, rel=1e-10, abs=1e-10)


def test_the_flows_of_a_turning_velocity_and_its_position_against_integration():
    rates = {**turning("-1/2", 2), X: VX, Y: VY}
    solved = linear_flows(rates)
    assert solved is not None and solved.turn == 2
    start = {**START, X: 2.0, Y: 8.0}
    reference = integrate(rates, start, 2.5, steps=4000)
    for f in (X, Y, VX, VY):
        assert evaluate(solved.values[f], {**start, TIME: 2.5}) == pytest.approx(
            reference[f], rel=1e-10, abs=1e-10)


def test_steering_left_and_right_at_once_cancel():
    """Their terms add up to rates of 0: the velocity stands still."""
    rates = {VX: Op("+", (VY, Op("neg", (VY,)))), VY: Op("+", (VX, Op("neg", (VX,)))), X: VX}
    solved = linear_flows(rates)
    assert solved is not None and solved.turn == 0
    assert evaluate(solved.values[X], {**START, X: 2.0, TIME: 3.0}) == pytest.approx(2 - 3 * 1.1104)


@pytest.mark.parametrize("rates", [
    {VX: VY, VY: VX},                                        # no turn: they drive each other
    {VX: VY, VY: Op("neg", (Op("*", (num(2), VX)),))},       # an ellipse, not a turn
    {VX: Op("+", (num(1), VY)), VY: Op("neg", (VX,))},       # a constant term
    {VX: Op("*", (Fluent("k"), VY)), VY: Op("neg", (Op("*", (Fluent("k"), VX)),))},  # no number
    {VX: VY, VY: X, X: Op("neg", (VX,))},                    # a cycle of three
    {VX: VY, VY: Op("neg", (VX,)), X: VX, Y: X},             # a position of a position
])
def test_what_has_no_closed_form_of_a_turn(rates):
    assert linear_flows(rates) is None


def test_the_validator_follows_the_turn_without_integrating():
    """The validator's flow of a steering robot is the closed form (no
    Dormand-Prince steps), and a turn longer than MAX_STEPS samples of
    sixteen per turn has no values beyond them."""
    rates = {**turning(0, 1), X: VX, Y: VY}
    start = {**START, X: 2.0, Y: 8.0}
    flow = Flow(start, rates, 10.0)
    assert flow.polys is None and not hasattr(flow, "_steps")
    reference = integrate(rates, start, 10.0, steps=8000)
    assert all(flow.at(10.0)[f] == pytest.approx(reference[f], rel=1e-9, abs=1e-9) for f in rates)
    assert len(flow.sample_times()) >= 16 * 10 / (2 * math.pi)
    reach = 2 * math.pi / 16 * MAX_STEPS
    long = Flow(start, rates, 2 * reach)
    assert math.isfinite(long.at(reach * 0.99)[X]) and math.isnan(long.at(reach * 1.01)[X])


def test_a_robot_that_circles_off_its_surface_is_caught_where_it_leaves(tmp_path):
    """agile-robot p01: stepping down from y = 8 at v_y = -1.2154, then
    steering left half a circle from y = 0.5; the step's ends are on the
    surface, the circle's bottom is not. The validator reports the instant
    y reaches 0, which the circle gives independently."""
    folder = BENCHMARKS / "agile-robot"
    plan = tmp_path / "plan.txt"
    plan.write_text("0.01: (step)\n6.17: (steer_left)\n9.31: (decelerate)\n")
    checked = casplan("validate", folder / "domain.pddl", folder / "p01.pddl", plan,
                      "--semantics", "exact")
    assert checked.returncode == 1 and "(>= (y) 0) of surface_bounds becomes false" in checked.stdout
    reported = float(checked.stdout.split("becomes false at time ")[1].split()[0])
    vx, vy = 0.6165, -1.2154
    y0 = 8.0 + vy * 6.17                  # k_steer = 1: v turns left at 1 rad/s
    def y(s):
        return y0 + vx * (1 - math.cos(s)) + vy * math.sin(s)
    lo, hi = 0.0, 1.0                     # y(0) > 0 > y(1)
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if y(mid) > 0 else (lo, mid)
    assert reported == pytest.approx(6.17 + lo, abs=1e-8)


@pytest.mark.shared
def test_agile_robot_plans_with_every_contribution_exact(tmp_path):
    """p01 under exact semantics: no contribution is discretised, and the
    printed plan validates."""
    folder = BENCHMARKS / "agile-robot"
    domain, problem = folder / "domain.pddl", folder / "p01.pddl"
    done = casplan("plan", domain, problem, "--semantics", "exact", "--stats",
                   "--time-limit", "60", "-o", tmp_path / "plan.txt")
    assert done.returncode == 0, done.stderr
    assert "closed form (integral) (94)" in done.stderr and "discretised" not in done.stderr
    checked = casplan("validate", domain, problem, tmp_path / "plan.txt", "--semantics", "exact")
    assert checked.returncode == 0 and "Plan valid" in checked.stdout, checked.stdout


@pytest.mark.parametrize("depth", [1e-4, 1e-7])
def test_a_dip_below_an_edge_between_two_samples_is_found(depth):
    """A robot circling clockwise at 1 rad/s with radius 1, heading at angle
    pi/16 at first, so that its lowest point, ``depth`` below y = 0, lies
    halfway between two samples: y < 0 for less time than lies between
    them, so no two samples differ in sign; the validator still finds
    where it leaves the surface."""
    from casplan.expr import Compare
    from casplan.semantics import EXACT
    from casplan.validate.search import first_violation
    rates = {**turning(0, 1), X: VX, Y: VY}
    heading = math.pi / 16      # y(t) = y0 + cos(heading - t) - cos(heading)
    start = {VX: math.cos(heading), VY: math.sin(heading), X: 0.0,
             Y: 1 + math.cos(heading) - depth}
    flow = Flow(start, rates, 2 * math.pi * 3)
    found = first_violation(Compare(">=", Y, num(0)), (), flow, flow.horizon, EXACT, strict=True)
    assert found is not None
    assert found[0] == pytest.approx(heading + math.acos(depth - 1), abs=1e-9)    # y = 0
    assert -depth * (1 + 1e-6) <= flow.at(found[1])[Y] < 0


def test_flows_beyond_the_range_of_doubles():
    """x' = x from 1 is infinite after 1000 time units (it grew the way it set
    out); a velocity that turns while it grows has no value there, and one
    that stands still keeps its value."""
    growing = Flow({X: 1.0}, {X: X}, 2000.0)
    assert growing.at(1000.0)[X] == math.inf and growing.at(1.0)[X] == pytest.approx(math.e)
    level = Fluent("level")          # x' = x - level from x = level: it stands still
    still = Flow({X: 3.0, level: 3.0}, {X: Op("-", (X, level))}, 2000.0)
    assert still.at(2000.0)[X] == 3.0 and not hasattr(still, "_steps")
    spiral = Flow(START, turning(1, 1), 2000.0)
    assert math.isnan(spiral.at(1000.0)[VX]) and math.isfinite(spiral.at(10.0)[VX])
