"""base.lp cut down to one task (casplan/encode/specialise.py): the statements
left out could not have derived anything, so the ground program is the same."""
from pathlib import Path

import clingo
import pytest
from clingolpx import ClingoLPXTheory

from casplan.encode.conditions import ConditionFacts
from casplan.encode.facts import LATER_FACTS, Options, base_program, encode
from casplan.encode.names import Names
from casplan.encode.specialise import defined_names, parts, specialised
from casplan.task import load_task

from tests.corpus import BENCHMARKS
from tests.helpers import casplan, first_answer

TANK = (Path(__file__).parent / "data" / "tank" / "domain.pddl",
        Path(__file__).parent / "data" / "tank" / "problem.pddl")


def test_statements_whose_bodies_need_a_name_without_facts_are_left_out():
    program = "\n".join([
        "#program base.",
        "p(X) :- q(X).",
        "r(X) :- s(X).",
        "s(X) :- s(X), q(X).            % recursive, and nothing starts it",
        "t(X) :- q(X), u(Y) : w(Y).     % a condition needs nothing",
        "v :- q(X), 2 { y(Y) : w(Y) }.  % nor does an aggregate",
        ":- x(X), not q(X).",
        ":- p(X), not x(X).             % a negative literal neither",
        "#external e.",
        "f :- e.",
        "#heuristic p(X) : w(X), X > 0. [1,true]",
        "#heuristic p(X) : q(X). [1,false]",
        "#program step(t).",
        "1 { a(t) ; b(t) : q(t) } 1 :- p(t).",
        "c(t) :- b(t), p(1..3).",
        "&sum{ x(t) } <= 0 :- zz(t).",
    ])
    text, left_out = specialised(program, {"q"})
    assert left_out == 5
    for gone in ("r(X) :- s(X).", "s(X) :- s(X)", ":- x(X)", "#heuristic p(X) : w(X)", "zz(t)"):
        assert gone not in text
    for kept in ("p(X) :- q(X).", "t(X) :- q(X), u(Y) : w(Y).", "v :- q(X), 2 {",
                 ":- p(X), not x(X).", "f :- e.", "#heuristic p(X) : q(X). [1,false]",
                 "1 { a(t) ; b(t) : q(t) } 1 :- p(t).", "c(t) :- b(t), p(1..3).",
                 "#program step(t)."):
        assert kept in text


def test_fact_names_are_read_with_several_facts_on_a_line_and_comments():
    assert defined_names("% a comment. with words\ninit(a). numeric(f(x)).\nrate(s,n,1,2).\n") \
        == {"init", "numeric", "rate"}


@pytest.mark.shared
def test_what_a_refinement_may_add_about_conditions_stays():
    """A condition encoded for a refinement writes only ConditionFacts.PREDICATES."""
    task = load_task(BENCHMARKS / "car-linear" / "domain.pddl", BENCHMARKS / "car-linear" / "p01.pddl")
    facts = ConditionFacts(Names(), Options().margin, Options().slack)
    for op in task.actions + task.durative_actions + task.processes + task.events:
        for cond in (getattr(op, name, None) for name in ("pre", "at_start", "over_all", "at_end")):
            if cond is not None:
                facts.condition(cond)
    facts.condition(task.goal)
    assert defined_names("\n".join(facts.take_new())) <= set(ConditionFacts.PREDICATES) <= LATER_FACTS


class _Heads:
    """The program atoms that are the head of some ground rule."""

    def __init__(self):
        self.atoms = set()

    def rule(self, choice, head, body):
        self.atoms.update(head)

    def weight_rule(self, choice, head, lower_bound, body):
        self.atoms.update(head)


def _ground(program: str, optional: list[str], steps: int) -> tuple[set[str], list[str]]:
    """The atoms that may hold (facts and heads of rules: clingo also keeps
    atoms that only a negative literal mentions, as the order of grounding
    leaves them) and the theory atoms, after ``steps`` steps."""
    control = clingo.Control(["--warn=none"])
    ClingoLPXTheory().register(control)
    heads = _Heads()
    control.register_observer(heads)
    control.add("base", [], program)
    theory = []          # clingo lists the theory atoms of the last grounding only
    control.ground([("base", []), ("state", [clingo.Number(0)])])
    theory.extend(str(a) for a in control.theory_atoms)
    for t in range(steps):
        control.ground([(name, [clingo.Number(t)]) for name in ("step", *optional)]
                       + [("state", [clingo.Number(t + 1)]), ("check", [clingo.Number(t)])])
        theory.extend(str(a) for a in control.theory_atoms)
    return ({str(a.symbol) for a in control.symbolic_atoms if a.is_fact or a.literal in heads.atoms},
            sorted(theory))


@pytest.mark.parametrize("folder, problem, variant", [
    ("generator-linear", "p02", "basic"),
    ("generator-linear", "p02", "estim"),
    ("generator-linear", "p02", "heur"),
    ("generator-events", "p01", "basic"),
    ("car-linear", "p01", "basic"),
    ("solar-rover", "p01", "basic"),
    ("sleeping-beauty", "p01", "basic"),
    ("baxter", "p01", "basic"),
    ("generator-nonlinear", "p01", "basic"),
    ("hasp", "p08", "basic"),
])
@pytest.mark.shared
def test_the_specialised_program_grounds_to_the_same_atoms(folder, problem, variant):
    domain = BENCHMARKS / folder / "domain.pddl"
    encoding = encode(load_task(domain, BENCHMARKS / folder / f"{problem}.pddl"), Options(variant=variant))
    assert encoding.left_out > 0
    every_part = sorted({name for name, params, _ in parts(base_program())
                         if params == ("t",) and name not in ("step", "check")})
    full = _ground(base_program() + "\n#program base.\n" + encoding.facts, every_part, 3)
    assert _ground(encoding.program(), list(encoding.step_parts), 3) == full


def test_casplan_encode_prints_what_the_planner_grounds():
    """By default the program of Encoding.base (the statements that can apply
    to the task), with --full all of base.lp; both run in clingo-lpx as they
    are printed, with the same answer."""
    task = load_task(*TANK)
    encoding = encode(task)
    printed = casplan("encode", *TANK, "--steps", 4)
    full = casplan("encode", *TANK, "--steps", 4, "--full")
    assert printed.returncode == full.returncode == 0, printed.stderr + full.stderr
    assert f"{encoding.left_out} statements of base.lp are left out" in printed.stdout
    assert "base.lp in full" in full.stdout
    # the tank has no timed literals: their statements are left out, not in --full
    assert "pending(K,0) :- til(K,_,_)." in full.stdout
    assert "pending(K,0) :- til(K,_,_)." not in printed.stdout
    assert printed.stdout.count("\n") < full.stdout.count("\n")
    assert "% glossary" in printed.stdout.lower() and "inprogr(D,S,t)" in printed.stdout
    # the same answers (which one clingo finds first may differ: the full
    # program numbers its atoms otherwise)
    shown = {frozenset(atoms) for atoms, _ in first_answer(printed.stdout, models=0)}
    assert shown == {frozenset(atoms) for atoms, _ in first_answer(full.stdout, models=0)}
    assert all(any(atom.startswith("occurs(") for atom in atoms) for atoms in shown)
    assert first_answer(casplan("encode", *TANK, "--steps", 3).stdout) == []     # too few steps


@pytest.mark.shared
def test_casplan_encode_prints_the_program_of_either_semantics():
    """generator-linear-enhsp p01 reaches its goal only by waiting after the
    last action: the 3-step program for the exact reading has an answer, the
    one for VAL's reading (the default) none."""
    folder = BENCHMARKS / "generator-linear-enhsp"
    files = (folder / "domain.pddl", folder / "p01.pddl")
    val = casplan("encode", *files, "--steps", 3)
    exact = casplan("encode", *files, "--steps", 3, "--semantics", "exact")
    assert val.returncode == exact.returncode == 0, val.stderr + exact.stderr
    assert "\nend_by_waiting.\n" in exact.stdout and "\nend_by_waiting.\n" not in val.stdout
    assert first_answer(val.stdout) == []
    assert first_answer(exact.stdout) != []
