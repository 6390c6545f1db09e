"""Typed lists and the declarations built from them: types, parameters,
objects and constants, predicate and function signatures."""
from __future__ import annotations

from typing import Callable, Iterable, Mapping

from ..errors import UnsupportedError
from .ast import Parameters
from .reader import Node, SList, Sym
from .syntax import (Warnings, declared, error, expect_list, expect_name, expect_sym, found,
                     head_of, is_number, section_items)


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
