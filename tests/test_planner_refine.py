"""Refinement after a rejected candidate (paper, section 4): a checkpoint inside a
step constrains the fluents there; any other rejection forbids the candidate."""
from fractions import Fraction

import pytest

from casplan.encode.facts import encode
from casplan.refine.answer import Decoded, Step, decode, timed_plan
from casplan.refine.expansion import POINTS, refinement
from casplan.solve.lpx import IncrementalSolver
from casplan.expr import Compare, num
from casplan.validate import read_plan, validate
from casplan.validate.report import Report
from tests.helpers import FUEL, assert_valid, generator_task, solve, task_of


def first_answer(solver, horizon):
    solver.extend(horizon)
    status, answer, _ = solver.solve(30)
    return status, answer


@pytest.mark.parametrize("bound", [400, 500])
def test_checkpoint_constrains_the_fluents_inside_a_step(bound):
    """At 3 steps every plan refuels at 0, so the fuel is 495 half-way through
    the last step: a checkpoint asking for 400 keeps the plan, 500 rules it out."""
    encoding = encode(generator_task(fuel=960, tanks=("tank1", "tank2")))
    solver = IncrementalSolver(encoding)
    status, answer = first_answer(solver, 2)
    assert status == "sat"
    start, end = answer.values["tstart(2)"], answer.values["tend(2)"]
    instant = start + (end - start) / 2
    condition = Compare(">=", FUEL, num(bound))
    report = Report(False, "invariant", "made up", time=end, condition=condition,
                    source="(generate gen)", instant=float(instant))
    step = refinement(encoding, decode(answer), report, 1)
    assert step.kind == "checkpoint"
    solver.refine(step.text, step.parts)
    status, answer = solver.solve(30)[:2]
    assert status == ("sat" if bound == 400 else "unsat")
    if status == "unsat":
        return
    # the new variable (checkpoint 1 * POINTS, the first of refinement 1) is the
    # value half-way through step 2, and it keeps the condition
    v0, v1 = answer.values["v_initial(fuellevel(gen),2)"], answer.values["v_final(fuellevel(gen),2)"]
    assert answer.values[f"v_at(fuellevel(gen),{POINTS})"] == (v0 + v1) / 2 >= 400


def test_other_rejections_forbid_the_candidate():
    encoding = encode(generator_task(fuel=960, tanks=("tank1", "tank2")))
    solver = IncrementalSolver(encoding)
    status, answer = first_answer(solver, 2)
    before = timed_plan(encoding, decode(answer))
    report = Report(False, "goal-not-satisfied", "made up", time=Fraction(1000))
    step = refinement(encoding, decode(answer), report, 1)
    assert step.kind == "forbid"
    solver.refine(step.text, step.parts)
    status, answer = solver.solve(30)[:2]
    assert status == "unsat" or timed_plan(encoding, decode(answer)) != before


def test_a_switch_near_the_start_of_a_discretised_step_gets_checkpoints_first():
    """Just before the end of a discretised step an unforeseen switch is the
    flow's error (refine the discretisation); just after its start it gets
    checkpoints, unless that step already had some there for it (descent p17)."""
    from casplan.refine.expansion import _flow_error
    seen = {}
    assert _flow_error((3, Fraction(999, 1000) - Fraction(1, 100), "crash"), seen)
    assert not _flow_error((3, Fraction(7, 1000), "crash"), seen)
    assert not _flow_error((3, Fraction(1, 2), "crash"), seen)
    seen[(3, "crash")] = [Fraction(7, 1000)]
    assert _flow_error((3, Fraction(6, 1000), "crash"), seen)
    assert not _flow_error((2, Fraction(6, 1000), "crash"), seen)


def test_exactly_integrated_contexts_are_not_discretised():
    """A rate that has an antiderivative along closed-form flows (approximate.py)
    gets no sub-steps: refining them would change nothing for a plan."""
    from casplan.encode.flows import Context
    from casplan.expr import Fluent, Op
    x, k = Fluent("x", ()), Fluent("k", ())
    def context(rate, rates):
        return Context(0, "s", x, rate, (), (), rates, None)
    slow = Op("/", (num(40), k))                   # k constant: 40/k times the duration
    assert not context(slow, {}).discretised
    assert context(Op("/", (num(40), x)), {x: Op("/", (num(40), x))}).discretised


def test_an_answer_decodes_into_steps_happenings_and_copies():
    """The decoded answer of a real solve: consecutive steps from time 0, each
    durative action's copy starting where its start happens, and the timed
    plan read off it."""
    encoding = encode(generator_task(fuel=960, tanks=("tank1", "tank2")))
    solver = IncrementalSolver(encoding)
    status, answer = first_answer(solver, 2)
    decoded = decode(answer)
    assert [s.index for s in decoded.steps] == [0, 1, 2] and decoded.steps[0].start == 0
    assert all(a.end == b.start for a, b in zip(decoded.steps, decoded.steps[1:]))
    starts = {(str(h.term.arguments[0]), h.step) for h in decoded.happenings if h.term.name == "start"}
    assert {(str(c.term), c.start) for c in decoded.copies} == starts
    plan = timed_plan(encoding, decoded)
    assert sorted(s.name for s in plan) == ["generate gen", "refuel gen tank1", "refuel gen tank2"]


@pytest.mark.shared
def test_a_slow_flow_crosses_its_bound_where_the_validator_sees_it():
    """coop-robots p08: a battery drains at 0.00625 per time unit, so VAL's 1e-4
    slack at a switching bound is 0.016 time units of driving. The encoding
    must end the drive where the validator does (exactly at the bound), or the
    candidates miss the room by a little and the checkpoints that follow change
    nothing (it spun through 100+ of them and five abandoned horizons)."""
    task, result = solve("coop-robots", "p08")
    assert_valid(task, result)
    assert result.refinements["checkpoint"] == 0 and result.refinements["forbid"] == 0


AGILE_CANDIDATE = """6.564582661404954: (accelerate)
6.575582661394094: (steer_left)
22.44758266140501: (decelerate)
38.319582661423524: (steer_left)
"""


@pytest.mark.shared
def test_an_invariant_false_from_a_step_start_gets_a_checkpoint_inside_the_step():
    """agile-robot p01 (a candidate of 4 steps): steering left from y = 0.008 with
    the robot heading down takes y below 0 within VAL's 0.01 of ignored roots,
    so the surface bound fails from the start of the step, at its boundary.
    The validator's witness is inside the step, and the refinement checks the
    invariant there (it forbade the candidate's happenings instead)."""
    task = task_of("agile-robot")
    report = validate(task, read_plan(AGILE_CANDIDATE, task), 0.01)
    assert report.category == "invariant"
    start, end = map(float, report.interval)
    assert report.instant == pytest.approx(start) and start < report.witness < end
    times = [Fraction(line.split(":")[0]) for line in AGILE_CANDIDATE.splitlines()]
    steps = tuple(Step(i, a, b) for i, (a, b) in enumerate(zip([Fraction(0)] + times, times)))
    step = refinement(encode(task), Decoded(steps, (), (), ()), report, 1)
    assert step.kind == "checkpoint"
    assert step.parts[1:] == [("expansion", [POINTS, 2])]


AGILE_DIPPING = """0.01: (step)
6.17: (steer_left)
9.31: (decelerate)
"""


@pytest.mark.shared
def test_an_invariant_failing_again_at_its_checkpoint_forbids_the_candidate():
    """agile-robot p01 under exact semantics, a candidate that steers left
    half a circle from y = 0.5 while heading down: y is above 0 where the
    step starts and ends but dips below it from 6.662 s. That gets
    checkpoints; a candidate that fails at the same point of the same step
    again met the invariant at the checkpoint in the encoding, and more
    checkpoints there would only bring it back, refinement after
    refinement: it is forbidden."""
    from casplan.semantics import EXACT
    task = task_of("agile-robot")
    report = validate(task, read_plan(AGILE_DIPPING, task, semantics=EXACT), 0.01, EXACT)
    assert report.category == "invariant" and report.instant == pytest.approx(6.661952346)
    times = [Fraction(line.split(":")[0]) for line in AGILE_DIPPING.splitlines()]
    steps = tuple(Step(i, a, b) for i, (a, b) in enumerate(zip([Fraction(0)] + times, times)))
    decoded, encoding, seen = Decoded(steps, (), (), ()), encode(task), {}
    assert refinement(encoding, decoded, report, 1, seen).kind == "checkpoint"
    assert refinement(encoding, decoded, report, 2, seen).kind == "forbid"
    assert refinement(encoding, decoded, report, 3, {}).kind == "checkpoint"
