"""The paper's own algorithm (EZCSP), for comparison: generate and test.

clingo computes answer sets of the encoding with the linear constraints read as
plain atoms (no theory propagates during the search); for each answer set, the
constraints whose atoms are true form a linear system, solved on its own by
clingo-lpx. The first answer set whose system has a solution gives the plan.
Unlike ``lpx.IncrementalSolver``, failed systems teach the search nothing, so
this enumerates many answer sets: that is the point of the comparison. It says
"no plan" only once it has tried them all (it stops at the time limit otherwise).
"""
from __future__ import annotations

import time

import clingo

from ..encode.ezcsp import LP_THEORY
from ..encode.facts import Encoding
from .linear import solve_linear_system
from .lpx import Answer, IncrementalSolver


class Constraint:
    """A ground theory atom: elements (text, condition literals), relation, bound."""

    def __init__(self, atom):
        self.literal = atom.literal
        self.elements = [(str(e.terms[0]), tuple(e.condition)) for e in atom.elements]
        self.op, guard = atom.guard
        self.bound = str(guard)

    def text(self, true) -> str:
        """The constraint in clingo-lpx syntax, with the elements whose condition holds."""
        parts = [t for t, cond in self.elements if all(true(c) for c in cond)]
        return f"&sum{{ {'; '.join(parts) or '0'} }} {self.op} {self.bound}."


class GenerateAndTest(IncrementalSolver):
    """Answer sets first, then each one's constraint system (EZCSP's loop)."""

    def __init__(self, encoding: Encoding):
        self.control = clingo.Control(["--warn=none", "0"])
        self.encoding = encoding
        self.theory = _NoTheory()
        self.nonlinear = self.approximation = None
        self.constraints: list[Constraint] = []
        self.tested = 0
        started = time.perf_counter()
        self.control.add("base", [], LP_THEORY + encoding.program())
        self.ground([("base", []), ("state", [0])])
        self.setup_time = time.perf_counter() - started
        self.horizon = -1
        self.asked = None
        self.standing = {}

    def ground(self, parts) -> None:
        """Ground, and keep the constraints of this grounding step (clingo lists
        only the newest step's theory atoms)."""
        super().ground(parts)
        self.constraints.extend(Constraint(a) for a in self.control.theory_atoms)

    def optimise(self, objective) -> None:
        """Nothing: the generate-and-test loop takes any solution of a system
        (clingo-lpx's objective is not there); only the bound applies."""

    def solve(self, timeout: float | None = None):
        started = time.perf_counter()
        constraints = self.constraints
        with self.control.solve(yield_=True, async_=True) as handle:
            while True:
                left = None if timeout is None else timeout - (time.perf_counter() - started)
                if left is not None and left <= 0 or not handle.wait(left if left is not None else -1):
                    handle.cancel()
                    return "timeout", None, time.perf_counter() - started
                model = handle.model()
                if model is None:
                    return "unsat", None, time.perf_counter() - started
                self.tested += 1
                values = solve_linear_system([c.text(model.is_true) for c in constraints
                                        if model.is_true(c.literal)])
                if values is not None:
                    return "sat", Answer(model.symbols(shown=True), values), time.perf_counter() - started
                handle.resume()

    def statistics(self) -> dict:
        return {**super().statistics(), "answer sets tested": self.tested}


class _NoTheory:
    def prepare(self, control) -> None:
        pass
