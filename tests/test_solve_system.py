"""solve/system.py: the reduction of a step's constraints before any solver sees them."""
from fractions import Fraction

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
