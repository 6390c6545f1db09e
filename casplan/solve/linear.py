"""Linear systems on their own: clingo-lpx's simplex without a search around
it. The generate-and-test solver (casplan/solve/ezcsp.py) tests each answer
set's system with it; the non-linear theory (casplan/solve/nonlinear.py) the
linear part of a reduced system."""
from __future__ import annotations

from fractions import Fraction

import clingo
from clingolpx import ClingoLPXTheory


def solve_linear_system(constraints: list[str]) -> dict[str, Fraction] | None:
    """A solution of a linear system (constraints in clingo-lpx syntax), or None."""
    theory = ClingoLPXTheory()
    control = clingo.Control(["--warn=none"])
    theory.register(control)
    control.add("base", [], "\n".join(constraints))
    control.ground([("base", [])])
    theory.prepare(control)
    found = []

    def on_model(model):
        theory.on_model(model)
        found.append({str(k): Fraction(v.string) for k, v in theory.assignment(model.thread_id)})

    control.solve(on_model=on_model)
    return found[0] if found else None
