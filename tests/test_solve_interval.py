"""solve/interval.py: refutations of residual systems by interval bounds, which
must never refute a system that has a solution, and agree with the numerical
method (solve/numeric.py) on the real checks of a benchmark run."""
import decimal
import math
from decimal import Decimal
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from casplan.solve import interval, nonlinear, numeric
from casplan.solve import polynomial as P
from casplan.solve.system import EQ, GE, LE, System, all_reasons
from tests.helpers import solve


def test_a_square_out_of_reach_is_refuted_with_its_reasons_only():
    """x in [1, 2], y = x^2 (a definition), y >= 5: no solution, and the
    conflict names those four constraints, not t >= 0 beside them."""
    x, y, t = P.variable("x"), P.variable("y"), P.variable("t")
    system = System()
    system.add(P.add(x, P.constant(-1)), GE, 1)
    system.add(P.add(x, P.constant(-2)), LE, 2)
    system.add(P.add(y, P.mul(x, x), Fraction(-1)), EQ, 4, "y")
    system.add(P.add(y, P.constant(-5)), GE, 8)
    system.add(P.add(P.mul(t, x), P.constant(-1)), GE, 16)
    system.add(t, GE, 32)
    assert interval.refute(system.reduce().constraints) == 1 | 2 | 4 | 8


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(["sin", "cos"]), st.floats(-1e4, 1e4), st.floats(0, 7),
       st.floats(0, 1))
def test_bounds_of_sin_and_cos_hold_their_values(op, lo, width, where):
    """u in [lo, lo + width]: f(u) op f(a point of it) is never refuted, at
    the ends, at a peak or trough inside and anywhere between."""
    f = getattr(math, op)
    hi = lo + width
    peaks = [k * math.pi / 2 for k in range(math.ceil(lo / (math.pi / 2)),
                                            math.floor(hi / (math.pi / 2)) + 1)]
    for point in (lo, hi, lo + where * width, *peaks[:4]):
        for compare in (EQ, GE, LE):
            system = System()
            x, u = P.variable("x"), P.variable("u")
            system.add(P.add(x, P.constant(-Fraction(lo))), GE, 1)
            system.add(P.add(x, P.constant(-Fraction(hi))), LE, 2)
            system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
            system.add(P.add(P.call(op, "u"), P.constant(-Fraction(f(point)))), compare, 8)
            assert interval.refute(system.reduce().constraints) is None, (point, compare)


def test_a_turn_of_bounded_angle_bounds_its_cosine():
    """u in [0, 1] (a heading turned by at most 1 rad): cos(u) >= cos(1) > 0.54,
    so cos(u) <= 0.5 is refuted; sin(u) <= 0.85 is not, sin(u) >= 0.85 is."""
    def refuted(op: str, value: str, compare: str) -> bool:
        system = System()
        x, u = P.variable("x"), P.variable("u")
        system.add(x, GE, 1)
        system.add(P.add(x, P.constant(-1)), LE, 2)
        system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
        system.add(P.add(P.call(op, "u"), P.constant(-Fraction(value))), compare, 8)
        return interval.refute(system.reduce().constraints) is not None
    assert refuted("cos", "0.5", LE) and not refuted("cos", "0.55", LE)
    assert not refuted("sin", "0.85", LE) and refuted("sin", "0.85", GE)


@pytest.mark.parametrize("u0", [-50.0, 0.0, 1.0, 4.493409456637394, 9.0])
def test_sinc_is_bounded_by_its_least_value_and_one(u0):
    """u = x with x near u0: sinc(u) at its true value is never refuted, a
    value below sinc's least (-0.21723...) or above 1 always is."""
    def refuted(value: float, op: str) -> bool:
        system = System()
        x, u = P.variable("x"), P.variable("u")
        system.add(P.add(x, P.constant(-Fraction(u0 - 0.5))), GE, 1)
        system.add(P.add(x, P.constant(-Fraction(u0 + 0.5))), LE, 2)
        system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
        system.add(P.add(P.call("sinc", "u"), P.constant(-Fraction(value))), op, 8)
        return interval.refute(system.reduce().constraints) is not None
    true = math.sin(u0) / u0 if u0 else 1.0
    assert not refuted(true, EQ) and not refuted(true, GE) and not refuted(true, LE)
    assert refuted(-0.2173, LE) and refuted(1.0001, GE)


def test_durations_bound_what_the_end_times_alone_do_not():
    """d = (tend(1) - tend(0)) * v^2 with v in [0, 1] and the step at most 2
    long cannot reach 3, though tend(0) and tend(1) are unbounded each; it
    can reach 2."""
    v, d, w = P.variable("v"), P.variable("d"), P.variable("w")
    dt = P.linear({"tend(1)": Fraction(1), "tend(0)": Fraction(-1)})

    def residual(reach: int):
        system = System()
        system.add(P.variable("tend(0)"), GE, 1)
        system.add(P.add(dt, P.constant(-2)), LE, 2)
        system.add(v, GE, 4)
        system.add(P.add(v, P.constant(-1)), LE, 8)
        system.add(P.add(w, P.mul(v, v), Fraction(-1)), EQ, 16, "w")
        system.add(P.add(d, P.mul(dt, w), Fraction(-1)), EQ, 32, "d")
        system.add(P.add(d, P.constant(-reach)), GE, 64)
        return system.reduce().constraints

    assert interval.refute(residual(3)) == 127
    assert interval.refute(residual(2)) is None


def test_an_end_time_is_bounded_by_its_own_constraints_too():
    """tend(1) <= 9.99 bounds the last step, from there to 10, from below,
    though the sum of the two durations, each up to 9.99, would not: u =
    10 - tend(1) + v^2 with v in [1, 2] is not 0."""
    u, v = P.variable("u"), P.variable("v")
    system = System()
    system.add(P.variable("tend(0)"), GE, 1)
    system.add(P.add(P.linear({"tend(1)": Fraction(1), "tend(0)": Fraction(-1)}),
                     P.constant(Fraction(-1, 100))), GE, 2)
    system.add(P.add(P.variable("tend(1)"), P.constant(Fraction(-999, 100))), LE, 4)
    system.add(P.add(v, P.constant(-1)), GE, 8)
    system.add(P.add(v, P.constant(-2)), LE, 16)
    system.add(P.add(u, P.add(P.add(P.constant(10), P.variable("tend(1)"), Fraction(-1)),
                              P.mul(v, v)), Fraction(-1)), EQ, 32, "u")
    system.add(u, LE, 64)
    conflict = interval.refute(system.reduce().constraints)
    assert conflict is not None and conflict & (4 | 32 | 64) == 4 | 32 | 64


def test_a_linear_check_on_defined_values_narrows_them():
    """a = x^2 + 1 and b = x^2 with x in [0, 1]; a + b <= 1 leaves b = 0, so
    c = b * x >= 1/2 is refuted, though b alone could reach it."""
    x, a, b, c = (P.variable(n) for n in "xabc")
    system = System()
    system.add(x, GE, 1)
    system.add(P.add(x, P.constant(-1)), LE, 2)
    system.add(P.add(a, P.add(P.mul(x, x), P.constant(1)), Fraction(-1)), EQ, 4, "a")
    system.add(P.add(b, P.mul(x, x), Fraction(-1)), EQ, 8, "b")
    system.add(P.add(P.add(a, b), P.constant(-1)), LE, 16)
    system.add(P.add(c, P.mul(b, x), Fraction(-1)), EQ, 32, "c")
    system.add(P.add(c, P.constant(Fraction(-1, 2))), GE, 64)
    assert interval.refute(system.reduce().constraints) is not None


coefficient = st.fractions(min_value=-20, max_value=20, max_denominator=50)
point = st.fractions(min_value=-3, max_value=3, max_denominator=7)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(coefficient, st.integers(0, 3), st.integers(0, 2)), min_size=1, max_size=5),
       point, point, st.fractions(0, 2, max_denominator=9), st.sampled_from([EQ, GE, LE]))
def test_a_system_with_a_solution_is_never_refuted(terms, x0, y0, width, op):
    """Whatever the polynomial p, with x bounded around x0 and y defined
    from it (y = x^2 + y0 - x0^2, as a sub-step state is from the step's
    duration), ``p op p(x0, y0)`` is never refuted: the bounds round
    outward, never in."""
    x, y = P.variable("x"), P.variable("y")
    p: dict = {}
    for c, i, j in terms:
        p = P.add(p, P.mul(P.power(x, i), P.power(y, j)), c)
    value = P.evaluate(p, {"x": x0, "y": y0})
    system = System()
    system.add(P.add(x, P.constant(-(x0 - width))), GE, 1)
    system.add(P.add(x, P.constant(-(x0 + width))), LE, 2)
    # y is defined from x, as a sub-step state is from the step's duration
    system.add(P.add(y, P.add(P.mul(x, x), P.constant(y0 - x0 * x0)), Fraction(-1)), EQ, 4, "y")
    system.add(P.add(p, P.constant(-value)), op, 8)
    residual = system.reduce()
    assert interval.refute(residual.constraints) is None


@pytest.mark.shared
def test_refutations_agree_with_the_numerical_method_on_real_checks(monkeypatch):
    """Every residual that the bounds refute in the car with drag (horizons
    up to 4) is one the numerical method fails on too, and so is the part of
    it that the conflict names; the stalled descents (numeric.PATIENCE) give
    the same verdicts as descents run to the end."""
    seen = []

    def recording(constraints):
        seen.append(constraints)
        return refute(constraints)

    refute = interval.refute
    monkeypatch.setattr(nonlinear, "refute", recording)
    task, result = solve("car-nonlinear", "p01", max_steps=4)
    assert result.status == "bound"
    refuted = 0
    for constraints in seen:
        start = nonlinear._solve_linear([c for c in constraints if P.degree(c[0]) <= 1]) or {}
        found = numeric.solve(constraints, start, 1e-3)
        conflict = refute(constraints)
        if conflict is None:
            monkeypatch.setattr(numeric, "PATIENCE", numeric.ITERATIONS)
            assert (numeric.solve(constraints, start, 1e-3) is None) == (found is None)
            monkeypatch.undo()
            continue
        refuted += 1
        assert found is None and conflict & ~all_reasons(constraints) == 0
        named = [c for c in constraints if c[2] & ~conflict == 0]
        assert numeric.solve(named, start, 1e-3) is None
    assert refuted >= 5 and len(seen) > refuted


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["sin", "cos", "exp", "log"]), st.fractions(1, 30, max_denominator=7),
       st.fractions(0, 1, max_denominator=9), coefficient, st.sampled_from([EQ, GE, LE]))
def test_a_call_is_bounded_around_its_value(op, x0, width, c, op2):
    """u = x with x in [x0 - width, x0 + width], then c * f(u) op c * f(x0)
    (f a call: sin, cos, exp, log): never refuted."""
    system = System()
    x, u = P.variable("x"), P.variable("u")
    system.add(P.add(x, P.constant(-(x0 - width / 2))), GE, 1)
    system.add(P.add(x, P.constant(-(x0 + width))), LE, 2)
    system.add(P.add(u, x, Fraction(-1)), EQ, 4, "u")
    value = c * Fraction(getattr(math, op)(float(x0)))
    system.add(P.add(P.scale(P.call(op, "u"), c), P.constant(-value)), op2, 8)
    assert interval.refute(system.reduce().constraints) is None


def _exprel_k(k: int, c: Fraction, t: Fraction) -> Fraction:
    """t^k exprel_k(c t) = (e^{ct} - 1)/c or (e^{ct} - 1 - ct)/c^2 to 40
    digits: the subtractions cancel about k digits for each power of ten by
    which ct is below 1, which the working precision adds."""
    with decimal.localcontext() as context:
        x = abs(c * t)
        small = len(str(x.denominator)) - len(str(x.numerator)) + 1 if 0 < x < 1 else 0
        context.prec = 40 + k * small
        ct = Decimal(c.numerator) * Decimal(t.numerator) / (Decimal(c.denominator) * Decimal(t.denominator))
        d = Decimal(c.numerator) / Decimal(c.denominator)
        value = (ct.exp() - 1) / d if k == 1 else (ct.exp() - 1 - ct) / (d * d)
        return Fraction(value)


def _integral_system(op: str, c: Fraction, low: Fraction, high: Fraction, terms, check: str, value,
                     plain=()):
    """t in [low, high], w = c t, and ``sum(a * s^i * t^n * op(w)) check value``
    over ``terms`` (a, i, n), plus ``a * s^i * t^n`` over ``plain``, with s = 2
    exactly (a free variable)."""
    t, w, s = P.variable("t"), P.variable("w"), P.variable("s")
    system = System()
    system.add(P.add(t, P.constant(-low)), GE, 1)
    system.add(P.add(t, P.constant(-high)), LE, 2)
    system.add(P.add(s, P.constant(-2)), EQ, 4)
    system.add(P.add(w, t, -c), EQ, 8, "w")
    p = P.constant(-value)
    for a, i, n in terms:
        p = P.add(p, P.mul(P.mul(P.power(s, i), P.power(t, n)), P.call(op, "w")), a)
    for a, i, n in plain:
        p = P.add(p, P.mul(P.power(s, i), P.power(t, n)), a)
    system.add(p, check, 16)
    return system.reduce().constraints


nonzero = st.fractions(min_value=-3, max_value=3, max_denominator=8).filter(bool)


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(["exprel", "exprel2"]), nonzero, st.fractions(-4, 12, max_denominator=16),
       st.fractions(0, 3, max_denominator=8), st.fractions(0, 1), st.integers(0, 1),
       st.lists(st.tuples(coefficient, st.integers(0, 1), st.integers(0, 1)), min_size=1, max_size=3),
       st.sampled_from([EQ, GE, LE]))
def test_an_integral_shape_is_bounded_around_its_true_value(op, c, low, width, at, extra, terms, check):
    """t^k exprel_k(c t) (k = 1 for exprel, 2 for exprel2; times more powers of
    t and a factor s) is bounded as one function of t on [low, low + width]:
    the bounds hold its true value (to 40 digits) at any t there, so
    ``p check p(t0)`` is never refuted."""
    k = 1 if op == "exprel" else 2
    high = low + width
    t0 = low + at * width
    terms = [(a, i, k + n) for a, i, n in terms]
    value = sum(a * 2 ** i * t0 ** (n - k) * _exprel_k(k, c, t0) for a, i, n in terms)
    assert interval.refute(_integral_system(op, c, low, high, terms, check, value)) is None


def test_an_integral_shape_is_bounded_as_one_function_of_t():
    """t exprel(-t) = 1 - e^-t stays below 1 on [0, 10] (apart, t and
    exprel(-t) would reach 10); t^2 exprel2(-t/2) = 4 (e^(-t/2) - 1 + t/2)
    below 16.03 (apart: 50); the reach just inside is not refuted."""
    assert interval.refute(_integral_system("exprel", Fraction(-1), Fraction(0), Fraction(10),
                                            [(1, 0, 1)], GE, Fraction(101, 100))) == 1 | 2 | 8 | 16
    assert interval.refute(_integral_system("exprel", Fraction(-1), Fraction(0), Fraction(10),
                                            [(1, 0, 1)], GE, Fraction(9999, 10000))) is None
    assert interval.refute(_integral_system("exprel2", Fraction(-1, 2), Fraction(0), Fraction(10),
                                            [(1, 0, 2)], GE, Fraction(1604, 100))) == 1 | 2 | 8 | 16
    assert interval.refute(_integral_system("exprel2", Fraction(-1, 2), Fraction(0), Fraction(10),
                                            [(1, 0, 2)], GE, Fraction(1602, 100))) is None


# Checks that the numerical method failed on in hvac p01 (the constraints
# their refutations name; names shortened): the temperature falls towards the
# supply air's in the last steps (v1, v2, v3 are the changes, dt1, dt2, dt3
# the steps' lengths, En is call(exprel,wn)), and cannot rise by 3.
HVAC_4_STEPS = [
    ("tend(0)", GE, None),
    ("tend(1) - tend(0) - 1/100", GE, None),
    ("tend(2) - tend(1) - 1/100", GE, None),
    ("999/100 - tend(2)", GE, None),
    ("-3 + v0 + v1 + v2 + v3", GE, None),
    ("dt0 - tend(0)", EQ, "dt0"),
    ("w0", EQ, "w0"),
    ("v0", EQ, "v0"),
    ("dt1 - tend(1) + tend(0)", EQ, "dt1"),
    ("w1", EQ, "w1"),
    ("v1", EQ, "v1"),
    ("dt2 - tend(2) + tend(1)", EQ, "dt2"),
    ("w2 + dt2", EQ, "w2"),
    ("v2 + 3*E2*dt2 + E2*v0*dt2 + E2*v1*dt2", EQ, "v2"),
    ("dt3 - 10 + tend(2)", EQ, "dt3"),
    ("w3 + 2*dt3", EQ, "w3"),
    ("v3 + 8*E3*dt3 + 2*E3*v0*dt3 + 2*E3*v1*dt3 + 2*E3*v2*dt3", EQ, "v3"),
]
# at 3 steps, v2 reads v1: term by term, its bounds allow a rise (v1 may be
# below -3, E2*dt2*v1 above 0); as the lag's shape E2*dt2 (in [0, 1/2]) times
# the distance 6 + 2*v0 + 2*v1 (in [-2, 6]... of one sign with v1 >= -4) not
HVAC_3_STEPS = [
    ("tend(0)", GE, None),
    ("tend(1) - tend(0) - 1/100", GE, None),
    ("999/100 - tend(1)", GE, None),
    ("-3 + v0 + v1 + v2", GE, None),
    ("dt0 - tend(0)", EQ, "dt0"),
    ("w0", EQ, "w0"),
    ("v0", EQ, "v0"),
    ("dt1 - tend(1) + tend(0)", EQ, "dt1"),
    ("w1 + dt1", EQ, "w1"),
    ("v1 + 4*E1*dt1 + E1*v0*dt1", EQ, "v1"),
    ("dt2 - 10 + tend(1)", EQ, "dt2"),
    ("w2 + 2*dt2", EQ, "w2"),
    ("v2 + 6*E2*dt2 + 2*E2*v0*dt2 + 2*E2*v1*dt2", EQ, "v2"),
]


def _parsed(text: str):
    """A polynomial from the text of a check above."""
    p: dict = {}
    for term in text.replace(" - ", " + -").split(" + "):
        coefficient, factors = Fraction(1), P.constant(1)
        for factor in term.split("*"):
            if factor[-1].isdigit() and not factor.startswith(("tend", "dt", "v", "w", "E")) \
                    or factor.startswith("-") and factor[1:2].isdigit():
                coefficient *= Fraction(factor)
                continue
            if factor.startswith("-"):
                coefficient, factor = -coefficient, factor[1:]
            name = f"call(exprel,w{factor[1]})" if factor.startswith("E") else factor
            factors = P.mul(factors, P.variable(name))
        p = P.add(p, factors, coefficient)
    return p


@pytest.mark.parametrize("check, unread", [(HVAC_4_STEPS, {"dt0", "w0", "dt1", "w1"}),
                                           (HVAC_3_STEPS, {"dt0", "w0"})])
def test_a_failed_hvac_check_is_refuted(check, unread):
    """The checks above, which the numerical method could not solve and the
    bounds of their terms apart could not refute, are refuted, by all of
    their constraints but the lengths and arguments of the first steps,
    which no change reads (the changes there are 0)."""
    system = System()
    for i, (text, op, defines) in enumerate(check):
        system.add(_parsed(text), op, 1 << i, defines)
    named = sum(1 << i for i, (_, _, defines) in enumerate(check) if defines not in unread)
    assert interval.refute(system.reduce().constraints) == named


def _ends(lengths):
    """Constraints tend(j) - tend(j-1) in [lo, hi] for (lo, hi) in ``lengths``
    (tend(-1) = 0), reasons 1, 2, 4, ... in order."""
    system, bit = System(), 1
    for j, (lo, hi) in enumerate(lengths):
        step = P.variable(f"tend({j})")
        if j:
            step = P.add(step, P.variable(f"tend({j - 1})"), Fraction(-1))
        system.add(P.add(step, P.constant(-lo)), GE, bit)
        system.add(P.add(step, P.constant(-hi)), LE, bit << 1)
        bit <<= 2
    return system, bit


def test_a_distance_in_one_step_is_bounded_through_its_duration():
    """0.12 (tend(2) - tend(1))^2 >= 1300, the distance of a ramp in step 2,
    needs a step of 104 or more, and step 2 lasts at most 100: refuted by the
    bounds of the duration (the end times' own, 0 to 300, allow it), with
    the reasons of step 2's length and of the distance, not of steps 0 and 1."""
    system, bit = _ends([(0, 100), (Fraction(1, 100), 100), (Fraction(1, 100), 100)])
    step = P.add(P.variable("tend(2)"), P.variable("tend(1)"), Fraction(-1))
    system.add(P.add(P.scale(P.mul(step, step), Fraction(12, 100)), P.constant(-1300)), GE, bit)
    assert interval.refute(system.reduce().constraints) == 16 | 32 | bit
    system, bit = _ends([(0, 100), (Fraction(1, 100), 100), (Fraction(1, 100), 105)])
    system.add(P.add(P.scale(P.mul(step, step), Fraction(12, 100)), P.constant(-1300)), GE, bit)
    assert interval.refute(system.reduce().constraints) is None


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.fractions(0, 5, max_denominator=4), st.fractions(0, 5, max_denominator=4),
                          st.fractions(0, 1)), min_size=1, max_size=3),
       st.lists(st.tuples(coefficient, st.integers(0, 2), st.integers(0, 2)), min_size=1, max_size=4),
       st.sampled_from([EQ, GE, LE]))
def test_products_of_end_times_are_never_refuted_where_they_hold(lengths, terms, check):
    """A polynomial of the first and last end times, compared with its value
    at end times whose steps lie within their bounds, is never refuted."""
    bounds = [(lo, lo + width) for lo, width, _ in lengths]
    times, total = [], Fraction(0)
    for (lo, width, at) in lengths:
        total += lo + at * width
        times.append(total)
    system, bit = _ends(bounds)
    first, last = P.variable("tend(0)"), P.variable(f"tend({len(lengths) - 1})")
    p, value = {}, Fraction(0)
    for c, i, j in terms:
        p = P.add(p, P.mul(P.power(first, i), P.power(last, j)), c)
        value += c * times[0] ** i * times[-1] ** j
    system.add(P.add(p, P.constant(-value)), check, bit)
    assert interval.refute(system.reduce().constraints) is None


def _braking_system(rate: Fraction, speed: Fraction, reach: Fraction, check: str):
    """t in [1/100, 10^6], w = -rate t, and the distance covered while braking
    from ``speed`` (v' = -rate v), ``speed t - rate speed t^2 exprel2(-rate t)``,
    ``check reach``: the closed form's two terms, as the encoding writes them."""
    t, w = P.variable("t"), P.variable("w")
    system = System()
    system.add(P.add(t, P.constant(Fraction(-1, 100))), GE, 1)
    system.add(P.add(t, P.constant(-10 ** 6)), LE, 2)
    system.add(P.add(w, t, rate), EQ, 4, "w")
    distance = P.add(P.scale(t, speed), P.mul(P.power(t, 2), P.call("exprel2", "w")), -rate * speed)
    system.add(P.add(distance, P.constant(-reach)), check, 8)
    return system.reduce().constraints


def test_a_braking_distance_is_bounded_by_where_it_comes_to_rest():
    """Braking from -1.11 at rate 2 covers -1.11 (1 - e^(-2t)) / 2, never less
    than -0.555 however long it lasts; apart, its terms -1.11 t and 2.22 t^2
    exprel2(-2t) grow without bound, and together they are -1.11 t exprel(-2t)
    (t^2 exprel2(ct) = (t exprel(ct) - t) / c), whose bounds show it: a robot
    moving left cannot brake its way 0.5 to the right, nor 0.56 to the left,
    and it can come 0.55 to the left."""
    rate, speed = Fraction(2), Fraction(-111, 100)
    assert interval.refute(_braking_system(rate, speed, Fraction(1, 2), GE)) == 1 | 2 | 4 | 8
    assert interval.refute(_braking_system(rate, speed, Fraction(-56, 100), LE)) == 1 | 2 | 4 | 8
    assert interval.refute(_braking_system(rate, speed, Fraction(-55, 100), LE)) is None


@settings(max_examples=100, deadline=None)
@given(nonzero, st.fractions(-4, 12, max_denominator=16), st.fractions(0, 3, max_denominator=8),
       st.fractions(0, 1), st.lists(st.tuples(coefficient, st.integers(0, 1), st.integers(0, 1)),
                                    min_size=1, max_size=3),
       st.lists(st.tuples(coefficient, st.integers(0, 1), st.integers(0, 2)), max_size=3),
       st.sampled_from([EQ, GE, LE]))
def test_exprel2_beside_plain_powers_of_t_is_bounded_around_its_true_value(
        c, low, width, at, shaped, plain, check):
    """t^(2+n) exprel2(c t) terms beside plain a s^i t^n ones (which the lower
    form of exprel2 adds to or cancels): ``p check p(t0)`` at any t0 in the
    interval is never refuted."""
    high, t0 = low + width, low + at * width
    terms = [(a, i, 2 + n) for a, i, n in shaped]
    value = sum(a * 2 ** i * t0 ** (n - 2) * _exprel_k(2, c, t0) for a, i, n in terms) + \
        sum(a * 2 ** i * t0 ** n for a, i, n in plain)
    constraints = _integral_system("exprel2", c, low, high, terms, check, value, plain)
    assert interval.refute(constraints) is None
