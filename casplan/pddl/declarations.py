"""Declarations and the names they declare: typed lists, types, parameters,
objects and constants, predicate and function signatures; and ``Symbols``, the
declared names a domain or problem is read against, with the terms, atoms and
fluents that use them."""
from __future__ import annotations

from typing import Callable, Iterable, Mapping

from ..errors import UnsupportedError
from ..expr import Atom, Fluent
from .ast import Parameters, Position
from .reader import Node, SList, Sym
from .syntax import (DURATION_VAR, Warnings, declared, error, expect_list, expect_name, expect_sym,
                     found, head_of, is_number, position, section_items, typo_of)


def split_dash(items: Iterable[Node], warnings: Warnings) -> list[Node]:
    """Tolerated: ``-tank`` (no space after the dash) is read as ``- tank``."""
    out: list[Node] = []
    for node in items:
        if isinstance(node, Sym) and len(node.text) > 1 and node.text[0] == "-" and not is_number(node):
            warnings.once("dash", f"no space after '-' in '{node.text}': read as '- {node.text[1:]}'",
                          node.where)
            out.append(Sym("-", node.file, node.line, node.col))
            out.append(Sym(node.text[1:], node.file, node.line, node.col + 1))
        else:
            out.append(node)
    return out


def typed_list(items: Iterable[Node], warnings: Warnings, type_of: Callable[[Node], str],
               expected: str) -> list[tuple[Sym, str]]:
    """``a b - t c`` as [(a, t), (b, t), (c, 'object')]; ``type_of`` reads and checks a type."""
    out: list[tuple[Sym, str]] = []
    pending: list[Sym] = []
    nodes = split_dash(items, warnings)
    i = 0
    while i < len(nodes):
        node = nodes[i]
        if isinstance(node, Sym) and node.text == "-":
            if i + 1 == len(nodes):
                raise error("expected a type after '-', found the end of the list", node)
            if not pending:
                raise error(f"expected {expected} before '-'", node)
            kind = type_of(nodes[i + 1])
            out.extend((sym, kind) for sym in pending)
            pending = []
            i += 2
            continue
        pending.append(expect_sym(node, expected))
        i += 1
    out.extend((sym, "object") for sym in pending)
    return out


def type_reader(types: Mapping[str, str]) -> Callable[[Node], str]:
    """Reads a declared type or ``(either t1 t2 ...)`` (kept as the string "either t1 t2")."""
    def one(node: Node) -> str:
        name = expect_name(node, "a type name")
        if name != "object" and name not in types:
            raise error(f"undeclared type '{name}' {declared(types)}", node)
        return name

    def read(node: Node) -> str:
        if isinstance(node, SList) and head_of(node) == "either":
            if len(node) < 2:
                raise error("expected at least one type in '(either ...)'", node)
            return "either " + " ".join(one(n) for n in node[1:])
        return one(node)
    return read


def parameters(node: Node, types: Mapping[str, str], warnings: Warnings) -> Parameters:
    """``(?x - t ?y)`` with distinct variables."""
    items = expect_list(node, "a parameter list '(?x - type ...)'")
    params = typed_list(items, warnings, type_reader(types), "a variable '?x'")
    seen: set[str] = set()
    for sym, _ in params:
        if not sym.text.startswith("?") or len(sym.text) == 1:
            raise error(f"expected a variable '?x', found {found(sym)}", sym)
        if sym.text in seen:
            raise error(f"variable '{sym.text}' appears twice in the parameters", sym)
        seen.add(sym.text)
    return tuple((sym.text, kind) for sym, kind in params)


def object_list(items: Iterable[Node], types: Mapping[str, str], warnings: Warnings,
                what: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for sym, kind in typed_list(items, warnings, type_reader(types), f"a {what} name"):
        expect_name(sym, f"a {what} name")
        out[sym.text] = kind
    return out


def declared_types(section: SList | None, warnings: Warnings) -> dict[str, str]:
    """Type -> parent. A parent named only after '-' is declared implicitly below 'object'."""
    types: dict[str, str] = {}

    def parent(node: Node) -> str:
        name = expect_name(node, "a type name")
        if name != "object":
            types.setdefault(name, "object")
        return name

    for sym, sup in typed_list(section_items(section), warnings, parent, "a type name"):
        name = expect_name(sym, "a type name")
        if name == "object":
            continue
        if types.get(name, "object") not in ("object", sup):
            raise error(f"type '{name}' declared with two parents '{types[name]}' and '{sup}'", sym)
        types[name] = sup
    _check_acyclic(types, section)
    return types


def _check_acyclic(types: Mapping[str, str], section: SList | None) -> None:
    for start in types:
        seen, kind = {start}, types[start]
        while kind in types:
            if kind in seen:
                raise error(f"type '{start}' is its own ancestor", section)
            seen.add(kind)
            kind = types[kind]


def signatures(section: SList | None, types: Mapping[str, str], warnings: Warnings,
               kind: str) -> dict[str, Parameters]:
    """Predicate or function declarations; functions may carry ``- number``."""
    out: dict[str, Parameters] = {}
    nodes = split_dash(section_items(section), warnings)
    i = 0
    while i < len(nodes):
        decl = expect_list(nodes[i], f"a {kind} declaration '(name ?x - type ...)'")
        i += 1
        if kind == "function" and i < len(nodes) and isinstance(nodes[i], Sym) and nodes[i].text == "-":
            result = nodes[i + 1] if i + 1 < len(nodes) else nodes[i]
            if not isinstance(result, Sym) or result.text != "number":
                raise UnsupportedError(f"only numeric functions ('- number') are supported, found "
                                       f"{found(result)}", result.where)
            i += 2
        if not len(decl):
            raise error(f"expected a {kind} declaration '(name ?x - type ...)', found '()'", decl)
        name = expect_name(decl[0], f"a {kind} name")
        params = parameters(SList(decl[1:], decl.file, decl.line, decl.col), types, warnings)
        out[name] = _merge_declaration(out.get(name), params, kind, name, decl, warnings)
    return out


def _merge_declaration(old: Parameters | None, new: Parameters, kind: str, name: str,
                       node: SList, warnings: Warnings) -> Parameters:
    """Tolerated: a symbol declared twice with the same arity takes either type
    at each differing position."""
    if old is None or old == new:
        return new
    if len(old) != len(new):
        raise error(f"{kind} '{name}' declared again with {len(new)} parameters "
                    f"instead of {len(old)}", node)
    warnings.once(f"redeclared {name}", f"{kind} '{name}' declared twice; its parameters accept "
                  "either declared type", node.where)
    return tuple((var, _union(t_old, t_new)) for (var, t_old), (_, t_new) in zip(old, new))


def _union(a: str, b: str) -> str:
    """The type that accepts objects of type ``a`` or ``b`` (either of them may be an ``either``)."""
    kinds = list(dict.fromkeys(a.removeprefix("either ").split() + b.removeprefix("either ").split()))
    return kinds[0] if len(kinds) == 1 else "either " + " ".join(kinds)


class Symbols:
    """The declared types, predicates, functions and objects (or constants).

    ``env`` maps the variables in scope to their types; it holds ``?duration``
    inside durative actions. ``undeclared`` and ``implicit`` collect the domain's
    uses of undeclared constants and functions; they are None in a problem, where
    such uses are errors."""

    def __init__(self, types: Mapping[str, str], predicates: Mapping[str, Parameters],
                 functions: Mapping[str, Parameters], objects: Mapping[str, str],
                 warnings: Warnings, undeclared: dict[str, Position] | None,
                 implicit: dict[str, Position] | None = None):
        self.types = types
        self.predicates = predicates
        self.functions = functions
        self.objects = objects
        self.warnings = warnings
        self.undeclared = undeclared
        self.implicit = implicit
        self.object_word = "object" if undeclared is None else "constant"

    def lookup(self, kind: str, table: Mapping[str, Parameters], sym: Sym) -> str | None:
        """The declared name ``sym`` means, or None. Tolerated: ``_`` for ``-`` and vice
        versa when only one declared name fits (``air_flow`` for ``air-flow``)."""
        if sym.text in table:
            return sym.text
        key = sym.text.replace("_", "-")
        matches = [name for name in table if name.replace("_", "-") == key]
        if len(matches) != 1:
            return None
        self.warnings.once(f"spelling {sym.text}",
                           f"undeclared {kind} '{sym.text}' read as the declared '{matches[0]}'", sym.where)
        return matches[0]

    def resolve(self, kind: str, table: Mapping[str, Parameters], sym: Sym) -> str:
        name = self.lookup(kind, table, sym)
        if name is None:
            typo = typo_of(sym.text, table)
            hint = f"; did you mean '{typo}'?" if typo else ""
            raise error(f"unknown {kind} '{sym.text}' {declared(table)}{hint}", sym)
        return name

    def term(self, node: Node, env: Mapping[str, str]) -> str:
        sym = expect_sym(node, f"a {self.object_word} or variable")
        if sym.text.startswith("?"):
            if sym.text not in env or sym.text == DURATION_VAR:
                scope = ", ".join(v for v in env if v != DURATION_VAR) or "none"
                raise error(f"variable '{sym.text}' is not a parameter (in scope: {scope})", sym)
            return sym.text
        if sym.text in self.objects:
            return sym.text
        if self.undeclared is None:
            raise error(f"undefined {self.object_word} '{sym.text}' {declared(self.objects)}", sym)
        return self._forward_constant(sym)

    def _forward_constant(self, sym: Sym) -> str:
        """Tolerated: the domain names a problem object it does not declare;
        every problem must then declare it."""
        self.warnings.once(f"constant {sym.text}", f"undeclared constant '{sym.text}' "
                           f"{declared(self.objects)}: the problem must declare it as an object", sym.where)
        self.undeclared.setdefault(sym.text, position(sym))
        return sym.text

    def _arguments(self, kind: str, name: str, node: SList, env: Mapping[str, str],
                   table: Mapping[str, Parameters]) -> tuple[str, ...]:
        args = node[1:]
        expected = len(table[name])
        if len(args) != expected:
            raise error(f"wrong number of arguments for {kind} '{name}': expected {expected}, "
                        f"found {len(args)}", node)
        return tuple(self.term(a, env) for a in args)

    def atom(self, node: SList, env: Mapping[str, str]) -> Atom:
        if not len(node):
            raise error("expected an atom '(p ...)', found '()'", node)
        name = self.resolve("predicate", self.predicates, expect_sym(node[0], "a predicate name"))
        return Atom(name, self._arguments("predicate", name, node, env, self.predicates))

    def fluent(self, node: Node, env: Mapping[str, str]) -> Fluent:
        """``(f args)``, or a bare 0-ary function symbol ``f``."""
        if isinstance(node, Sym):
            node = SList((node,), node.file, node.line, node.col)
        if not len(node):
            raise error("expected a function '(f ...)', found '()'", node)
        name = self._function_name(node, env)
        return Fluent(name, self._arguments("function", name, node, env, self.functions))

    def _function_name(self, node: SList, env: Mapping[str, str]) -> str:
        """Tolerated: a domain may use a function it never declares when it is not
        a misspelling of a declared one; it is declared from its first use, and
        every problem must initialise it."""
        sym = expect_sym(node[0], "a function name")
        if (self.implicit is None or self.lookup("function", self.functions, sym) is not None
            or typo_of(sym.text, self.functions)):
            return self.resolve("function", self.functions, sym)
        params = tuple((a.text, env[a.text]) if isinstance(a, Sym) and a.text in env
                       else (f"?x{i}", self.objects.get(getattr(a, "text", ""), "object"))
                       for i, a in enumerate(node[1:]))
        self.functions[sym.text] = params
        self.implicit[sym.text] = position(sym)
        self.warnings.once(f"implicit {sym.text}", f"undeclared function '{sym.text}' with "
                           f"{len(params)} argument(s) is declared from this use; the problem "
                           "must give its values", sym.where)
        return sym.text
