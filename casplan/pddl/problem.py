"""The problem file, read against its domain."""
from __future__ import annotations

from typing import Iterable, Mapping

from ..errors import warn
from ..expr import TRUE, Num, simplify
from .ast import (AddEffect, DeleteEffect, Domain, Metric, NumericEffect, Problem,
                  TimedLiteral)
from .declarations import Symbols, object_list
from .operators import constraint
from .expressions import read_condition, read_expr
from .reader import Document, Node, SList, Sym
from .syntax import (Warnings, check_args, declared, error, expect_list, expect_name,
                     expect_sym, found, head_of, ignore_trailing, is_number, keyed_sections,
                     number, read_sections, section_items, typo_of)
from .types import Types

_PROBLEM_SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric",
                     ":constraint")


def read_problem(doc: Document, domain: Domain) -> Problem:
    name, sections = read_sections(doc.form, "problem")
    sections = sections + _trailing_metric(doc.trailing)
    warnings = Warnings()
    keyed = keyed_sections(sections, _PROBLEM_SECTIONS, "problem")
    by_key = {key: s for key, s in keyed}
    domain_name = _domain_reference(by_key.get(":domain"), domain, doc.form)
    objects = object_list(section_items(by_key.get(":objects")), domain.types, warnings, "object")
    _check_forward_constants(domain, objects, doc.form)
    symbols = Symbols(domain.types, domain.predicates, dict(domain.functions),
                      {**domain.constants, **objects}, warnings, None)
    problem = Problem(name, doc.form.file, domain_name, objects, set(), set(), {}, [], TRUE, [], None)
    for node in section_items(by_key.get(":init")):
        _init_element(node, symbols, problem)
    _check_implicit_functions(domain, problem, doc.form)
    if ":goal" not in by_key:
        raise error("problem has no (:goal ...) section", doc.form)
    goal = by_key[":goal"]
    check_args(goal, ":goal", 1)
    problem.goal = read_condition(symbols, goal[1], {})
    problem.constraints = [constraint(s, symbols) for key, s in keyed if key == ":constraint"]
    if ":metric" in by_key:
        problem.metric = _metric(by_key[":metric"], symbols)
    return problem


def _trailing_metric(trailing: Iterable[SList]) -> list[SList]:
    """Tolerated: a ``(:metric ...)`` right after the define is read."""
    read = []
    for node in trailing:
        if head_of(node) == ":metric":
            warn("(:metric ...) after the end of the (define ...) form: read as part of the problem",
                 node.where)
            read.append(node)
        else:
            ignore_trailing([node])
    return read


def _check_forward_constants(domain: Domain, objects: Mapping[str, str], form: SList) -> None:
    for name, where in domain.undeclared_constants.items():
        if name not in objects:
            raise error(f"the domain uses '{name}' (at {where}) without declaring it as a constant, "
                        "and this problem does not declare it as an object", form)


def _check_implicit_functions(domain: Domain, problem: Problem, form: SList) -> None:
    given = {f.name for f in problem.init_values}
    for name, where in domain.implicit_functions.items():
        if name not in given:
            raise error(f"the domain uses the function '{name}' (at {where}) without declaring "
                        "it, and this problem gives it no value", form)


def _domain_reference(section: SList | None, domain: Domain, form: SList) -> str:
    """The ``:domain`` name; tolerated: it may differ from the domain's name."""
    if section is None:
        raise error("problem has no (:domain ...) section", form)
    check_args(section, ":domain", 1)
    name = expect_name(section[1], "a domain name")
    if name != domain.name:
        warn(f"problem is for domain '{name}' but the domain is '{domain.name}'; "
             "reading it with the given domain", section[1].where)
    return name


_INIT_ELEMENT = "an initial fact '(p ...)', '(not (p ...))' or value '(= (f ...) n)'"


def _init_element(node: Node, symbols: Symbols, problem: Problem) -> None:
    """One element of ``:init``, possibly a timed initial literal ``(at t element)``."""
    node = expect_list(node, _INIT_ELEMENT)
    if head_of(node) == "at" and len(node) == 3 and isinstance(node[1], Sym) and is_number(node[1]):
        effect = _init_literal(node[2], symbols)
        if effect is not None:
            problem.timed_literals.append(TimedLiteral(number(node[1]), effect))
        return
    effect = _init_literal(node, symbols)
    if isinstance(effect, AddEffect):
        problem.init_true.add(effect.atom)
    elif isinstance(effect, DeleteEffect):
        problem.init_false.add(effect.atom)
    elif isinstance(effect, NumericEffect):
        problem.init_values[effect.fluent] = effect.value.value


def _init_literal(node: Node, symbols: Symbols) -> AddEffect | DeleteEffect | NumericEffect | None:
    """A fact, ``(not fact)`` or ``(= f n)`` of ``:init``; None for an ignored undeclared symbol."""
    node = expect_list(node, _INIT_ELEMENT)
    head = head_of(node)
    if head is None:
        raise error(f"expected {_INIT_ELEMENT}, found {found(node)}", node)
    if head == "=":
        check_args(node, "=", 2)
        if _undeclared_in_init("function", symbols, node[1]):
            return None
        value = simplify(read_expr(symbols, node[2], {}))
        if not isinstance(value, Num):
            raise error(f"expected a number, found {found(node[2])}", node[2])
        return NumericEffect("assign", symbols.fluent(node[1], {}), value)
    if head == "not":
        check_args(node, "not", 1)
        inner = expect_list(node[1], "an atom '(p ...)'")
        if _undeclared_in_init("predicate", symbols, inner):
            return None
        return DeleteEffect(symbols.atom(inner, {}))
    if _undeclared_in_init("predicate", symbols, node):
        return None
    return AddEffect(symbols.atom(_sole_objects(node, symbols), {}))


def _sole_objects(node: SList, symbols: Symbols) -> SList:
    """Tolerated: a fact written without its arguments where each parameter's
    type has exactly one object (``(ahead)`` for ``(ahead ?s - ship)`` with one
    ship) names those objects; with a warning."""
    name = symbols.lookup("predicate", symbols.predicates, node[0]) if len(node) == 1 else None
    params = symbols.predicates.get(name, ()) if name else ()
    if not params:
        return node
    types = Types(symbols.types, symbols.objects)
    sole = [types.members(kind) for _, kind in params]
    if any(len(objects) != 1 for objects in sole):
        return node
    args = tuple(Sym(objects[0], node.file, node.line, node.col) for objects in sole)
    filled = SList((node[0], *args), node.file, node.line, node.col)
    symbols.warnings.once(f"sole {name}", f"'{node}' has no arguments, but '{name}' takes "
                          f"{len(params)}: read as '{filled}', the only "
                          f"{' and '.join(kind for _, kind in params)} there is", node.where)
    return filled


def _undeclared_in_init(kind: str, symbols: Symbols, node: Node) -> bool:
    """Tolerated: a value of a function the domain never declares declares it for
    this problem, whose goal may use it; facts of undeclared predicates cannot matter and
    are ignored. Both get a warning; a name that looks like a misspelling of a
    declared one is an error instead."""
    sym = node if isinstance(node, Sym) else (node[0] if len(node) else None)
    if not isinstance(sym, Sym):
        return False
    table = symbols.functions if kind == "function" else symbols.predicates
    if symbols.lookup(kind, table, sym) is not None:
        return False
    if typo_of(sym.text, table):
        symbols.resolve(kind, table, sym)
    if kind == "function":
        symbols.warnings.once(f"init {sym.text}", f"undeclared function '{sym.text}' is declared "
                              f"from its value in :init {declared(table)}", sym.where)
        args = node[1:] if isinstance(node, SList) else ()     # (= name 5) takes none
        table[sym.text] = tuple((f"?x{i}", symbols.objects.get(getattr(a, "text", ""), "object"))
                                for i, a in enumerate(args))
        return False
    symbols.warnings.once(f"init {sym.text}", f"undeclared {kind} '{sym.text}' in :init is ignored "
                          f"{declared(table)}", sym.where)
    return True


def _metric(section: SList, symbols: Symbols) -> Metric:
    check_args(section, ":metric", 2)
    direction = expect_sym(section[1], "'minimize' or 'maximize'")
    if direction.text not in ("minimize", "maximize"):
        raise error(f"expected 'minimize' or 'maximize', found {found(direction)}", direction)
    with_time = Symbols(symbols.types, symbols.predicates, {**symbols.functions, "total-time": ()},
                        symbols.objects, symbols.warnings, None)
    return Metric(direction.text, read_expr(with_time, section[2], {}))
