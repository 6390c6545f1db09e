"""The declared names a domain or problem is read against, and the terms,
atoms and fluents that use them."""
from __future__ import annotations

from typing import Mapping

from ..expr import Atom, Fluent
from .ast import Parameters, Position
from .reader import Node, SList, Sym
from .syntax import DURATION_VAR, Warnings, declared, error, expect_sym, position, typo_of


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
