"""Solving the encoding with clingo and clingo-lpx, one horizon after another.

The program is grounded incrementally (clingo's multi-shot solving): step T,
the state after it and the goal check for horizon T are added to what was
grounded for the shorter horizons; the external atom ``query(T)`` switches the
goal check of horizon T on, and off again when the horizon grows. clingo-lpx's
simplex propagates the linear constraints during the search, without its strict
mode: the encoding has no strict constraints, so all values are exact rationals.
A task with non-linear contributions also gets the Z3 theory
(casplan/solve/nonlinear.py), which checks total assignments and supplies the
values of the answers it accepts.
"""
from __future__ import annotations

import contextlib
import time
from fractions import Fraction

import clingo
from clingo.application import Application, clingo_main
from clingolpx import ClingoLPXTheory

from ..encode.facts import Encoding
from ..record import record


@record
class Answer:
    """An answer set with the values of its numeric variables."""
    atoms: list[clingo.Symbol]
    values: dict[str, Fraction]

    def occurs(self) -> list[tuple[clingo.Symbol, int]]:
        return [(a.arguments[0], a.arguments[1].number) for a in self.atoms
                if a.name == "occurs"]


class _Options(Application):
    """Sets a theory's options through clingo's option parser: clingo-lpx 1.3's
    ``configure`` passes ``propagate-bounds`` a pointer to the wrong field."""
    program_name = "casplan"

    def __init__(self, theory: ClingoLPXTheory):
        self.theory = theory

    def register_options(self, options) -> None:
        self.theory.register_options(options)

    def main(self, control, files) -> None:
        pass


# Bound propagation derives, from the rows whose bounds changed, which other
# constraints can no longer hold: a number of active sources that would
# overfill or empty a fluent is ruled out at once, not each by an LP conflict
# of its own (bench/results/tight/NOTES.md)
THEORY_OPTIONS = ("--propagate-bounds=changed",)


def _configure(theory: ClingoLPXTheory, options: tuple[str, ...]) -> None:
    """Give ``theory`` its command-line ``options`` (before it is registered)."""
    if options:
        clingo_main(_Options(theory), ["--outf=3", *options])


class IncrementalSolver:
    """clingo + clingo-lpx over growing horizons of one encoding.

    With ``threads`` above 1, clingo searches with that many solver threads
    (``--parallel-mode``, each thread its own configuration), from the first
    search that comes after one that took ``parallel_after`` seconds or more on
    fewer: a quick search gains nothing from more threads, which each start
    clingo-lpx's tableau and the theories' checks afresh; and, when threads
    are added so, never where the non-linear theory checks the answers. The
    theories keep their state per thread (clingo passes its id to every
    callback)."""

    threads = 1                      # the solver threads of the next search
    searched_with = 1                # ... and of the last one

    def __init__(self, encoding: Encoding, arguments: list[str] = (), threads: int = 1,
                 parallel_after: float = 0.0, theory_options: tuple[str, ...] = THEORY_OPTIONS):
        self.most_threads, self.parallel_after = threads, parallel_after
        if parallel_after <= 0:
            self.threads = threads
        # the control is set first so that it is also freed first: freeing the
        # theory while a control still refers to it can crash the process at exit
        self.control = clingo.Control(["--warn=none", f"--parallel-mode={self.threads}", *arguments])
        self.theory = ClingoLPXTheory()
        derived = encoding.conditions.derive.by_ident
        nonlinear = bool(encoding.flows.nonlinear or derived)
        if nonlinear:
            if parallel_after > 0:
                # the non-linear theory checks answers in Python, one thread at a
                # time, and each thread checks its own: more threads only repeat
                # the checks (measured in bench/results/threads)
                self.most_threads = 1
        else:
            # a bound the search asserts on a variable or row makes the bounds on
            # it that contradict it false at once, instead of each being found by
            # a simplex conflict: far fewer pivots where the simplex takes all
            # the time; where the non-linear theory checks the answers, it only
            # moves the search to other answers to check (set after the
            # options, which clingo's option parser sets as a whole)
            _configure(self.theory, theory_options)
            self.theory.configure("propagate-conflicts", "yes")
        self.theory.register(self.control)
        self.nonlinear = self.approximation = None
        # clingo-lpx writes the text of a value into a buffer that its solver
        # threads share: where the non-linear theory reads values during the
        # search (one thread's check beside another's model), reads take turns
        self._reading = contextlib.nullcontext()
        if nonlinear:
            import threading        # only here: importing it costs every run 0.3 ms
            self._reading = threading.Lock()
            # lazy: the non-linear theory's modules take 10 ms to import, and linear tasks never need them
            from .nonlinear import NonlinearTheory
            if encoding.flows.approximate:
                from .approximate import Approximation
                self.approximation = Approximation(encoding.flows)
            self.nonlinear = NonlinearTheory(encoding.flows, self.linear_values,
                                             self.approximation, derived)
            self.control.register_propagator(self.nonlinear)
        started = time.perf_counter()
        # clingo-lpx's AST rewriting leaves these programs as they are (and, run
        # for many theories in one process, crashes): the text goes in directly
        self.control.add("base", [], encoding.program())
        self.ground([("base", []), ("state", [0])])
        self.setup_time = time.perf_counter() - started
        self.horizon = -1            # the last step grounded
        self.asked: int | None = None  # the horizon whose goal check is on
        self.encoding = encoding
        # parts of step t added after the encoding, grounded at every step: role -> name
        self.standing: dict[str, str] = {}

    def extend(self, horizon: int, parts: list[tuple[str, list[int]]] = (),
               deadline: float | None = None) -> float:
        """Ground up to step ``horizon``, plus extra program parts; grounding time.
        Past the ``deadline`` (a perf_counter time) it stops between steps, and
        the horizon is left unfinished: clingo cannot stop within a grounding."""
        started = time.perf_counter()
        while self.horizon < horizon:
            if deadline is not None and time.perf_counter() >= deadline:
                return time.perf_counter() - started
            t = self.horizon = self.horizon + 1
            self.ground([("step", [t]), *((part, [t]) for part in self.encoding.step_parts),
                         ("state", [t + 1]), ("check", [t]),
                         *((part, [t]) for part in self.standing.values())])
        if parts:
            self.ground(parts)
        if self.asked is not None and self.asked != horizon:
            # released, not just set false: horizons only grow, and clingo then
            # drops the old goal checks, whose constraints otherwise stay in
            # clingo-lpx's tableau and slow every later search several times
            self.control.release_external(_query(self.asked))
        self.control.assign_external(_query(horizon), True)
        self.asked = horizon
        self.theory.prepare(self.control)
        return time.perf_counter() - started

    def ground(self, parts: list[tuple[str, list[int]]]) -> None:
        self.control.ground([(name, [clingo.Number(a) for a in args]) for name, args in parts])

    def refine(self, text: str, parts: list[tuple[str, list[int]]]) -> None:
        """Add program text and ground its parts at the current horizon."""
        self.control.add("base", [], text)
        self.extend(self.asked, parts)

    def stand(self, role: str, name: str, text: str, guard: str | None = None) -> None:
        """Add the part ``name`` of step t (``text``, with its ``#program``
        line) from now on, at the steps grounded so far and at every later one,
        in place of the previous part of the same ``role``: the metric bound of
        ``plan --optimise`` only tightens, and the part it replaces stays
        grounded at the earlier steps, implied by the new one. A ``guard`` (an
        external atom of the text) is made true; ``withdraw`` makes it false."""
        self.control.add("base", [], text)
        self.standing[role] = name
        self.ground([(name, [t]) for t in range(self.horizon + 1)])
        if guard is not None:
            self.control.assign_external(clingo.parse_term(guard), True)
        self.theory.prepare(self.control)

    def withdraw(self, role: str, guard: str) -> None:
        """Give up the part of ``role`` for good: its guard becomes false."""
        del self.standing[role]
        self.control.release_external(clingo.parse_term(guard))

    def optimise(self, objective) -> None:
        """Let clingo-lpx give each answer set the best values for ``objective``
        (casplan/encode/objective.py), from now on."""
        self.control.add("base", [], objective.directive())
        self.ground([("base", [])])
        self.stand("objective", "metric_value", objective.tracking("metric_value"))

    def solve(self, timeout: float | None = None) -> tuple[str, Answer | None, float]:
        """Search for one answer set: ('sat', answer) or ('unsat' | 'timeout', None)."""
        started = time.perf_counter()
        self.searched_with = self.threads
        found: list[Answer] = []

        def on_model(model: clingo.Model) -> bool:
            with self._reading:
                self.theory.on_model(model)
            solved = self.nonlinear and self.nonlinear.solution(model.thread_id)
            values = solved or self.linear_values(model.thread_id)
            found.append(Answer(model.symbols(shown=True), values))
            return False

        # solved in this thread, so that the theories' callbacks run in it too (Z3
        # imported in clingo's solving thread blocks the interpreter's exit); a
        # timer interrupts the search at the time limit
        timer = None
        if self.nonlinear is not None:
            self.nonlinear.deadline = None if timeout is None else started + timeout
        if timeout is not None:
            import threading        # only here: importing it costs every run 0.3 ms
            timer = threading.Timer(timeout, self.control.interrupt)
            timer.start()
        try:
            result = self.control.solve(on_model=on_model)
        finally:
            if timer is not None:
                timer.cancel()
        elapsed = time.perf_counter() - started
        if elapsed >= self.parallel_after and self.threads < self.most_threads:
            self.threads = self.most_threads
            self.control.configuration.solve.parallel_mode = str(self.threads)
        if found:
            return "sat", found[0], elapsed
        return ("timeout" if result.interrupted else "unsat"), None, elapsed

    def linear_values(self, thread: int) -> dict[str, Fraction]:
        """clingo-lpx's assignment in solver thread ``thread``, by variable name."""
        with self._reading:
            return {str(k): Fraction(v.string) for k, v in self.theory.assignment(thread)}

    def solve_ending_by_waiting(self, timeout: float | None) -> bool:
        """Whether the current horizon has a plan once the plan may end by
        waiting after its last happening (base.lp, end_by_waiting)."""
        wait = clingo.Function("end_by_waiting")
        self.control.assign_external(wait, True)
        try:
            return self.solve(timeout)[0] == "sat"
        finally:
            self.control.assign_external(wait, False)

    def statistics(self) -> dict:
        stats = self.control.statistics
        lp = stats.get("problem", {}).get("lp", {})
        solving = stats.get("solving", {}).get("solvers", {})
        out = {"atoms": int(lp.get("atoms", 0)), "rules": int(lp.get("rules", 0)),
               "choices": int(solving.get("choices", 0)),
               "conflicts": int(solving.get("conflicts", 0))}
        if self.nonlinear is not None:
            out.update({f"z3 {k}" if not k.startswith("z3") else k: v
                        for k, v in self.nonlinear.statistics().items()})
        return out


def _query(horizon: int) -> clingo.Symbol:
    return clingo.Function("query", [clingo.Number(horizon)])

