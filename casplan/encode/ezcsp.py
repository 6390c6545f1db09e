"""The encoding in the EZCSP syntax of the paper: ``cspdomain(r)``,
``cspvar(X)`` and ``required(C) :- Body`` (section 4).

The ASP rules are printed as they are (without the constraint rules); each
linear constraint is printed once per ground rule that can require it, with
the constraint instantiated (clingo-lpx's conditional sums have no EZCSP form),
so the output is a complete program for the given number of steps.
"""
from __future__ import annotations

import clingo
from clingo import ast
from clingo.backend import Observer

from .facts import Encoding
from .program import single_shot

# clingo-lpx's constraint language, so that the program parses without it
LP_THEORY = """#theory lp {
    sum_term { - : 3, unary; * : 1, binary, left; / : 1, binary, left };
    &sum/0 : sum_term, {<=,=,>=}, sum_term, head
}.
"""


class _Rules(Observer):
    def __init__(self) -> None:
        self.bodies: dict[int, list[list[int]]] = {}

    def rule(self, choice: bool, head, body) -> None:
        for atom in head:
            self.bodies.setdefault(atom, []).append(list(body))


def ezcsp(encoding: Encoding, steps: int) -> str:
    text = single_shot(encoding, steps)
    asp: list[str] = []

    def keep(stm) -> None:
        builder.add(stm)
        if stm.ast_type == ast.ASTType.Rule and stm.head.ast_type == ast.ASTType.TheoryAtom:
            return
        if stm.ast_type not in (ast.ASTType.Program, ast.ASTType.TheoryDefinition):
            asp.append(str(stm))

    control = clingo.Control(["--warn=none"])
    rules = _Rules()
    control.register_observer(rules)
    with ast.ProgramBuilder(control) as builder:
        ast.parse_string(LP_THEORY + text, keep)
    control.ground([("base", [])])
    names = {a.literal: str(a.symbol) for a in control.symbolic_atoms}

    def literal(lit: int) -> str:
        name = names.get(abs(lit), f"aux_{abs(lit)}")
        return name if lit > 0 else f"not {name}"

    variables: set[str] = set()
    required: list[str] = []
    for atom in control.theory_atoms:
        terms = [str(e.terms[0]) for e in atom.elements]
        variables.update(_variable(e.terms[0]) for e in atom.elements)
        op, guard = atom.guard
        expr = " + ".join(terms).replace("+ (-", "- (") or "0"
        relation = {"=": "==", "<=": "<=", ">=": ">="}[op]
        for body in rules.bodies.get(atom.literal, [[]]):
            tail = f" :- {', '.join(literal(b) for b in body)}" if body else ""
            required.append(f"required({expr} {relation} {guard}){tail}.")
    header = (f"% casplan: the CASP encoding of {encoding.task.domain_name} / "
              f"{encoding.task.problem_name} for {steps} steps, in EZCSP syntax\n")
    return (header + "cspdomain(r).\n" + "".join(f"cspvar({v}).\n" for v in sorted(variables))
            + "\n".join(asp) + "\n" + "\n".join(required) + "\n")


def _variable(term) -> str:
    """The variable of a theory term ``c*x``, ``-x`` or ``x``."""
    while term.type == clingo.TheoryTermType.Function and term.name in ("*", "-"):
        term = term.arguments[-1]
    return str(term)
