"""An answer of the solver, decoded once: the steps with their times, the
happenings chosen at each step, the copies of durative actions with the steps
they start and end at, and the flow contexts each step used. The timed plan
(``timed_plan``) and the refinements (casplan/refine/expansion.py) both read
this record, never the atoms or the variables' names.
"""
from __future__ import annotations

from fractions import Fraction

import clingo

from ..encode.facts import Encoding
from ..plan import Plan, PlanStep
from ..record import record
from ..solve.lpx import Answer


@record(frozen=True)
class Step:
    """Step ``index`` of the answer, from ``start`` to ``end`` (tstart, tend)."""
    index: int
    start: Fraction
    end: Fraction


@record(frozen=True)
class Happening:
    """``occurs(term, step)``: an operator of the encoding (an action, a til)
    or a durative action's start or end happens at the end of ``step``."""
    term: clingo.Symbol
    step: int


@record(frozen=True)
class Copy:
    """``ends(term, start, end)``: the copy of durative action ``term`` that
    starts at step ``start`` ends at step ``end``."""
    term: clingo.Symbol
    start: int
    end: int


@record(frozen=True)
class Inflow:
    """``inflow(context, step)``: the flow context numbered ``context`` of the
    encoding contributed during ``step``."""
    context: int
    step: int


@record(frozen=True)
class Decoded:
    steps: tuple[Step, ...]
    happenings: tuple[Happening, ...]
    copies: tuple[Copy, ...]
    inflows: tuple[Inflow, ...]


def decode(answer: Answer) -> Decoded:
    """The answer's steps, happenings, copies and inflows (its shown atoms and
    the values of its time variables)."""
    happenings, copies, inflows = [], [], []
    for atom in answer.atoms:
        args = atom.arguments
        if atom.name == "occurs":
            happenings.append(Happening(args[0], args[1].number))
        elif atom.name == "ends":
            copies.append(Copy(args[0], args[1].number, args[2].number))
        elif atom.name == "inflow":
            inflows.append(Inflow(args[0].number, args[1].number))
    return Decoded(_steps(answer.values), tuple(happenings), tuple(copies), tuple(inflows))


def _steps(values: dict[str, Fraction]) -> tuple[Step, ...]:
    """Steps 0, 1, ... as far as the answer has their times."""
    steps: list[Step] = []
    while True:
        index = clingo.Number(len(steps))
        end = values.get(str(clingo.Function("tend", [index])))
        if end is None:
            return tuple(steps)
        steps.append(Step(len(steps), values[str(clingo.Function("tstart", [index]))], end))


def timed_plan(encoding: Encoding, decoded: Decoded) -> Plan:
    """The timed plan of an answer: planned happenings at the end times of
    their steps; each copy of a durative action lasts from its start to its own
    end (copies that overlap end in any order). Where the plan may end by
    waiting, it ends at the end of the last step, if that is after its last
    happening."""
    ends = [s.end for s in decoded.steps]
    operators = encoding.operators
    steps = [PlanStep(ends[h.step], operators[str(h.term)].name) for h in decoded.happenings
             if str(h.term) in operators]
    steps += [PlanStep(ends[c.start], operators[str(c.term)].name, ends[c.end] - ends[c.start])
              for c in decoded.copies]
    found = Plan(tuple(sorted(steps, key=lambda p: (p.time, p.name))))
    if encoding.options.end_by_waiting and ends[-1] > found.makespan():
        return Plan(found.steps, ends[-1])
    return found
