"""solve/system.py: the reduction of a step's constraints before any solver sees them."""
from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from casplan.solve import polynomial as P
from casplan.solve.system import EQ, GE, LE, System


def test_opposite_bounds_become_an_equality():
    """t <= 50 and t >= 50 (a step pinned by a timed literal) eliminate t
    exactly, with the reasons of both, so that no solver sees it."""
    system = System()
    system.add(P.linear({"t": Fraction(1)}, Fraction(-50)), LE, 1)
    system.add(P.linear({"t": Fraction(1)}, Fraction(-50)), GE, 2)
    system.add(P.add(P.mul(P.variable("t"), P.variable("u")), P.constant(-100)), EQ, 4)
    residual = system.reduce()
    assert residual.definitions["t"] == P.constant(50)
    assert residual.definitions["u"] == P.constant(2) and residual.constraints == []


def _distance():
    """(t3 - t2)^2 / 2, a distance covered from rest at unit acceleration."""
    step = P.add(P.variable("t3"), P.variable("t2"), Fraction(-1))
    return P.scale(P.mul(step, step), Fraction(1, 2))


def test_bounds_on_one_expression_that_exclude_each_other_are_a_conflict():
    """An event that fires once the distance reaches 5 and a later one that
    needs it at 30 or more in the same step, on the same expression (one
    scaled by 2): a conflict of exactly those two, with no solver; touching
    bounds (5 and 5) are none."""
    system = System()
    system.add(P.add(P.scale(_distance(), Fraction(2)), P.constant(-10)), LE, 1)
    system.add(P.add(P.variable("t2"), P.constant(-1)), GE, 2)
    system.add(P.add(_distance(), P.constant(-30)), GE, 4)
    assert system.reduce().conflict == 1 | 4
    system = System()
    system.add(P.add(P.scale(_distance(), Fraction(2)), P.constant(-10)), LE, 1)
    system.add(P.add(_distance(), P.constant(-5)), GE, 4)
    assert system.reduce().conflict is None


small = st.fractions(min_value=-5, max_value=5, max_denominator=4)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(small, st.integers(0, 2), st.integers(0, 2)), min_size=1, max_size=4),
       small, small, st.lists(st.tuples(small.filter(bool), small, small,
                                        st.sampled_from([EQ, GE, LE])), min_size=1, max_size=4))
def test_no_conflict_where_the_constraints_hold_at_a_point(terms, x0, y0, bounds):
    """Constraints ``k * (q - c) op 0`` on one polynomial q, each chosen to hold
    at (x0, y0) (its constant moved by the slack its relation allows), never
    conflict."""
    x, y = P.variable("x"), P.variable("y")
    q = {}
    for c, i, j in terms:
        q = P.add(q, P.mul(P.power(x, i), P.power(y, j)), c)
    if not P.variables(q):
        return
    value = P.evaluate(q, {"x": x0, "y": y0})
    system = System()
    for bit, (k, slack, _, op) in enumerate(bounds):
        bound = value - abs(slack) if op == GE else value + abs(slack) if op == LE else value
        relation = op if k > 0 or op == EQ else (LE if op == GE else GE)
        system.add(P.scale(P.add(q, P.constant(-bound)), k), relation, 1 << bit)
    assert system.reduce().conflict is None
