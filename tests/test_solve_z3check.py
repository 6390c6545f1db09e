"""solve/z3check.py: Z3 on polynomial constraints, with the unsatisfiable core
given as the reasons of the constraints in it."""
from casplan.solve import polynomial as P
from casplan.solve import z3check
from casplan.solve.system import GE, LE


def test_z3_core_of_a_system_with_duplicates():
    """The same bound from two atoms is asked once, and the core names the
    constraints that conflict, not the whole system."""
    x, y = P.variable("x"), P.variable("y")
    square = P.add(P.mul(x, x), P.constant(-4))                   # x^2 >= 4
    constraints = [(square, GE, 1, None), (square, GE, 2, None),
                   (P.add(x, P.constant(-1)), LE, 4, None),          # x <= 1
                   (P.add(x, P.constant(1)), GE, 8, None),           # x >= -1
                   (P.add(P.mul(y, y), P.constant(-1)), GE, 16, None)]
    outcome, reasons = z3check.solve(constraints, 5000)
    assert outcome == "unsat" and reasons & 12 == 12 and reasons & 16 == 0
    assert bin(reasons & 3).count("1") == 1
