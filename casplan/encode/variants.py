"""What the encoding variants add to the basic encoding (paper, Tables 1 and 2),
in domain-independent forms.

- ``estim``: numeric fluents whose values are determined without the constraint
  solver are computed by ASP rules. Here: discrete fluents (changed only by
  instantaneous effects) whose every change assigns, increases or decreases a
  constant, tracked as integers (value times a scale that makes every constant
  involved integral); comparisons on one such fluent become ASP tests.
- ``heur``: the paper starts the generator at time 0. Generalised: a happening
  that is the only achiever of a goal atom (so every plan contains it) and whose
  Boolean precondition holds initially is preferred at step 0 (clingo's domain
  heuristic: a preference, never a constraint).
"""
from __future__ import annotations

from fractions import Fraction
from math import lcm

from ..expr import Compare, Fluent, atoms_of, comparisons_of, linear_form
from ..task.analysis import conditions
from ..task.model import DurativeAction, Task
from .conditions import dnf, linear
from .names import INT_LIMIT


def tracked_fluents(task: Task, constants: list[Fraction]) -> dict[Fluent, int]:
    """Discrete fluents with constant changes and the scale of each; ``constants``
    are extra offsets (margin, slack) that bounds may be shifted by."""
    values: dict[Fluent, list[Fraction]] = {f: [task.init_values[f]] if f in task.init_values else []
                                            for f, kind in task.fluent_class.items() if kind == "discrete"}
    for effect in task.effects():
        for a in effect.numeric:
            if a.fluent not in values:
                continue
            form = linear_form(a.value)
            if a.op not in ("assign", "increase", "decrease") or form is None or form[0]:
                del values[a.fluent]
            else:
                values[a.fluent].append(form[1])
    for _, cond in conditions(task):
        for cmp in comparisons_of(cond):
            form = linear(cmp) if _linear(cmp) else None
            if form and len(form[0]) == 1:
                (f, c), = form[0].items()
                if f in values:
                    values[f].append(form[1] / c)
    scales = {}
    for f, vs in values.items():
        scale = lcm(*(Fraction(v).denominator for v in vs + constants))
        if all(abs(v * scale) <= INT_LIMIT // 4 for v in vs):
            scales[f] = scale
    return scales


def _linear(cmp: Compare) -> bool:
    return linear_form(cmp.difference()) is not None


def landmarks(task: Task) -> list:
    """Actions and durative actions every plan needs that can start in the initial state."""
    forms = dnf(task.goal)
    if len(forms) != 1:
        return []
    needed = [lit[0] for lit in forms[0]
              if not isinstance(lit, Compare) and lit[1] and lit[0] not in task.init_true]
    found = []
    for atom in needed:
        achievers = [a for a in task.actions if atom in a.effect.add]
        achievers += [d for d in task.durative_actions
                      if atom in d.start_effect.add or atom in d.end_effect.add]
        achievers += [e for e in (*task.events, *task.timed_literals) if atom in e.effect.add]
        if len(achievers) == 1 and not hasattr(achievers[0], "time") and \
                not any(achievers[0] is e for e in task.events):
            op = achievers[0]
            pre = op.at_start if isinstance(op, DurativeAction) else op.precondition
            if all((a in task.init_true) == positive for a, positive in atoms_of(pre)):
                found.append(op)
    return found
