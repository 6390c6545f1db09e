"""What several test modules share: running the ``casplan`` command, planning a
benchmark problem and checking the plan from its printed text, the generator
task built by hand, solving a printed program with clingo-lpx, and a numerical
integration to compare exact flows with.

Test modules import from here (and from corpus.py, which says where the
benchmark files are), never from each other."""
import subprocess
import sys
from fractions import Fraction

import clingo
from clingo import ast
from clingolpx import ClingoLPXTheory

from casplan.expr import TRUE, Atom, Compare, DurationConstraint, Fluent, evaluate, num
from casplan.planner import PlannerOptions, format_plan, plan
from casplan.task import load_task
from casplan.task.model import NO_EFFECT, DurativeAction, Effect, Rate, Task
from casplan.validate import read_plan, validate
from tests.corpus import BENCHMARKS

# The default guard against a hang of one ``casplan`` process: far above what
# any command of the default suite takes, so that it never decides a result.
PROCESS_TIMEOUT = 120


def casplan(*args, **kw) -> subprocess.CompletedProcess:
    """``casplan ARGS`` in a process of its own, with its output captured as text."""
    return subprocess.run([sys.executable, "-m", "casplan", *map(str, args)],
                          capture_output=True, text=True, timeout=PROCESS_TIMEOUT, **kw)


def task_of(folder, problem="p01.pddl", domain="domain.pddl", root=BENCHMARKS) -> Task:
    """The ground task of a benchmark folder's problem."""
    return load_task(root / folder / domain, root / folder / problem)


def solve(folder, problem, root=BENCHMARKS, **options):
    """The task of ``folder/problem.pddl`` and the planner's result on it
    (``options`` are PlannerOptions fields; a 60 s limit unless given)."""
    task = task_of(folder, f"{problem}.pddl", root=root)
    return task, plan(task, PlannerOptions(**{"time_limit": 60, **options}))


def assert_valid(task, result) -> None:
    """The result is a plan, and its printed text is one the validator accepts."""
    assert result.status == "plan", result.message
    text = format_plan(result.plan)
    assert validate(task, read_plan(text, task), 0.01).valid, text


FUEL = Fluent("fuellevel", ("gen",))
TANKS = ("tank1", "tank2", "tank3")


def generator_task(fuel=960, tanks=TANKS) -> Task:
    """generator-linear by hand: generate (1000, fuel -1/t, over all fuel >= 0) and
    refuel per tank (10, +2/t, at start available, over all fuel < capacity 1000)."""
    generate = DurativeAction(
        "generate gen", "generate", ("gen",), (DurationConstraint("=", num(1000)),),
        TRUE, Compare(">=", FUEL, num(0)), TRUE, NO_EFFECT,
        Effect(add=(Atom("generator-ran"),)), (Rate(FUEL, num(-1)),))
    refuels = tuple(DurativeAction(
        f"refuel gen {t}", "refuel", ("gen", t), (DurationConstraint("=", num(10)),),
        Atom("available", (t,)), Compare("<", FUEL, num(1000)), TRUE,
        Effect(add=(Atom("refueling", ("gen",)),), delete=(Atom("available", (t,)),)),
        Effect(delete=(Atom("refueling", ("gen",)),)), (Rate(FUEL, num(2)),)) for t in tanks)
    available = frozenset(Atom("available", (t,)) for t in tanks)
    task = Task("generator", "hand", "-", "-", {"gen": "generator", **{t: "tank" for t in tanks}},
                tuple(sorted(available | {Atom("generator-ran"), Atom("refueling", ("gen",))}, key=str)),
                (FUEL,), available, {FUEL: Fraction(fuel)}, (), (generate, *refuels), (), (), (), (),
                goal=Atom("generator-ran"))
    task.fluent_class = {FUEL: "continuous"}
    return task


def first_answer(program: str, models: int = 1) -> list[tuple[set[str], dict[str, Fraction]]]:
    """The first answer clingo-lpx finds for a single-shot program in its syntax
    (``casplan encode``'s): its shown atoms and the values of its variables;
    an empty list where there is none. ``models``: that many (0: all), each
    with other shown atoms."""
    theory = ClingoLPXTheory()
    control = clingo.Control(["--warn=none", str(models), "--project"])
    theory.register(control)
    with ast.ProgramBuilder(control) as builder:
        ast.parse_string(program, lambda stm: theory.rewrite_ast(stm, builder.add))
    control.ground([("base", [])])
    theory.prepare(control)
    found = []

    def on_model(model):
        theory.on_model(model)
        found.append(({str(s) for s in model.symbols(shown=True)},
                      {str(k): Fraction(v.string) for k, v in theory.assignment(model.thread_id)}))
    control.solve(on_model=on_model)
    return found


def integrate(rates, start, duration, steps=20000):
    """Classic RK4 on ``fluent' = rates[fluent]`` from ``start`` (fluent: number)
    for ``duration``: the reference the exact flows are compared with."""
    names = list(start)
    def deriv(x):
        vals = dict(zip(names, x))
        return [evaluate(rates[n], vals) if n in rates else 0.0 for n in names]
    x = [float(start[n]) for n in names]
    h = duration / steps
    for _ in range(steps):
        k1 = deriv(x)
        k2 = deriv([xi + h / 2 * k for xi, k in zip(x, k1)])
        k3 = deriv([xi + h / 2 * k for xi, k in zip(x, k2)])
        k4 = deriv([xi + h * k for xi, k in zip(x, k3)])
        x = [xi + h / 6 * (p + 2 * q + 2 * r + s) for xi, p, q, r, s in zip(x, k1, k2, k3, k4)]
    return dict(zip(names, x))
