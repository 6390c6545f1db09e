"""Refining the encoding where the validator rejected a candidate plan.

An invariant (an over-all condition or a global constraint) found false inside
a step becomes a checkpoint: the condition is required on the fluent values at
that instant of the step (``#program expansion`` in base.lp). Any other
rejection forbids the candidate's happenings, so that the search moves on; the
linear encoding is exact for conjunctive conditions, so only disjunctive or
otherwise non-convex invariants should ever need the first kind.
"""
from __future__ import annotations

from fractions import Fraction

from .facts import Encoding
from .names import rational


def refinement(encoding: Encoding, answer, report, count: int) -> tuple[str, list]:
    """Program text and the parts to ground for refinement number ``count``."""
    part = f"refinement_{count}"
    point = _checkpoint(encoding, answer, report)
    if point is None:
        body = ", ".join(f"occurs({h},{t})" for h, t in answer.occurs()
                         if h.name in ("start", "end") or str(h) in encoding.operators)
        return f"#program {part}.\n:- {body}.\n", [(part, [])]
    step, fraction, source = point
    cond = encoding.conditions.condition(report.condition)
    text = f"#program {part}.\n" + "\n".join(encoding.conditions.take_new()) + \
        f"\ncheckpoint({count},{cond},{source},{rational(fraction)}).\n"
    return text, [(part, []), ("expansion", [count, step])]


def _checkpoint(encoding: Encoding, answer, report):
    """(step, fraction of it, source term) of an invariant that fails inside a step."""
    if report.category != "invariant" or report.instant is None or report.condition is None:
        return None
    instant = Fraction(report.instant)
    for name, start in answer.values.items():
        if not name.startswith("tstart("):
            continue
        step = int(name[7:-1])
        end = answer.values[f"tend({step})"]
        if start < instant < end:
            fraction = ((instant - start) / (end - start)).limit_denominator(10**6)
            source = encoding.terms.get((report.source or "").strip("()"), "invariant")
            if 0 < fraction < 1:
                return step, fraction, source
    return None
