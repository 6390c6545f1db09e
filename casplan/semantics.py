"""The two readings of a PDDL+ plan that casplan plans and validates for
(DESIGN.md, Validation), as one record that the encoder, the planner and the
validator all take.

- ``val`` (the default): VAL's reading. Every comparison at a time point holds
  within a fixed slack of 1e-4, crossings within 0.01 after a time point are
  not seen (VAL's "remove small roots"), and the plan ends at its last happening.
  No event may be enabled in the initial state: VAL refuses every plan with a
  happening (a step or a timed initial literal) if one is ("Event
  preconditions are not permitted to be satisfied in the initial state",
  ``Events::triggerDiscreteEvents``); a plan without happenings it judges by
  the goal in the initial state alone, firing nothing. After a happening VAL
  starts and fires only what the happening's changes offer, and of a
  function changed at several instances only one instance's
  (casplan/validate/triggers.py): the encoding keeps such changes apart.
- ``exact``: the reading of ENHSP, Patty and Nyx. Comparisons are exact
  (``(> x 0)`` is false at ``x = 0``), up to the rounding of the validator's
  floating-point arithmetic (``EXACT_TOLERANCE``: a value within it of the
  bound counts as on the bound, so ``<=``, ``>=`` and ``=`` hold there and
  ``<``, ``>`` do not); every crossing counts; an event that continuous
  change enables at the instant of a happening fires before the happening (as
  ENHSP and Patty apply them: the events after each wait, then the actions;
  VAL fires it after the happening); and the plan may end by waiting after its
  last happening until a time ``T`` (its last line ``T: @PlanEND``) at which
  the goal holds, in the state that the processes and events reach by then.
  The events enabled in the initial state fire at time 0, before the plan's
  first happening. A process runs on the open interval where its condition
  holds: one whose strict comparison sits on its bound at an instant and holds
  right after it runs from that instant (``open_intervals``).

Both keep time continuous.
"""
from __future__ import annotations

from fractions import Fraction

from .record import record

# relative to the larger of 1 and the magnitudes compared
EXACT_TOLERANCE = 1e-9


@record(frozen=True)
class Semantics:
    name: str
    slack: Fraction              # how far a comparison at a point may miss its bound
    ignored_roots: float         # crossings this soon after a time point are not seen
    events_first: bool           # events enabled at a happening's instant fire before it
    end_by_waiting: bool         # a plan may end after its last happening, at @PlanEND
    initial_events: bool         # events enabled in the initial state fire (or forbid plans)
    val_triggers: bool           # after a happening, only what VAL's Events.cpp offers
    open_intervals: bool         # a process runs while its condition holds after an instant


VAL = Semantics("val", Fraction(1, 10_000), 0.01, False, False, False, True, False)
EXACT = Semantics("exact", Fraction(0), 0.0, True, True, True, False, True)
SEMANTICS = {s.name: s for s in (VAL, EXACT)}


def semantics(name: str) -> Semantics:
    """The semantics called ``name`` (ValueError for another name)."""
    try:
        return SEMANTICS[name]
    except KeyError:
        raise ValueError(f"unknown semantics {name!r} (known: {', '.join(SEMANTICS)})") from None
