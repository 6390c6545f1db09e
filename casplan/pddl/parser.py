"""Parser from PDDL+ S-expressions to the lifted ``Domain`` / ``Problem``.

It checks every name against its declaration and reports what it found and
what it expected at ``file:line:col``. Quirks of real benchmark files whose
intent is clear are accepted with one warning each (see ``tolerated`` notes in
the function docstrings); everything else is a ``CasplanError``.

Choices worth knowing downstream:

* ``either`` types are kept as the string ``"either a b"``.
* ``Problem.objects`` holds the problem's own objects; domain constants stay in
  ``Domain.constants``.
* ``(total-time)`` in a metric is ``Fluent("total-time")``.
"""
from __future__ import annotations

import re
from fractions import Fraction
from typing import Callable, Iterable, Mapping

from ..errors import CasplanError, UnsupportedError, warn
from ..expr import (ARITHMETIC, COMPARISONS, FUNCTIONS, MAX_EXPONENT, ONE, TRUE, Atom,
                         Compare, Condition, DurationVar, Equal, Expr, Fluent, Not,
                         Num, Op, Quantified, decimal, in_range, make_and,
                         make_or, numbers_of, out_of_range, rough, simplify)
from .ast import (ActionSchema, AddEffect, ConditionalEffect, ConstraintSchema,
                  ContinuousEffect, DeleteEffect, Domain, DurationConstraint,
                  DurativeActionSchema, Effect, Metric, NumericEffect, Parameters,
                  Position, Problem, TimedLiteral, UniversalEffect)
from .reader import Document, Node, SList, Sym, read_file, read_text
from .types import Types

_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
_NUMERIC_START = re.compile(r"[-+]?\.?\d")
_NUMERIC_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")
_DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions",
                    ":action", ":durative-action", ":process", ":event", ":constraint")
_PROBLEM_SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric",
                     ":constraint")
_UNSUPPORTED = {
    ":derived": "derived predicates are not supported",
    ":constraints": "PDDL3 trajectory constraints (:constraints) are not supported",
    "preference": "preferences are not supported",
}
_REPEATABLE = (":action", ":durative-action", ":process", ":event", ":constraint")
_DURATION_VAR = "?duration"
_CONNECTIVES = ("and", "or", "not", "imply", "exists", "forall") + COMPARISONS


# --------------------------------------------------------------------------
# small helpers

def _error(message: str, node: Node) -> CasplanError:
    return CasplanError(message, node.where)


def _found(node: Node) -> str:
    text = str(node)
    return f"'{text if len(text) <= 40 else text[:37] + '...'}'"


def _position(node: Node) -> Position:
    return Position(node.file, node.line, node.col)


def _sym(node: Node, expected: str) -> Sym:
    if not isinstance(node, Sym):
        raise _error(f"expected {expected}, found {_found(node)}", node)
    return node


def _list(node: Node, expected: str) -> SList:
    if not isinstance(node, SList):
        raise _error(f"expected {expected}, found {_found(node)}", node)
    return node


def _head(node: SList) -> str | None:
    """The symbol a list starts with, or None."""
    return node[0].text if len(node) and isinstance(node[0], Sym) else None


def _name(node: Node, expected: str) -> str:
    """A name: a symbol that is not a keyword, variable or number (names such as
    convoys' ``03_chokepoint`` that start with a digit are accepted)."""
    sym = _sym(node, expected)
    if sym.text[0] in ":?" or _NUMBER.fullmatch(sym.text):
        raise _error(f"expected {expected}, found {_found(sym)}", sym)
    return sym.text


def _check_args(node: SList, what: str, count: int) -> None:
    """``node`` is ``(head arg1 ... argN)`` with exactly ``count`` arguments."""
    if len(node) - 1 != count:
        plural = "argument" if count == 1 else "arguments"
        raise _error(f"'{what}' takes {count} {plural}, found {len(node) - 1}", node)


def _number(sym: Sym) -> Fraction:
    """The exact value of a decimal number token such as ``0.1``, ``1e3``, ``.5``, ``-2``."""
    if not _NUMBER.fullmatch(sym.text):
        raise _error(f"bad number {_found(sym)}: expected digits such as 12, -0.5 or 1e3", sym)
    try:
        return decimal(sym.text)
    except ValueError as problem:
        raise _error(f"the number {_found(sym)} is {problem}", sym) from None


def _check_exponent(exponent: Expr, node: Node) -> None:
    """A constant exponent must be at most MAX_EXPONENT in magnitude: (^ x 10000)
    expands to a polynomial of that degree, (^ 3 1000000000) to a billion bits."""
    if isinstance(exponent, Num) and abs(exponent.value) > MAX_EXPONENT:
        raise _error(f"the exponent {rough(exponent.value)[:30]} is too large: casplan "
                     f"takes exponents from -{MAX_EXPONENT} to {MAX_EXPONENT}", node)


def _check_constants(expr: Expr, node: Node) -> None:
    """The constants ``expr`` folds to must be numbers casplan computes with:
    (* 1e300 1e300) is no double."""
    for n in numbers_of(simplify(expr)):
        if not in_range(n):
            raise _error(f"the value {rough(n)} of {_found(node)} is {out_of_range(n)}", node)


def _is_number(sym: Sym) -> bool:
    return bool(_NUMERIC_START.match(sym.text))


def _edit_distance(a: str, b: str) -> int:
    """Insertions, deletions, substitutions and swaps of neighbours turning ``a`` into ``b``."""
    before, row = None, list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i]
        for j, cb in enumerate(b, 1):
            cost = min(row[j] + 1, current[j - 1] + 1, row[j - 1] + (ca != cb))
            if before is not None and i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cost = min(cost, before[j - 2] + 1)
            current.append(cost)
        before, row = row, current
    return row[-1]


# the edit distance takes time quadratic in the names' lengths: no hint for longer ones
_MAX_HINTED = 64


def _typo_of(name: str, names: Iterable[str]) -> str | None:
    """The declared name that ``name`` is most likely a misspelling of, if any:
    one edit away (two for names of 8 characters or more)."""
    if len(name) > _MAX_HINTED:
        return None
    limit = 1 + len(name) // 8
    near = [n for n in names if abs(len(n) - len(name)) <= limit]
    best = min(near, key=lambda n: _edit_distance(name, n), default=None)
    return best if best is not None and _edit_distance(name, best) <= limit else None


def _declared(names: Iterable[str]) -> str:
    names = sorted(names)
    shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
    return f"(declared: {shown})" if names else "(none declared)"


def _sections(form: SList, kind: str) -> tuple[str, list[SList]]:
    """Check ``(define (kind name) section...)``; return the name and the sections."""
    if _head(form) != "define":
        raise _error(f"expected '(define ...)', found {_found(form[0] if len(form) else form)}", form)
    if len(form) < 2 or not isinstance(form[1], SList) or _head(form[1]) != kind:
        found = form[1] if len(form) > 1 else form
        other = {"domain": "problem", "problem": "domain"}[kind]
        hint = ""
        if isinstance(found, SList) and _head(found) == other:
            hint = (f": this is a {other} file, where the {kind} file was expected "
                    "(the domain comes first, then the problem)")
        raise _error(f"expected '({kind} <name>)' after 'define', found {_found(found)}{hint}",
                     found)
    header = form[1]
    _check_args(header, kind, 1)
    name = _name(header[1], f"a {kind} name")
    sections = [_list(node, "a section '(:keyword ...)'") for node in form[2:]]
    for section in sections:
        if _head(section) is None:
            raise _error(f"expected a section '(:keyword ...)', found {_found(section)}", section)
    return name, sections


def _keyed(sections: list[SList], allowed: tuple[str, ...], kind: str) -> list[tuple[str, SList]]:
    """Each section with its keyword; unknown keywords and repeated declarations are errors."""
    out = []
    seen: set[str] = set()
    for section in sections:
        key = _head(section)
        if key in _UNSUPPORTED:
            raise UnsupportedError(_UNSUPPORTED[key], section.where)
        if key not in allowed:
            raise _error(f"unknown {kind} section '{key}' (expected one of {', '.join(allowed)})", section[0])
        if key in seen and key not in _REPEATABLE:
            raise _error(f"section '{key}' given twice", section[0])
        seen.add(key)
        out.append((key, section))
    return out


class _Warnings:
    """Says each kind of tolerated quirk once per file."""

    def __init__(self):
        self.said: set[str] = set()

    def once(self, kind: str, message: str, where: str) -> None:
        if kind not in self.said:
            self.said.add(kind)
            warn(message, where)


# --------------------------------------------------------------------------
# typed lists

def _split_dash(items: Iterable[Node], warnings: _Warnings) -> list[Node]:
    """Tolerated: ``-tank`` (no space after the dash) is read as ``- tank``."""
    out: list[Node] = []
    for node in items:
        if isinstance(node, Sym) and len(node.text) > 1 and node.text[0] == "-" and not _is_number(node):
            warnings.once("dash", f"no space after '-' in '{node.text}': read as '- {node.text[1:]}'",
                          node.where)
            out.append(Sym("-", node.file, node.line, node.col))
            out.append(Sym(node.text[1:], node.file, node.line, node.col + 1))
        else:
            out.append(node)
    return out


def _typed_list(items: Iterable[Node], warnings: _Warnings, type_of: Callable[[Node], str],
                expected: str) -> list[tuple[Sym, str]]:
    """``a b - t c`` as [(a, t), (b, t), (c, 'object')]; ``type_of`` reads and checks a type."""
    out: list[tuple[Sym, str]] = []
    pending: list[Sym] = []
    nodes = _split_dash(items, warnings)
    i = 0
    while i < len(nodes):
        node = nodes[i]
        if isinstance(node, Sym) and node.text == "-":
            if i + 1 == len(nodes):
                raise _error("expected a type after '-', found the end of the list", node)
            if not pending:
                raise _error(f"expected {expected} before '-'", node)
            kind = type_of(nodes[i + 1])
            out.extend((sym, kind) for sym in pending)
            pending = []
            i += 2
            continue
        pending.append(_sym(node, expected))
        i += 1
    out.extend((sym, "object") for sym in pending)
    return out


def _type_reader(types: Mapping[str, str]) -> Callable[[Node], str]:
    """Reads a declared type or ``(either t1 t2 ...)`` (kept as the string "either t1 t2")."""
    def one(node: Node) -> str:
        name = _name(node, "a type name")
        if name != "object" and name not in types:
            raise _error(f"undeclared type '{name}' {_declared(types)}", node)
        return name

    def read(node: Node) -> str:
        if isinstance(node, SList) and _head(node) == "either":
            if len(node) < 2:
                raise _error("expected at least one type in '(either ...)'", node)
            return "either " + " ".join(one(n) for n in node[1:])
        return one(node)
    return read


def _parameters(node: Node, types: Mapping[str, str], warnings: _Warnings) -> Parameters:
    """``(?x - t ?y)`` with distinct variables."""
    items = _list(node, "a parameter list '(?x - type ...)'")
    params = _typed_list(items, warnings, _type_reader(types), "a variable '?x'")
    seen: set[str] = set()
    for sym, _ in params:
        if not sym.text.startswith("?") or len(sym.text) == 1:
            raise _error(f"expected a variable '?x', found {_found(sym)}", sym)
        if sym.text in seen:
            raise _error(f"variable '{sym.text}' appears twice in the parameters", sym)
        seen.add(sym.text)
    return tuple((sym.text, kind) for sym, kind in params)


def _object_list(items: Iterable[Node], types: Mapping[str, str], warnings: _Warnings,
                 what: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for sym, kind in _typed_list(items, warnings, _type_reader(types), f"a {what} name"):
        _name(sym, f"a {what} name")
        out[sym.text] = kind
    return out


# --------------------------------------------------------------------------
# conditions, expressions and effects

class _Body:
    """Reads conditions, expressions and effects against the declared symbols.

    ``env`` maps the variables in scope to their types; it holds ``?duration``
    inside durative actions. ``undeclared`` and ``implicit`` collect the domain's
    uses of undeclared constants and functions; they are None in a problem, where
    such uses are errors."""

    def __init__(self, types: Mapping[str, str], predicates: Mapping[str, Parameters],
                 functions: Mapping[str, Parameters], objects: Mapping[str, str],
                 warnings: _Warnings, undeclared: dict[str, Position] | None,
                 implicit: dict[str, Position] | None = None):
        self.types = types
        self.predicates = predicates
        self.functions = functions
        self.objects = objects
        self.warnings = warnings
        self.undeclared = undeclared
        self.implicit = implicit
        self.object_word = "object" if undeclared is None else "constant"

    # -- names

    def lookup(self, kind: str, table: Mapping[str, Parameters], sym: Sym) -> str | None:
        """The declared name ``sym`` means, or None. Tolerated: ``_`` for ``-`` and vice
        versa when only one declared name fits (hvac ``air_flow``, hasp ``total-cost``)."""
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
            typo = _typo_of(sym.text, table)
            hint = f"; did you mean '{typo}'?" if typo else ""
            raise _error(f"unknown {kind} '{sym.text}' {_declared(table)}{hint}", sym)
        return name

    def term(self, node: Node, env: Mapping[str, str]) -> str:
        sym = _sym(node, f"a {self.object_word} or variable")
        if sym.text.startswith("?"):
            if sym.text not in env or sym.text == _DURATION_VAR:
                scope = ", ".join(v for v in env if v != _DURATION_VAR) or "none"
                raise _error(f"variable '{sym.text}' is not a parameter (in scope: {scope})", sym)
            return sym.text
        if sym.text in self.objects:
            return sym.text
        if self.undeclared is None:
            raise _error(f"undefined {self.object_word} '{sym.text}' {_declared(self.objects)}", sym)
        return self._forward_constant(sym)

    def _forward_constant(self, sym: Sym) -> str:
        """Tolerated: the domain names a problem object it does not declare
        (chasing-cars' ``car5``); every problem must then declare it."""
        self.warnings.once(f"constant {sym.text}", f"undeclared constant '{sym.text}' "
                           f"{_declared(self.objects)}: the problem must declare it as an object", sym.where)
        self.undeclared.setdefault(sym.text, _position(sym))
        return sym.text

    def _arguments(self, kind: str, name: str, node: SList, env: Mapping[str, str],
                   table: Mapping[str, Parameters]) -> tuple[str, ...]:
        args = node[1:]
        expected = len(table[name])
        if len(args) != expected:
            raise _error(f"wrong number of arguments for {kind} '{name}': expected {expected}, "
                         f"found {len(args)}", node)
        return tuple(self.term(a, env) for a in args)

    def atom(self, node: SList, env: Mapping[str, str]) -> Atom:
        if not len(node):
            raise _error("expected an atom '(p ...)', found '()'", node)
        name = self.resolve("predicate", self.predicates, _sym(node[0], "a predicate name"))
        return Atom(name, self._arguments("predicate", name, node, env, self.predicates))

    def fluent(self, node: Node, env: Mapping[str, str]) -> Fluent:
        """``(f args)``, or a bare 0-ary function symbol ``f``."""
        if isinstance(node, Sym):
            node = SList((node,), node.file, node.line, node.col)
        if not len(node):
            raise _error("expected a function '(f ...)', found '()'", node)
        name = self._function_name(node, env)
        return Fluent(name, self._arguments("function", name, node, env, self.functions))

    def _function_name(self, node: SList, env: Mapping[str, str]) -> str:
        """Tolerated: a domain may use a function it never declares (linear-race's
        ``max_speed``, utc2's ``time``) when it is not a misspelling of a declared one;
        it is declared from its first use, and every problem must initialise it."""
        sym = _sym(node[0], "a function name")
        if (self.implicit is None or self.lookup("function", self.functions, sym) is not None
                or _typo_of(sym.text, self.functions)):
            return self.resolve("function", self.functions, sym)
        params = tuple((a.text, env[a.text]) if isinstance(a, Sym) and a.text in env
                       else (f"?x{i}", self.objects.get(getattr(a, "text", ""), "object"))
                       for i, a in enumerate(node[1:]))
        self.functions[sym.text] = params
        self.implicit[sym.text] = _position(sym)
        self.warnings.once(f"implicit {sym.text}", f"undeclared function '{sym.text}' with "
                           f"{len(params)} argument(s) is declared from this use; the problem "
                           "must give its values", sym.where)
        return sym.text

    # -- numeric expressions

    def expr(self, node: Node, env: Mapping[str, str]) -> Expr:
        if isinstance(node, Sym):
            return self._symbol_expr(node, env)
        if not len(node):
            raise _error("expected a numeric expression, found '()'", node)
        head = _sym(node[0], "an operator or function name")
        op = head.text
        if op in ARITHMETIC and op != "neg":
            return self._arithmetic(node, op, env)
        if op in FUNCTIONS:
            _check_args(node, op, 1)
            return Op(op, (self.expr(node[1], env),))
        if op == "#t":
            raise _error("'#t' may only appear in a continuous effect (increase f (* #t rate))", head)
        return self.fluent(node, env)

    def _symbol_expr(self, sym: Sym, env: Mapping[str, str]) -> Expr:
        if _is_number(sym):
            return Num(_number(sym))
        if sym.text == _DURATION_VAR:
            if _DURATION_VAR not in env:
                raise _error("'?duration' outside a durative action", sym)
            return DurationVar()
        if sym.text == "#t":
            raise _error("'#t' may only appear in a continuous effect (increase f (* #t rate))", sym)
        if sym.text.startswith("?"):
            raise _error(f"expected a numeric expression, found variable '{sym.text}'", sym)
        return self.fluent(sym, env)

    def _arithmetic(self, node: SList, op: str, env: Mapping[str, str]) -> Expr:
        args = tuple(self.expr(a, env) for a in node[1:])
        if op in ("/", "^"):
            _check_args(node, op, 2)
        if op == "^":
            _check_exponent(simplify(args[1]), node[2])
        elif not args:
            raise _error(f"expected at least one argument for '{op}'", node)
        if op == "-" and len(args) == 1:
            return simplify(Op("neg", args)) if isinstance(args[0], Num) else Op("neg", args)
        _check_constants(Op(op, args), node)
        return Op(op, args)

    # -- conditions

    def condition(self, node: Node, env: Mapping[str, str]) -> Condition:
        node = _list(node, "a condition '(...)'")
        if not len(node):
            return TRUE
        head = _head(node)
        if head is None:
            raise _error(f"expected a predicate or connective, found {_found(node[0])}", node[0])
        if head in _UNSUPPORTED:
            raise UnsupportedError(_UNSUPPORTED[head], node.where)
        if head == "and":
            return make_and(self.condition(a, env) for a in node[1:])
        if head == "or":
            return make_or(self.condition(a, env) for a in node[1:])
        if head == "not":
            _check_args(node, "not", 1)
            if self._never_declared(node[1]):
                return TRUE
            return Not(self.condition(node[1], env))
        if head == "imply":
            _check_args(node, "imply", 2)
            return make_or([Not(self.condition(node[1], env)), self.condition(node[2], env)])
        if head in ("exists", "forall"):
            _check_args(node, head, 2)
            params = _parameters(node[1], self.types, self.warnings)
            return Quantified(head, params, self.condition(node[2], {**env, **dict(params)}))
        if head in COMPARISONS:
            return self._comparison(node, head, env)
        return self.atom(node, env)

    def _never_declared(self, node: Node) -> bool:
        """Tolerated in a problem: ``(not (p ...))`` for a predicate the domain does not
        declare (descent-enhsp's ``(not (crashed))``) always holds."""
        if self.undeclared is not None or not isinstance(node, SList) or _head(node) is None:
            return False
        sym = node[0]
        if _head(node) in _CONNECTIVES or self.lookup("predicate", self.predicates, sym) is not None:
            return False
        self.warnings.once(f"never {sym.text}", f"undeclared predicate '{sym.text}' "
                           f"{_declared(self.predicates)}: '(not {node})' always holds", node.where)
        return True

    def _is_term(self, node: Node) -> bool:
        """An object or variable (not ``?duration``, not a 0-ary function)."""
        if not isinstance(node, Sym) or node.text == _DURATION_VAR:
            return False
        return node.text.startswith("?") or (node.text in self.objects and node.text not in self.functions)

    def _comparison(self, node: SList, op: str, env: Mapping[str, str]) -> Condition:
        _check_args(node, op, 2)
        left, right = node[1], node[2]
        if op == "=" and self._is_term(left) and self._is_term(right):
            return Equal(self.term(left, env), self.term(right, env))
        return Compare(op, self.expr(left, env), self.expr(right, env))

    # -- effects

    def effects(self, node: Node, env: Mapping[str, str], context: str) -> list[Effect]:
        """The effects of ``node``. ``context`` is 'discrete' (no ``#t``), 'continuous'
        (a durative action outside at start/at end) or 'process'."""
        node = _list(node, "an effect '(...)'")
        if not len(node):
            return []
        head = _head(node)
        if head == "and":
            return [e for a in node[1:] for e in self.effects(a, env, context)]
        if head == "not":
            _check_args(node, "not", 1)
            return [DeleteEffect(self.atom(_list(node[1], "an atom '(p ...)'"), env))]
        if head == "forall":
            _check_args(node, "forall", 2)
            params = _parameters(node[1], self.types, self.warnings)
            inner = self.effects(node[2], {**env, **dict(params)}, context)
            return [UniversalEffect(params, tuple(inner))]
        if head == "when":
            _check_args(node, "when", 2)
            return [ConditionalEffect(self.condition(node[1], env),
                                      tuple(self.effects(node[2], env, context)), _position(node))]
        if head in _NUMERIC_OPS:
            return [self._numeric_effect(node, head, env, context)]
        if head is None:
            raise _error(f"expected an effect, found {_found(node[0])}", node[0])
        return [AddEffect(self.atom(node, env))]

    def _numeric_effect(self, node: SList, op: str, env: Mapping[str, str], context: str) -> Effect:
        _check_args(node, op, 2)
        target = self.fluent(node[1], env)
        rate = self._rate(node[2], env) if op in ("increase", "decrease") else None
        if rate is None and context == "process" and op in ("increase", "decrease"):
            rate = self._implicit_rate(node, env)
        if rate is None:
            return NumericEffect(op, target, self.expr(node[2], env))
        if context == "discrete":
            raise _error("continuous effect (#t) outside a process or durative action", node)
        return ContinuousEffect(target, rate if op == "increase" else simplify(Op("neg", (rate,))))

    def _implicit_rate(self, node: SList, env: Mapping[str, str]) -> Expr:
        """Tolerated: a process effect without ``#t`` (hasp's ``(increase (total-cost) c)``);
        a process acts all the time it runs, so the value can only be a rate."""
        self.warnings.once("implicit #t", f"process effect {_found(node)} has no '#t': read as "
                           f"a rate, (* #t {node[2]})", node.where)
        return self.expr(node[2], env)

    def _rate(self, node: Node, env: Mapping[str, str]) -> Expr | None:
        """The rate of ``#t``, ``(#t)``, ``(* #t e)`` or ``(* e #t)``; None when there is no ``#t``."""
        if isinstance(node, Sym):
            return ONE if node.text == "#t" else None
        if len(node) == 1 and _head(node) == "#t":
            return ONE
        if _head(node) != "*":
            return None
        factors = node[1:]
        ticks = [n for n in factors if isinstance(n, Sym) and n.text == "#t"]
        if len(ticks) != 1:
            return None
        rest = [self.expr(n, env) for n in factors if n is not ticks[0]]
        if not rest:
            return ONE
        return rest[0] if len(rest) == 1 else Op("*", tuple(rest))


# --------------------------------------------------------------------------
# domain

def parse_domain(path: str) -> Domain:
    """Read and check a PDDL+ domain file."""
    return _domain(read_file(path, "the domain"))


def parse_domain_text(text: str, filename: str = "domain.pddl") -> Domain:
    """As ``parse_domain`` for text already in memory (``filename`` is used in messages)."""
    return _domain(read_text(text, filename))


def _domain(doc: Document) -> Domain:
    name, sections = _sections(doc.form, "domain")
    _ignore_trailing(doc.trailing)
    warnings = _Warnings()
    keyed = _keyed(sections, _DOMAIN_SECTIONS, "domain")
    declarations = {key: s for key, s in keyed if key in (":requirements", ":types", ":constants",
                                                         ":predicates", ":functions")}
    if ":requirements" not in declarations:
        warnings.once("requirements", "domain has no :requirements section; reading it as PDDL+",
                      doc.form.where)
    requirements = _requirements(declarations.get(":requirements"))
    types = _types(declarations.get(":types"), warnings)
    constants = _object_list(_items(declarations.get(":constants")), types, warnings, "constant")
    predicates = _signatures(declarations.get(":predicates"), types, warnings, "predicate")
    functions = _signatures(declarations.get(":functions"), types, warnings, "function")
    domain = Domain(name, doc.form.file, requirements, types, constants, predicates, functions)
    body = _Body(types, predicates, functions, constants, warnings, domain.undeclared_constants,
                 domain.implicit_functions)
    for key, section in keyed:
        if key in _OPERATORS:
            _OPERATORS[key](domain, section, body)
    return domain


def _ignore_trailing(trailing: Iterable[SList]) -> None:
    for node in trailing:
        warn(f"{_found(node)} after the end of the (define ...) form is ignored", node.where)


def _items(section: SList | None) -> tuple[Node, ...]:
    return section[1:] if section is not None else ()


def _requirements(section: SList | None) -> tuple[str, ...]:
    out = []
    for node in _items(section):
        sym = _sym(node, "a requirement such as ':fluents'")
        if not sym.text.startswith(":"):
            raise _error(f"expected a requirement such as ':fluents', found {_found(sym)}", sym)
        out.append(sym.text)
    return tuple(out)


def _types(section: SList | None, warnings: _Warnings) -> dict[str, str]:
    """Type -> parent. A parent named only after '-' is declared implicitly below 'object'."""
    types: dict[str, str] = {}

    def parent(node: Node) -> str:
        name = _name(node, "a type name")
        if name != "object":
            types.setdefault(name, "object")
        return name

    for sym, sup in _typed_list(_items(section), warnings, parent, "a type name"):
        name = _name(sym, "a type name")
        if name == "object":
            continue
        if types.get(name, "object") not in ("object", sup):
            raise _error(f"type '{name}' declared with two parents '{types[name]}' and '{sup}'", sym)
        types[name] = sup
    _check_acyclic(types, section)
    return types


def _check_acyclic(types: Mapping[str, str], section: SList | None) -> None:
    for start in types:
        seen, kind = {start}, types[start]
        while kind in types:
            if kind in seen:
                raise _error(f"type '{start}' is its own ancestor", section)
            seen.add(kind)
            kind = types[kind]


def _signatures(section: SList | None, types: Mapping[str, str], warnings: _Warnings,
                kind: str) -> dict[str, Parameters]:
    """Predicate or function declarations; functions may carry ``- number``."""
    out: dict[str, Parameters] = {}
    nodes = _split_dash(_items(section), warnings)
    i = 0
    while i < len(nodes):
        decl = _list(nodes[i], f"a {kind} declaration '(name ?x - type ...)'")
        i += 1
        if kind == "function" and i < len(nodes) and isinstance(nodes[i], Sym) and nodes[i].text == "-":
            result = nodes[i + 1] if i + 1 < len(nodes) else nodes[i]
            if not isinstance(result, Sym) or result.text != "number":
                raise UnsupportedError(f"only numeric functions ('- number') are supported, found "
                                       f"{_found(result)}", result.where)
            i += 2
        if not len(decl):
            raise _error(f"expected a {kind} declaration '(name ?x - type ...)', found '()'", decl)
        name = _name(decl[0], f"a {kind} name")
        params = _parameters(SList(decl[1:], decl.file, decl.line, decl.col), types, warnings)
        out[name] = _merge_declaration(out.get(name), params, kind, name, decl, warnings)
    return out


def _merge_declaration(old: Parameters | None, new: Parameters, kind: str, name: str,
                       node: SList, warnings: _Warnings) -> Parameters:
    """Tolerated: a symbol declared twice with the same arity (hasp's ``bound_south``)
    takes either type at each differing position."""
    if old is None or old == new:
        return new
    if len(old) != len(new):
        raise _error(f"{kind} '{name}' declared again with {len(new)} parameters "
                     f"instead of {len(old)}", node)
    warnings.once(f"redeclared {name}", f"{kind} '{name}' declared twice; its parameters accept "
                  "either declared type", node.where)
    return tuple((var, _union(t_old, t_new)) for (var, t_old), (_, t_new) in zip(old, new))


def _union(a: str, b: str) -> str:
    """The type that accepts objects of type ``a`` or ``b`` (either of them may be an ``either``)."""
    kinds = list(dict.fromkeys(a.removeprefix("either ").split() + b.removeprefix("either ").split()))
    return kinds[0] if len(kinds) == 1 else "either " + " ".join(kinds)


def _keywords(node: SList, start: int, allowed: tuple[str, ...], what: str) -> dict[str, Node]:
    """``:key value`` pairs of an operator block."""
    out: dict[str, Node] = {}
    i = start
    while i < len(node):
        key = _sym(node[i], f"a keyword ({', '.join(allowed)})")
        if key.text not in allowed:
            raise _error(f"unknown keyword {_found(key)} in {what} "
                         f"(expected one of {', '.join(allowed)})", key)
        if i + 1 == len(node):
            raise _error(f"expected a value after '{key.text}', found the end of the {what}", key)
        if key.text in out:
            raise _error(f"'{key.text}' given twice in {what}", key)
        out[key.text] = node[i + 1]
        i += 2
    return out


def _operator_head(section: SList, body: _Body,
                   allowed: tuple[str, ...]) -> tuple[str, dict[str, Node], Parameters]:
    """Name, ``:keyword value`` fields and parameters of an action, process, event or constraint."""
    kind = section[0].text[1:]
    if len(section) < 2:
        raise _error(f"expected a name after ':{kind}'", section)
    name = _name(section[1], f"a {kind} name")
    what = f"{kind} '{name}'"
    fields = _keywords(section, 2, allowed, what)
    params = _parameters(fields[":parameters"], body.types, body.warnings) if ":parameters" in fields else ()
    return name, fields, params


def _instant(domain: Domain, section: SList, body: _Body) -> None:
    """``:action``, ``:process`` and ``:event``."""
    kind = section[0].text[1:]
    name, fields, params = _operator_head(section, body, (":parameters", ":precondition", ":effect"))
    env = dict(params)
    pre = body.condition(fields[":precondition"], env) if ":precondition" in fields else TRUE
    context = "process" if kind == "process" else "discrete"
    effects = body.effects(fields[":effect"], env, context) if ":effect" in fields else []
    if kind == "process" and not all(isinstance(e, ContinuousEffect) for e in effects):
        raise _error(f"process '{name}' has a discrete effect; processes only have "
                     "continuous effects (increase f (* #t rate))", fields[":effect"])
    schema = ActionSchema(kind, name, params, pre, tuple(effects), _position(section))
    {"action": domain.actions, "process": domain.processes, "event": domain.events}[kind].append(schema)


def _durative(domain: Domain, section: SList, body: _Body) -> None:
    name, fields, params = _operator_head(section, body,
                                          (":parameters", ":duration", ":condition", ":effect"))
    env = {**dict(params), _DURATION_VAR: "number"}
    duration = _duration(fields[":duration"], body, env) if ":duration" in fields else ()
    conditions: dict[str, list[Condition]] = {"start": [], "all": [], "end": []}
    if ":condition" in fields:
        _timed_conditions(fields[":condition"], body, env, conditions)
    effects: dict[str, list[Effect]] = {"start": [], "end": [], "continuous": []}
    if ":effect" in fields:
        _timed_effects(fields[":effect"], body, env, effects)
    domain.durative_actions.append(DurativeActionSchema(
        name, params, duration, make_and(conditions["start"]), make_and(conditions["all"]),
        make_and(conditions["end"]), tuple(effects["start"]), tuple(effects["end"]),
        tuple(effects["continuous"]), _position(section)))


def _duration(node: Node, body: _Body, env: Mapping[str, str]) -> tuple[DurationConstraint, ...]:
    """``(= ?duration e)``, inequalities, or an ``and`` of them."""
    node = _list(node, "a duration constraint '(= ?duration ...)'")
    if not len(node):
        return ()
    if _head(node) == "and":
        return tuple(c for a in node[1:] for c in _duration(a, body, env))
    op = _head(node)
    on_duration = len(node) == 3 and isinstance(node[1], Sym) and node[1].text == _DURATION_VAR
    if op not in COMPARISONS or not on_duration:
        raise _error(f"expected a duration constraint '(= ?duration ...)', found {_found(node)}", node)
    return (DurationConstraint(op, body.expr(node[2], env)),)


_WHEN = {("at", "start"): "start", ("over", "all"): "all", ("at", "end"): "end"}


def _timed(node: Node, expected: str) -> tuple[str | None, SList]:
    """For ``(at start x)`` etc. the time key and x; (None, node) for ``and``/``()``."""
    node = _list(node, expected)
    if not len(node) or _head(node) == "and":
        return None, node
    key = (_head(node), node[1].text if len(node) > 1 and isinstance(node[1], Sym) else None)
    if key not in _WHEN or len(node) != 3:
        raise _error(f"expected {expected}, found {_found(node)}", node)
    return _WHEN[key], node[2]


def _timed_conditions(node: Node, body: _Body, env: Mapping[str, str],
                      out: dict[str, list[Condition]]) -> None:
    when, inner = _timed(node, "'(at start ...)', '(over all ...)' or '(at end ...)'")
    if when is None:
        for part in inner[1:]:
            _timed_conditions(part, body, env, out)
    else:
        out[when].append(body.condition(inner, env))


def _timed_effects(node: Node, body: _Body, env: Mapping[str, str], out: dict[str, list[Effect]]) -> None:
    """Effects under ``at start``/``at end``; a ``#t`` effect outside them is continuous."""
    node = _list(node, "an effect '(...)'")
    if _head(node) in ("at", "over") and len(node) == 3 and isinstance(node[1], Sym):
        when, inner = _timed(node, "'(at start ...)' or '(at end ...)'")
        if when == "all":
            raise _error("expected '(at start ...)' or '(at end ...)' in an effect, "
                         "found '(over all ...)'", node)
        out[when].extend(body.effects(inner, env, "discrete"))
    elif _head(node) == "and" or not len(node):
        for part in node[1:]:
            _timed_effects(part, body, env, out)
    else:
        for effect in body.effects(node, env, "continuous"):
            if not isinstance(effect, ContinuousEffect):
                raise _error("a discrete effect of a durative action must be inside "
                             "'(at start ...)' or '(at end ...)'", node)
            out["continuous"].append(effect)


def _constraint(section: SList, body: _Body) -> ConstraintSchema:
    name, fields, params = _operator_head(section, body, (":parameters", ":condition"))
    cond = body.condition(fields[":condition"], dict(params)) if ":condition" in fields else TRUE
    return ConstraintSchema(name, params, cond, _position(section))


_OPERATORS: dict[str, Callable[[Domain, SList, _Body], None]] = {
    ":action": _instant,
    ":process": _instant,
    ":event": _instant,
    ":durative-action": _durative,
    ":constraint": lambda domain, section, body: domain.constraints.append(_constraint(section, body)),
}


# --------------------------------------------------------------------------
# problem

def parse_problem(path: str, domain: Domain) -> Problem:
    """Read a PDDL+ problem file and check it against ``domain``."""
    return _problem(read_file(path, "the problem"), domain)


def parse_problem_text(text: str, domain: Domain, filename: str = "problem.pddl") -> Problem:
    """As ``parse_problem`` for text already in memory."""
    return _problem(read_text(text, filename), domain)


def _problem(doc: Document, domain: Domain) -> Problem:
    name, sections = _sections(doc.form, "problem")
    sections = sections + _trailing_metric(doc.trailing)
    warnings = _Warnings()
    keyed = _keyed(sections, _PROBLEM_SECTIONS, "problem")
    by_key = {key: s for key, s in keyed}
    domain_name = _domain_reference(by_key.get(":domain"), domain, doc.form)
    objects = _object_list(_items(by_key.get(":objects")), domain.types, warnings, "object")
    _check_forward_constants(domain, objects, doc.form)
    body = _Body(domain.types, domain.predicates, dict(domain.functions),
                 {**domain.constants, **objects}, warnings, None)
    problem = Problem(name, doc.form.file, domain_name, objects, set(), set(), {}, [], TRUE, [], None)
    for node in _items(by_key.get(":init")):
        _init_element(node, body, problem)
    _check_implicit_functions(domain, problem, doc.form)
    if ":goal" not in by_key:
        raise _error("problem has no (:goal ...) section", doc.form)
    goal = by_key[":goal"]
    _check_args(goal, ":goal", 1)
    problem.goal = body.condition(goal[1], {})
    problem.constraints = [_constraint(s, body) for key, s in keyed if key == ":constraint"]
    if ":metric" in by_key:
        problem.metric = _metric(by_key[":metric"], body)
    return problem


def _trailing_metric(trailing: Iterable[SList]) -> list[SList]:
    """Tolerated: a ``(:metric ...)`` right after the define (descent p20) is read."""
    read = []
    for node in trailing:
        if _head(node) == ":metric":
            warn("(:metric ...) after the end of the (define ...) form: read as part of the problem",
                 node.where)
            read.append(node)
        else:
            _ignore_trailing([node])
    return read


def _check_forward_constants(domain: Domain, objects: Mapping[str, str], form: SList) -> None:
    for name, where in domain.undeclared_constants.items():
        if name not in objects:
            raise _error(f"the domain uses '{name}' (at {where}) without declaring it as a constant, "
                         "and this problem does not declare it as an object", form)


def _check_implicit_functions(domain: Domain, problem: Problem, form: SList) -> None:
    given = {f.name for f in problem.init_values}
    for name, where in domain.implicit_functions.items():
        if name not in given:
            raise _error(f"the domain uses the function '{name}' (at {where}) without declaring "
                         "it, and this problem gives it no value", form)


def _domain_reference(section: SList | None, domain: Domain, form: SList) -> str:
    """The ``:domain`` name; tolerated: it may differ from the domain's name."""
    if section is None:
        raise _error("problem has no (:domain ...) section", form)
    _check_args(section, ":domain", 1)
    name = _name(section[1], "a domain name")
    if name != domain.name:
        warn(f"problem is for domain '{name}' but the domain is '{domain.name}'; "
             "reading it with the given domain", section[1].where)
    return name


_INIT_ELEMENT = "an initial fact '(p ...)', '(not (p ...))' or value '(= (f ...) n)'"


def _init_element(node: Node, body: _Body, problem: Problem) -> None:
    """One element of ``:init``, possibly a timed initial literal ``(at t element)``."""
    node = _list(node, _INIT_ELEMENT)
    if _head(node) == "at" and len(node) == 3 and isinstance(node[1], Sym) and _is_number(node[1]):
        effect = _init_literal(node[2], body)
        if effect is not None:
            problem.timed_literals.append(TimedLiteral(_number(node[1]), effect))
        return
    effect = _init_literal(node, body)
    if isinstance(effect, AddEffect):
        problem.init_true.add(effect.atom)
    elif isinstance(effect, DeleteEffect):
        problem.init_false.add(effect.atom)
    elif isinstance(effect, NumericEffect):
        problem.init_values[effect.fluent] = effect.value.value


def _init_literal(node: Node, body: _Body) -> AddEffect | DeleteEffect | NumericEffect | None:
    """A fact, ``(not fact)`` or ``(= f n)`` of ``:init``; None for an ignored undeclared symbol."""
    node = _list(node, _INIT_ELEMENT)
    head = _head(node)
    if head is None:
        raise _error(f"expected {_INIT_ELEMENT}, found {_found(node)}", node)
    if head == "=":
        _check_args(node, "=", 2)
        if _undeclared_in_init("function", body, node[1]):
            return None
        value = simplify(body.expr(node[2], {}))
        if not isinstance(value, Num):
            raise _error(f"expected a number, found {_found(node[2])}", node[2])
        return NumericEffect("assign", body.fluent(node[1], {}), value)
    if head == "not":
        _check_args(node, "not", 1)
        inner = _list(node[1], "an atom '(p ...)'")
        if _undeclared_in_init("predicate", body, inner):
            return None
        return DeleteEffect(body.atom(inner, {}))
    if _undeclared_in_init("predicate", body, node):
        return None
    return AddEffect(body.atom(_sole_objects(node, body), {}))


def _sole_objects(node: SList, body: _Body) -> SList:
    """Tolerated: a fact written without its arguments where each parameter's
    type has exactly one object (every zermelo problem's ``(ahead)``, with one
    ship) names those objects; with a warning."""
    name = body.lookup("predicate", body.predicates, node[0]) if len(node) == 1 else None
    params = body.predicates.get(name, ()) if name else ()
    if not params:
        return node
    types = Types(body.types, body.objects)
    sole = [types.members(kind) for _, kind in params]
    if any(len(objects) != 1 for objects in sole):
        return node
    args = tuple(Sym(objects[0], node.file, node.line, node.col) for objects in sole)
    filled = SList((node[0], *args), node.file, node.line, node.col)
    body.warnings.once(f"sole {name}", f"'{node}' has no arguments, but '{name}' takes "
                       f"{len(params)}: read as '{filled}', the only "
                       f"{' and '.join(kind for _, kind in params)} there is", node.where)
    return filled


def _undeclared_in_init(kind: str, body: _Body, node: Node) -> bool:
    """Tolerated: a value of a function the domain never declares (ENHSP generators'
    ``(uptime gen_1)``, linear-race's ``(final_distance)``) declares it for this
    problem, whose goal may use it; facts of undeclared predicates cannot matter and
    are ignored. Both get a warning; a name that looks like a misspelling of a
    declared one is an error instead."""
    sym = node if isinstance(node, Sym) else (node[0] if len(node) else None)
    if not isinstance(sym, Sym):
        return False
    table = body.functions if kind == "function" else body.predicates
    if body.lookup(kind, table, sym) is not None:
        return False
    if _typo_of(sym.text, table):
        body.resolve(kind, table, sym)
    if kind == "function":
        body.warnings.once(f"init {sym.text}", f"undeclared function '{sym.text}' is declared "
                           f"from its value in :init {_declared(table)}", sym.where)
        args = node[1:] if isinstance(node, SList) else ()     # (= name 5) takes none
        table[sym.text] = tuple((f"?x{i}", body.objects.get(getattr(a, "text", ""), "object"))
                                for i, a in enumerate(args))
        return False
    body.warnings.once(f"init {sym.text}", f"undeclared {kind} '{sym.text}' in :init is ignored "
                       f"{_declared(table)}", sym.where)
    return True


def _metric(section: SList, body: _Body) -> Metric:
    _check_args(section, ":metric", 2)
    direction = _sym(section[1], "'minimize' or 'maximize'")
    if direction.text not in ("minimize", "maximize"):
        raise _error(f"expected 'minimize' or 'maximize', found {_found(direction)}", direction)
    with_time = _Body(body.types, body.predicates, {**body.functions, "total-time": ()},
                      body.objects, body.warnings, None)
    return Metric(direction.text, with_time.expr(section[2], {}))
