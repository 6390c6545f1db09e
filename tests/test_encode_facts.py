"""The CASP encoding of hand-built tasks: the facts, the single-shot program
(run by clingo-lpx as it is printed) and the EZCSP syntax."""
from fractions import Fraction

import pytest

from casplan.encode.facts import Options, encode
from casplan.encode.program import single_shot
from casplan.encode.symmetry import interchangeable
from casplan.expr import And, Atom, Compare, Fluent, Not, num
from casplan.task.model import Action, Assignment, Effect, Event, Process, Rate, Task
from tests.helpers import TANKS, first_answer, generator_task


def car_task() -> Task:
    """The car: process moving (v' = a, d' = v), accelerate/decelerate, an event."""
    a, v, d = Fluent("a"), Fluent("v"), Fluent("d")
    running = Atom("running")
    moving = Process("moving", "moving", (), running, (Rate(v, a), Rate(d, v)))
    accelerate = Action("accelerate", "accelerate", (), And((running, Compare("<", a, num(1)))),
                        Effect(numeric=(Assignment("increase", a, num(1)),)))
    explode = Event("engineexplode", "engineexplode", (), And((running, Compare(">=", v, num(100)))),
                    Effect(delete=(running,)))
    stop = Action("stop", "stop", (), And((Compare("=", v, num(0)), Compare(">=", d, num(30)))),
                  Effect(add=(Atom("goal_reached"),)))
    task = Task("car", "hand", "-", "-", {}, (running, Atom("goal_reached")), (a, d, v),
                frozenset({running}), {a: Fraction(0), v: Fraction(0), d: Fraction(0)},
                (accelerate, stop), (), (moving,), (explode,), (), (), goal=Atom("goal_reached"))
    task.fluent_class = {a: "discrete", v: "continuous", d: "continuous"}
    return task


def test_facts_describe_the_generator():
    facts = encode(generator_task()).facts
    for fact in ("durative(generate(gen)).", "init_value(fuellevel(gen),960,1).",
                 "rate(generate(gen),fuellevel(gen),-1,1).", "rate(refuel(gen,tank2),fuellevel(gen),2,1).",
                 "add(end(generate(gen)),generator_ran).", "del(start(refuel(gen,tank1)),available(tank1)).",
                 "mutex(end(refuel(gen,tank1)),start(refuel(gen,tank2))).",
                 "precedes(tank1,tank2).", "precedes(tank2,tank3)."):
        assert fact in facts
    # over all (< fuel 1000) is required exactly, with the margin for the strict <
    assert "lin(2,le,99999999,100000)." in facts


def test_identical_tanks_are_interchangeable_and_different_ones_are_not():
    assert interchangeable(generator_task()) == [TANKS]
    task = generator_task()
    task.init_true = frozenset({Atom("available", ("tank1",)), Atom("available", ("tank3",))})
    assert interchangeable(task) == [("tank1", "tank3")]    # tank2 is not available
    assert "precedes" not in encode(generator_task(), Options(symmetry=False)).facts


def test_rates_that_are_fluents_become_flows():
    """estim tracks a, so v' = a stays linear (lrate); d' = v is the integral of
    v along the step's flow, a polynomial context for the non-linear theory."""
    encoding = encode(car_task(), Options(variant="estim"))
    scale = next(l for l in encoding.facts.splitlines() if l.startswith("scale(a,"))
    assert f"lrate(moving,v,{scale[8:-2]})." in encoding.facts        # K/L = V/scale = a
    assert "lrate_coef(moving,v,a,1)." in encoding.facts
    [ctx] = encoding.flows.contexts.values()
    assert (ctx.source, str(ctx.fluent)) == ("moving", "(d)") and len(ctx.poly) == 3
    assert f"flow(moving,d,{ctx.ident})." in encoding.facts
    # without estim, a is a variable and v' = a is a (trivial) context too
    assert len(encode(car_task(), Options(variant="basic")).flows.contexts) == 2


def test_must_semantics_switch_where_the_validator_does():
    """The event's v >= 100 switches at 100 - slack (VAL's comparisons have a 1e-4 slack)."""
    task = car_task()
    task.processes = ()
    facts = encode(task).facts
    assert "numcond(engineexplode,1," in facts and "falsifier(engineexplode,1," in facts
    assert "lin(" in facts and "999999,10000)." in facts      # 99.9999


def test_the_printed_program_runs_in_clingo_lpx():
    encoding = encode(generator_task())
    assert first_answer(single_shot(encoding, 2)) == []          # too few steps
    [(atoms, values)] = first_answer(single_shot(encoding, 3))[:1]
    assert "occurs(start(generate(gen)),0)" in atoms
    assert values["tend(2)"] - values["tend(0)"] == 1000 or values["tend(2)"] - values["tend(1)"] == 1000


def test_ezcsp_syntax():
    from casplan.encode.ezcsp import ezcsp
    text = ezcsp(encode(generator_task()), 2)
    assert text.splitlines()[1] == "cspdomain(r)."
    assert "cspvar(tend(1))." in text
    assert "required(tend(1) - (tstart(1)) >= 0)." in text
    assert not [line for line in text.splitlines() if line.startswith("&sum")]


def test_exclusive_dnf_parts_hold_one_at_a_time_exactly_when_the_condition_does():
    """A process or event with a disjunctive condition is encoded as parts with
    conjunctive conditions (solar-rover-enhsp's end_usebattery); at most one part
    may hold in any state, and one does whenever the condition holds."""
    from itertools import product as assignments
    from casplan.encode.conditions import exclusive_dnf
    from casplan.expr import And, Atom, Not, Or
    a, b, c, d = (Atom(x) for x in "abcd")
    cond = And((d, Or((Not(a), Not(b), And((c, a))))))
    parts = exclusive_dnf(cond)
    assert len(parts) > 1
    for values in assignments([False, True], repeat=4):
        truth = dict(zip((a, b, c, d), values))
        holds = truth[d] and (not truth[a] or not truth[b] or (truth[c] and truth[a]))
        held = sum(all(truth[atom] == positive for atom, positive in part) for part in parts)
        assert held == int(holds), values
