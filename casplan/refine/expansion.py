"""Refining the encoding where the validator rejected a candidate plan: what
the encoding gets (a ``Refinement``) is decided here, from the decoded answer
(casplan/refine/answer.py) and the validator's report.

The encoding checks conditions at the two ends of each step; with non-linear
change a condition can be false in between while true at both ends. So, from
the validator's report and its trace:

- an invariant (over-all condition, global constraint) false inside a step,
- an event that fired, or a process that started or stopped, inside a step,
  which the candidate did not foresee (its numeric conditions crossed their
  bounds and back within the step)

become a checkpoint at that instant, tstart + f * (tend - tstart) for the
fraction f of the step: the fluents there become numeric variables whose
value is the step's flow at f of its duration, and the condition is required
on them (``#program expansion`` in base.lp; paper, section 4). A rejection of
a plan whose flows were discretised refines the discretisation instead
(``discretise``), and any other rejection forbids the candidate's happenings,
so that the search moves on.

A candidate the validator accepts with its exact rational times may still fail
once its times are printed in decimal (a refuel ends with the tank exactly
full): the required comparison it broke then gets room (``room``), and the
search looks for a plan that meets it with room to spare.

In a discretised step, an event or switch just before the step's end is the
flow's error at the end (the true flow crossed where the approximate one did
not): checkpoints there would change nothing, the discretisation is refined.
One just after the step's start is mostly a real crossing (descent p17: a
second thrust starts as the lander is 1.7 m above the ground; it rises 60 m
further before the thrusts turn it back), and gets checkpoints like any
other; only when the same step crosses there again after those checkpoints
(``seen``) is it taken for the flow's error and the discretisation refined.
A context whose contribution is integrated exactly (``Context.integral``,
no sub-steps) is not discretised: a finer resolution
changes nothing for it.
"""
from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING, Literal

from ..encode.conditions import Linear, requirement, with_room
from ..encode.facts import Encoding
from ..encode.names import rational
from ..errors import UnsupportedError
from ..expr import Compare, Not, push_negation
from ..record import field, record
from ..validate.report import Report
from .answer import Decoded, Step

if TYPE_CHECKING:       # a type only: the module is loaded for tasks with discretised flows
    from ..solve.approximate import Approximation


EDGE = Fraction(1, 1000)    # fractions this close to a step's ends are its ends
# Checkpoints for an event or process switch the candidate did not foresee: at
# its instant and evenly between there and the end of the step. A condition that
# crossed its bound inside a step mostly stays crossed for a while, and a single
# checkpoint only moves the crossing a little further each time, so one
# expansion puts several where the next crossings would creep to.
POINTS = 4


Kind = Literal["checkpoint", "discretise", "room", "forbid"]
KINDS: tuple[Kind, ...] = ("checkpoint", "discretise", "room", "forbid")


@record
class Refinement:
    """A decision: expand at an instant (``checkpoint``: program ``text`` whose
    ``parts`` are grounded), make the discretised flows finer (``discretise``:
    no text), give a requirement room (``room``) or forbid the candidate's
    happenings (``forbid``)."""
    kind: Kind
    text: str = ""
    parts: list = field(default_factory=list)


class Refiner:
    """The refinements of one planning run: what each rejected candidate gets,
    with what earlier refinements did (the switches that got checkpoints, the
    room each requirement got)."""

    def __init__(self, encoding: Encoding, approximation: Approximation | None):
        self.encoding, self.approximation = encoding, approximation
        self.seen: dict = {}      # where unforeseen switches got checkpoints (refinement)
        self.rooms: dict = {}     # requirements given room (room)

    def rejected(self, decoded: Decoded, report: Report, count: int) -> Refinement:
        """The refinement after ``report`` rejected the candidate; a finer
        discretisation once the discretisation can be refined no more is a
        forbidden candidate instead."""
        step = refinement(self.encoding, decoded, report, count, self.seen)
        if step.kind == "discretise" and not self.approximation.refine():
            return forbid(self.encoding, decoded, count)
        return step

    def unprintable(self, report: Report, count: int) -> Refinement | None:
        """Room for what the printed candidate broke (``report``), or None where
        room cannot help."""
        return room(self.encoding, report, count, self.rooms)

    def forbid(self, decoded: Decoded, count: int) -> Refinement:
        return forbid(self.encoding, decoded, count)


def refinement(encoding: Encoding, decoded: Decoded, report: Report, count: int,
               seen: dict | None = None) -> Refinement:
    """What to add for refinement number ``count`` after ``report`` rejected ``decoded``
    (its checkpoints are numbered from ``count * POINTS``); ``seen`` (kept by the
    caller across refinements): (step, event or process) -> the fractions of the
    unforeseen switches that got checkpoints."""
    part = f"refinement_{count}"
    first = count * POINTS
    steps = decoded.steps
    points, source = _invariant(encoding, report, steps)
    approximate = _approximate_steps(encoding, decoded)
    if points and _repeated(points, report, seen):
        # the checkpoint there changed nothing: the flow's error let the
        # candidate through (a finer discretisation), or it met the
        # invariant there too closely for the validator's floats
        return Refinement("discretise") if points[0][0] in approximate else \
            forbid(encoding, decoded, count)
    if points:
        cond = encoding.conditions.condition(report.condition)
        text = "\n".join(encoding.conditions.take_new()) + "".join(
            f"\ncheckpoint({first + k},{cond},{source},{rational(fraction)})."
            for k, (_, fraction) in enumerate(points))
        return Refinement("checkpoint", f"#program {part}.\n{text}\n",
                          [(part, [])] + [("expansion", [first + k, step])
                                          for k, (step, _) in enumerate(points)])
    point = _unforeseen(encoding, report, steps)
    if point is not None and not (point[0] in approximate and _flow_error(point, seen)):
        step, fraction, term = point
        if seen is not None:
            seen.setdefault((step, term), []).append(fraction)
        fractions = [fraction + (1 - fraction) * Fraction(k, POINTS) for k in range(POINTS)]
        facts = "".join(f"checkpoint_must({first + k},{t},{rational(f)}).\n"
                        for k, f in enumerate(fractions) for t in encoding.pieces.get(term, (term,)))
        return Refinement("checkpoint", f"#program {part}.\n{facts}",
                          [(part, [])] + [("expansion", [first + k, step]) for k in range(POINTS)])
    if approximate:
        return Refinement("discretise")
    return forbid(encoding, decoded, count)


# Room given to a requirement that a plan met too closely to survive printing:
# the first is far above the error of times printed with 9 decimals; each time
# the same requirement breaks again, it gets ROOM_GROWTH times more, up to MAX_ROOM.
FIRST_ROOM = Fraction(1, 10**6)
ROOM_GROWTH = 100
MAX_ROOM = Fraction(1, 100)


def room(encoding: Encoding, report: Report, count: int, rooms: dict) -> Refinement | None:
    """Room for the required comparison that ``report`` (of the plan as
    printed) found false: the comparison is required again, ``rooms[its lin]``
    inside its bound, wherever it is required (a further ``num`` of each
    condition with it). None where that cannot help: the violation is no
    linear requirement of the encoding, an equality, or already had MAX_ROOM.
    ``rooms`` (kept by the caller): lin id -> room given so far."""
    base = _requirement(encoding, report)
    if base is None:
        return None
    conds = encoding.conditions
    ident = conds.lins[base]
    size = rooms[ident] * ROOM_GROWTH if ident in rooms else FIRST_ROOM
    wider = with_room(base, size)
    if wider is None or size > MAX_ROOM:
        return None
    rooms[ident] = size
    kept = conds.lin(wider, plain=True)
    part = f"refinement_{count}"
    rules = "".join(
        f"&sum{{ P/Q*X : coef({kept},N,P,Q), var_at(W,T,N,X) }} {op} R/S :- "
        f"need({kept},W,T), lin({kept},{kind},R,S).\n" for kind, op in (("le", "<="), ("ge", ">=")))
    text = ("\n".join(conds.take_new()) + f"\nnum(C,K,{kept}) :- num(C,K,{ident}).\n"
            f"need({kept},W,T) :- chosen(C,K,W,T), num(C,K,{kept}).\n" + rules)
    return Refinement("room", f"#program {part}.\n{text}", [(part, [])])


def _requirement(encoding: Encoding, report: Report) -> Linear | None:
    """The linear requirement of the encoding that ``report`` found violated."""
    cond = report.condition
    if isinstance(cond, Not):
        cond = push_negation(cond)
    if report.category not in ("precondition", "invariant", "goal-not-satisfied") \
            or not isinstance(cond, Compare):
        return None
    try:
        linear = requirement(cond, encoding.options.margin, encoding.conditions.derive)
    except UnsupportedError:
        return None
    return linear if isinstance(linear, Linear) and linear in encoding.conditions.lins else None



def forbid(encoding: Encoding, decoded: Decoded, count: int) -> Refinement:
    """A constraint against the candidate's happenings (operators, starts and ends)."""
    part = f"refinement_{count}"
    body = ", ".join(f"occurs({h.term},{h.step})" for h in decoded.happenings
                     if h.term.name in ("start", "end") or str(h.term) in encoding.operators)
    return Refinement("forbid", f"#program {part}.\n:- {body}.\n", [(part, [])])


def _inside(steps: tuple[Step, ...], instant: Fraction) -> tuple[int, Fraction] | None:
    """The step with ``instant`` strictly inside it, and the fraction there."""
    for step in steps:
        if step.start < instant < step.end:
            fraction = ((instant - step.start) / (step.end - step.start)).limit_denominator(10**6)
            if 0 < fraction < 1:
                return step.index, fraction
    return None


NEAR = 50 * EDGE            # of an end of a discretised step: see _flow_error


def _flow_error(point, seen: dict | None) -> bool:
    """Whether the unforeseen switch ``point`` (step, fraction, term) of a
    discretised step is taken for the flow's error: just before the end, or
    just after the start where that step already had checkpoints for one."""
    step, fraction, term = point
    if fraction > 1 - NEAR:
        return True
    return fraction < NEAR and (seen is None or
                                any(f < NEAR for f in seen.get((step, term), ())))


def _repeated(points: list[tuple[int, Fraction]], report: Report, seen: dict | None) -> bool:
    """Whether the invariant's first failure inside a step is where an
    earlier refinement put a checkpoint for it (recorded in ``seen``): the
    candidate met it there, and the validator found it false all the same
    (met at the checkpoint only to within the validator's floats). In a
    long step, failures within EDGE of each other as fractions may lie
    seconds apart: the candidate is then forbidden, which loses it but
    claims nothing."""
    if seen is None:
        return False
    step, fraction = points[0]
    earlier = seen.setdefault((step, str(report.condition)), [])
    repeated = any(abs(fraction - f) <= EDGE for f in earlier)
    earlier.extend(f for _, f in points)
    return repeated


def _invariant(encoding: Encoding, report: Report, steps: tuple[Step, ...]):
    """The (step, fraction) points inside steps where an invariant failed, and
    its source term: the instant it became false and the validator's witness,
    where it is false. The first instant is mostly where the candidate's flow
    met the bound, and a checkpoint there alone only moves the crossing a
    little; the witness is further in (or the only point inside a step, where
    the invariant failed from a step's start on)."""
    if report.category != "invariant" or report.instant is None or report.condition is None:
        return [], None
    points = []
    for instant in (report.instant, report.witness):
        found = None if instant is None else _inside(steps, Fraction(instant))
        if found is not None and found not in points:
            points.append(found)
    source = encoding.terms.get((report.source or "").strip("()"), "invariant")
    return points, source


def _unforeseen(encoding: Encoding, report: Report, steps: tuple[Step, ...]):
    """(step, fraction, term) of the first event or process switch in the
    validator's trace that happened inside a step of the candidate."""
    names = encoding.conditions.names
    for entry in report.trace:
        if entry.what not in ("events", "process start", "process stop"):
            continue
        found = _inside(steps, Fraction(entry.time))
        if found is not None and EDGE < found[1] < 1 - EDGE:
            return (*found, names.ground(entry.names[0].strip("()")))
    return None


def _approximate_steps(encoding: Encoding, decoded: Decoded) -> set[int]:
    """Steps in which the candidate used a discretised flow (not one that is
    polynomial, nor one integrated exactly)."""
    contexts = encoding.flows.contexts
    return {i.step for i in decoded.inflows if contexts[i.context].discretised}
