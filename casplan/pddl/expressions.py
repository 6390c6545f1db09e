"""Numeric expressions and conditions of operators, goals and constraints."""
from __future__ import annotations

from typing import Mapping

from ..errors import UnsupportedError
from ..expr import (ARITHMETIC, COMPARISONS, FUNCTIONS, MAX_EXPONENT, TRUE, Compare, Condition,
                    DurationVar, Equal, Expr, Not, Num, Op, Quantified, in_range, make_and, make_or,
                    numbers_of, out_of_range, rough, simplify)
from .declarations import Symbols, parameters
from .reader import Node, SList, Sym
from .syntax import (CONNECTIVES, DURATION_VAR, UNSUPPORTED, check_args, declared, error,
                     expect_list, expect_sym, found, head_of, is_number, number)


def read_expr(symbols: Symbols, node: Node, env: Mapping[str, str]) -> Expr:
    if isinstance(node, Sym):
        return _symbol_expr(symbols, node, env)
    if not len(node):
        raise error("expected a numeric expression, found '()'", node)
    head = expect_sym(node[0], "an operator or function name")
    op = head.text
    if op in ARITHMETIC and op != "neg":
        return _arithmetic(symbols, node, op, env)
    if op in FUNCTIONS:
        check_args(node, op, 1)
        return Op(op, (read_expr(symbols, node[1], env),))
    if op == "#t":
        raise error("'#t' may only appear in a continuous effect (increase f (* #t rate))", head)
    return symbols.fluent(node, env)


def _symbol_expr(symbols: Symbols, sym: Sym, env: Mapping[str, str]) -> Expr:
    if is_number(sym):
        return Num(number(sym))
    if sym.text == DURATION_VAR:
        if DURATION_VAR not in env:
            raise error("'?duration' outside a durative action", sym)
        return DurationVar()
    if sym.text == "#t":
        raise error("'#t' may only appear in a continuous effect (increase f (* #t rate))", sym)
    if sym.text.startswith("?"):
        raise error(f"expected a numeric expression, found variable '{sym.text}'", sym)
    return symbols.fluent(sym, env)


def _arithmetic(symbols: Symbols, node: SList, op: str, env: Mapping[str, str]) -> Expr:
    args = tuple(read_expr(symbols, a, env) for a in node[1:])
    if op in ("/", "^"):
        check_args(node, op, 2)
    if op == "^":
        _check_exponent(simplify(args[1]), node[2])
    elif not args:
        raise error(f"expected at least one argument for '{op}'", node)
    if op == "-" and len(args) == 1:
        return simplify(Op("neg", args)) if isinstance(args[0], Num) else Op("neg", args)
    _check_constants(Op(op, args), node)
    return Op(op, args)


def _check_exponent(exponent: Expr, node: Node) -> None:
    """A constant exponent must be at most MAX_EXPONENT in magnitude: (^ x 10000)
    expands to a polynomial of that degree, (^ 3 1000000000) to a billion bits."""
    if isinstance(exponent, Num) and abs(exponent.value) > MAX_EXPONENT:
        raise error(f"the exponent {rough(exponent.value)[:30]} is too large: casplan "
                    f"takes exponents from -{MAX_EXPONENT} to {MAX_EXPONENT}", node)


def _check_constants(expr: Expr, node: Node) -> None:
    """The constants ``expr`` folds to must be numbers casplan computes with:
    (* 1e300 1e300) is no double."""
    for n in numbers_of(simplify(expr)):
        if not in_range(n):
            raise error(f"the value {rough(n)} of {found(node)} is {out_of_range(n)}", node)


def read_condition(symbols: Symbols, node: Node, env: Mapping[str, str]) -> Condition:
    node = expect_list(node, "a condition '(...)'")
    if not len(node):
        return TRUE
    head = head_of(node)
    if head is None:
        raise error(f"expected a predicate or connective, found {found(node[0])}", node[0])
    if head in UNSUPPORTED:
        raise UnsupportedError(UNSUPPORTED[head], node.where)
    if head == "and":
        return make_and(read_condition(symbols, a, env) for a in node[1:])
    if head == "or":
        return make_or(read_condition(symbols, a, env) for a in node[1:])
    if head == "not":
        check_args(node, "not", 1)
        if _never_declared(symbols, node[1]):
            return TRUE
        return Not(read_condition(symbols, node[1], env))
    if head == "imply":
        check_args(node, "imply", 2)
        return make_or([Not(read_condition(symbols, node[1], env)), read_condition(symbols, node[2], env)])
    if head in ("exists", "forall"):
        check_args(node, head, 2)
        params = parameters(node[1], symbols.types, symbols.warnings)
        return Quantified(head, params, read_condition(symbols, node[2], {**env, **dict(params)}))
    if head in COMPARISONS:
        return _comparison(symbols, node, head, env)
    return symbols.atom(node, env)


def _never_declared(symbols: Symbols, node: Node) -> bool:
    """Tolerated in a problem: ``(not (p ...))`` for a predicate the domain does not
    declare always holds."""
    if symbols.undeclared is not None or not isinstance(node, SList) or head_of(node) is None:
        return False
    sym = node[0]
    if head_of(node) in CONNECTIVES or symbols.lookup("predicate", symbols.predicates, sym) is not None:
        return False
    symbols.warnings.once(f"never {sym.text}", f"undeclared predicate '{sym.text}' "
                          f"{declared(symbols.predicates)}: '(not {node})' always holds", node.where)
    return True


def _is_term(symbols: Symbols, node: Node) -> bool:
    """An object or variable (not ``?duration``, not a 0-ary function)."""
    if not isinstance(node, Sym) or node.text == DURATION_VAR:
        return False
    return node.text.startswith("?") or (node.text in symbols.objects and node.text not in symbols.functions)


def _comparison(symbols: Symbols, node: SList, op: str, env: Mapping[str, str]) -> Condition:
    check_args(node, op, 2)
    left, right = node[1], node[2]
    if op == "=" and _is_term(symbols, left) and _is_term(symbols, right):
        return Equal(symbols.term(left, env), symbols.term(right, env))
    return Compare(op, read_expr(symbols, left, env), read_expr(symbols, right, env))
