"""The metric as a bound on the encoding, for ``plan --optimise``.

A plan's metric is a linear expression over the fluents of the state the goal
is checked in (``v_initial(N,t+1)`` at horizon t) and ``total-time``, the time
of its last happening (``tend(t)``: steps after the last happening take no
time). Once a plan with value ``m`` is known, a better one must have a value at
least ``improvement`` better: ``metric <= m - improvement`` when minimising
(``>=`` and ``+`` when maximising), a constraint of the goal check; the
planner also tries bounds further below, each guarded by an external atom, and
gives them up when no plan meets them. A problem without a metric is taken to
minimise total-time.

The bound alone makes every next plan only just better where the metric depends
on continuous choices (a car that could brake a little earlier): so clingo-lpx
is also given the metric as its objective (``&minimize``), and the values it
returns for an answer set are the best for that set's happenings; the bound
then asks for other happenings. clingo-lpx's objective is a directive (no
body), so it is put on one variable that the goal check of the current horizon
ties to the metric.
"""
from __future__ import annotations

from fractions import Fraction

from ..errors import UnsupportedError
from ..record import record
from ..expr import linear_form
from ..task.model import TOTAL_TIME, Metric, Task
from .facts import Encoding
from .names import integer

MINIMISE_TOTAL_TIME = Metric("minimize", TOTAL_TIME)


@record(frozen=True)
class Objective:
    """The task's metric as ``sum(coeffs) + constant``, over the encoding's terms."""
    metric: Metric
    coeffs: tuple[tuple[str, Fraction], ...]     # ASP term of horizon t -> coefficient
    constant: Fraction

    @property
    def minimise(self) -> bool:
        return self.metric.direction == "minimize"

    def describe(self) -> str:
        return str(self.metric)

    def cost(self, value: Fraction) -> Fraction:
        """What the search lowers: the value, or its negation when maximising."""
        return value if self.minimise else -value

    def bound(self, cost: Fraction, name: str, guard: str | None = None) -> str:
        """The text of a program part of step t, ``name``, whose goal check asks
        for a plan of at most ``cost``; with a ``guard``, only while that external
        atom is true (a bound tried and then given up)."""
        value = cost if self.minimise else -cost
        head = f"#program {name}(t).\n"
        condition = ""
        if guard is not None:
            head += f"#external {guard}.\n"
            condition = f", {guard}"
        return head + (f"&sum{{ {self._elements()} }} {self._relation} "
                       f"{_number(value - self.constant)} :- query(t), J = t+1{condition}.\n")

    def directive(self) -> str:
        """clingo-lpx's objective, on the variable ``metric_value`` (base part)."""
        return f"&{'minimize' if self.minimise else 'maximize'}{{ metric_value }}.\n"

    def tracking(self, name: str) -> str:
        """The part of step t, ``name``, that ties ``metric_value`` to the metric
        at the current horizon, from the side the objective pushes it to."""
        return (f"#program {name}(t).\n&sum{{ {self._elements()}; -metric_value }} "
                f"{self._relation} {_number(-self.constant)} :- query(t), J = t+1.\n")

    @property
    def _relation(self) -> str:
        return "<=" if self.minimise else ">="

    def _elements(self) -> str:
        return "; ".join(f"{_number(c)}*{term}" for term, c in self.coeffs)


def objective(encoding: Encoding) -> Objective:
    """The metric of the encoded task (minimise total-time where it has none);
    UnsupportedError for a metric the linear bound cannot express."""
    task: Task = encoding.task
    metric = task.metric or MINIMISE_TOTAL_TIME
    form = linear_form(metric.expr)
    if form is None:
        raise UnsupportedError(f"--optimise: the metric {metric.expr} is not linear; only "
                               "linear metrics can be optimised", task.problem_file)
    coeffs, constant = form
    fluents = set(task.fluents)
    terms: list[tuple[str, Fraction]] = []
    for fluent, coeff in coeffs.items():
        if fluent == TOTAL_TIME:
            terms.append(("tend(t)", coeff))
        elif fluent in task.static_values:
            constant += coeff * task.static_values[fluent]
        elif fluent in fluents:
            terms.append((f"v_initial({encoding.conditions.fluent(fluent)},J)", coeff))
        else:
            raise UnsupportedError(f"--optimise: the metric reads {fluent}, which has no "
                                   "value in the plan's final state", task.problem_file)
    if not terms:
        raise UnsupportedError(f"--optimise: the metric {metric.expr} is the same for every "
                               "plan", task.problem_file)
    return Objective(metric, tuple(sorted(terms)), constant)


def _number(value: Fraction) -> str:
    """A rational as a clingo-lpx theory term."""
    value = Fraction(value)
    text = integer(value.numerator)
    return text if value.denominator == 1 else f"{text}/{integer(value.denominator)}"
