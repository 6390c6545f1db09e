"""Effects: discrete, numeric, continuous (``#t``), conditional and universal."""
from __future__ import annotations

from typing import Mapping

from ..expr import ONE, Expr, Op, simplify
from .ast import (AddEffect, ConditionalEffect, ContinuousEffect, DeleteEffect, Effect,
                  NumericEffect, UniversalEffect)
from .declarations import parameters
from .expressions import read_condition, read_expr
from .reader import Node, SList, Sym
from .symbols import Symbols
from .syntax import check_args, error, expect_list, found, head_of, position

_NUMERIC_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")


def read_effects(symbols: Symbols, node: Node, env: Mapping[str, str], context: str) -> list[Effect]:
    """The effects of ``node``. ``context`` is 'discrete' (no ``#t``), 'continuous'
    (a durative action outside at start/at end) or 'process'."""
    node = expect_list(node, "an effect '(...)'")
    if not len(node):
        return []
    head = head_of(node)
    if head == "and":
        return [e for a in node[1:] for e in read_effects(symbols, a, env, context)]
    if head == "not":
        check_args(node, "not", 1)
        return [DeleteEffect(symbols.atom(expect_list(node[1], "an atom '(p ...)'"), env))]
    if head == "forall":
        check_args(node, "forall", 2)
        params = parameters(node[1], symbols.types, symbols.warnings)
        inner = read_effects(symbols, node[2], {**env, **dict(params)}, context)
        return [UniversalEffect(params, tuple(inner))]
    if head == "when":
        check_args(node, "when", 2)
        return [ConditionalEffect(read_condition(symbols, node[1], env),
                                  tuple(read_effects(symbols, node[2], env, context)), position(node))]
    if head in _NUMERIC_OPS:
        return [_numeric_effect(symbols, node, head, env, context)]
    if head is None:
        raise error(f"expected an effect, found {found(node[0])}", node[0])
    return [AddEffect(symbols.atom(node, env))]


def _numeric_effect(symbols: Symbols, node: SList, op: str, env: Mapping[str, str], context: str) -> Effect:
    check_args(node, op, 2)
    target = symbols.fluent(node[1], env)
    rate = _rate(symbols, node[2], env) if op in ("increase", "decrease") else None
    if rate is None and context == "process" and op in ("increase", "decrease"):
        rate = _implicit_rate(symbols, node, env)
    if rate is None:
        return NumericEffect(op, target, read_expr(symbols, node[2], env))
    if context == "discrete":
        raise error("continuous effect (#t) outside a process or durative action", node)
    return ContinuousEffect(target, rate if op == "increase" else simplify(Op("neg", (rate,))))


def _implicit_rate(symbols: Symbols, node: SList, env: Mapping[str, str]) -> Expr:
    """Tolerated: a process effect without ``#t`` (``(increase (total-cost) c)``);
    a process acts all the time it runs, so the value can only be a rate."""
    symbols.warnings.once("implicit #t", f"process effect {found(node)} has no '#t': read as "
                          f"a rate, (* #t {node[2]})", node.where)
    return read_expr(symbols, node[2], env)


def _rate(symbols: Symbols, node: Node, env: Mapping[str, str]) -> Expr | None:
    """The rate of ``#t``, ``(#t)``, ``(* #t e)`` or ``(* e #t)``; None when there is no ``#t``."""
    if isinstance(node, Sym):
        return ONE if node.text == "#t" else None
    if len(node) == 1 and head_of(node) == "#t":
        return ONE
    if head_of(node) != "*":
        return None
    factors = node[1:]
    ticks = [n for n in factors if isinstance(n, Sym) and n.text == "#t"]
    if len(ticks) != 1:
        return None
    rest = [read_expr(symbols, n, env) for n in factors if n is not ticks[0]]
    if not rest:
        return ONE
    return rest[0] if len(rest) == 1 else Op("*", tuple(rest))
