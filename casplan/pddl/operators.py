"""Operators: actions, processes and events, durative actions, constraints, and
their effects (discrete, numeric, continuous ``#t``, conditional and universal)."""
from __future__ import annotations

from typing import Mapping

from ..expr import COMPARISONS, ONE, TRUE, Condition, DurationConstraint, Expr, Op, make_and, simplify
from .ast import (ActionSchema, AddEffect, ConditionalEffect, ConstraintSchema, ContinuousEffect,
                  DeleteEffect, Domain, DurativeActionSchema, Effect, NumericEffect, Parameters,
                  UniversalEffect)
from .declarations import Symbols, parameters
from .expressions import read_condition, read_expr
from .reader import Node, SList, Sym
from .syntax import (DURATION_VAR, check_args, error, expect_list, expect_name, expect_sym, found,
                     head_of, position)


def _keywords(node: SList, start: int, allowed: tuple[str, ...], what: str) -> dict[str, Node]:
    """``:key value`` pairs of an operator block."""
    out: dict[str, Node] = {}
    i = start
    while i < len(node):
        key = expect_sym(node[i], f"a keyword ({', '.join(allowed)})")
        if key.text not in allowed:
            raise error(f"unknown keyword {found(key)} in {what} "
                        f"(expected one of {', '.join(allowed)})", key)
        if i + 1 == len(node):
            raise error(f"expected a value after '{key.text}', found the end of the {what}", key)
        if key.text in out:
            raise error(f"'{key.text}' given twice in {what}", key)
        out[key.text] = node[i + 1]
        i += 2
    return out


def operator_head(section: SList, symbols: Symbols,
                  allowed: tuple[str, ...]) -> tuple[str, dict[str, Node], Parameters]:
    """Name, ``:keyword value`` fields and parameters of an action, process, event or constraint."""
    kind = section[0].text[1:]
    if len(section) < 2:
        raise error(f"expected a name after ':{kind}'", section)
    name = expect_name(section[1], f"a {kind} name")
    what = f"{kind} '{name}'"
    fields = _keywords(section, 2, allowed, what)
    params = ()
    if ":parameters" in fields:
        params = parameters(fields[":parameters"], symbols.types, symbols.warnings)
    return name, fields, params


def instant(domain: Domain, section: SList, symbols: Symbols) -> None:
    """``:action``, ``:process`` and ``:event``."""
    kind = section[0].text[1:]
    name, fields, params = operator_head(section, symbols, (":parameters", ":precondition", ":effect"))
    env = dict(params)
    pre = read_condition(symbols, fields[":precondition"], env) if ":precondition" in fields else TRUE
    context = "process" if kind == "process" else "discrete"
    effects = read_effects(symbols, fields[":effect"], env, context) if ":effect" in fields else []
    if kind == "process" and not all(isinstance(e, ContinuousEffect) for e in effects):
        raise error(f"process '{name}' has a discrete effect; processes only have "
                    "continuous effects (increase f (* #t rate))", fields[":effect"])
    schema = ActionSchema(kind, name, params, pre, tuple(effects), position(section))
    {"action": domain.actions, "process": domain.processes, "event": domain.events}[kind].append(schema)


def constraint(section: SList, symbols: Symbols) -> ConstraintSchema:
    name, fields, params = operator_head(section, symbols, (":parameters", ":condition"))
    cond = read_condition(symbols, fields[":condition"], dict(params)) if ":condition" in fields else TRUE
    return ConstraintSchema(name, params, cond, position(section))


def durative_action(domain: Domain, section: SList, symbols: Symbols) -> None:
    name, fields, params = operator_head(section, symbols,
                                         (":parameters", ":duration", ":condition", ":effect"))
    env = {**dict(params), DURATION_VAR: "number"}
    duration = _duration(fields[":duration"], symbols, env) if ":duration" in fields else ()
    conditions: dict[str, list[Condition]] = {"start": [], "all": [], "end": []}
    if ":condition" in fields:
        _timed_conditions(fields[":condition"], symbols, env, conditions)
    effects: dict[str, list[Effect]] = {"start": [], "end": [], "continuous": []}
    if ":effect" in fields:
        _timed_effects(fields[":effect"], symbols, env, effects)
    domain.durative_actions.append(DurativeActionSchema(
        name, params, duration, make_and(conditions["start"]), make_and(conditions["all"]),
        make_and(conditions["end"]), tuple(effects["start"]), tuple(effects["end"]),
        tuple(effects["continuous"]), position(section)))


def _duration(node: Node, symbols: Symbols, env: Mapping[str, str]) -> tuple[DurationConstraint, ...]:
    """``(= ?duration e)``, inequalities, or an ``and`` of them."""
    node = expect_list(node, "a duration constraint '(= ?duration ...)'")
    if not len(node):
        return ()
    if head_of(node) == "and":
        return tuple(c for a in node[1:] for c in _duration(a, symbols, env))
    op = head_of(node)
    on_duration = len(node) == 3 and isinstance(node[1], Sym) and node[1].text == DURATION_VAR
    if op not in COMPARISONS or not on_duration:
        raise error(f"expected a duration constraint '(= ?duration ...)', found {found(node)}", node)
    return (DurationConstraint(op, read_expr(symbols, node[2], env)),)


_WHEN = {("at", "start"): "start", ("over", "all"): "all", ("at", "end"): "end"}


def _timed(node: Node, expected: str) -> tuple[str | None, SList]:
    """For ``(at start x)`` etc. the time key and x; (None, node) for ``and``/``()``."""
    node = expect_list(node, expected)
    if not len(node) or head_of(node) == "and":
        return None, node
    key = (head_of(node), node[1].text if len(node) > 1 and isinstance(node[1], Sym) else None)
    if key not in _WHEN or len(node) != 3:
        raise error(f"expected {expected}, found {found(node)}", node)
    return _WHEN[key], node[2]


def _timed_conditions(node: Node, symbols: Symbols, env: Mapping[str, str],
                      out: dict[str, list[Condition]]) -> None:
    when, inner = _timed(node, "'(at start ...)', '(over all ...)' or '(at end ...)'")
    if when is None:
        for part in inner[1:]:
            _timed_conditions(part, symbols, env, out)
    else:
        out[when].append(read_condition(symbols, inner, env))


def _timed_effects(node: Node, symbols: Symbols, env: Mapping[str, str],
                   out: dict[str, list[Effect]]) -> None:
    """Effects under ``at start``/``at end``; a ``#t`` effect outside them is continuous."""
    node = expect_list(node, "an effect '(...)'")
    if head_of(node) in ("at", "over") and len(node) == 3 and isinstance(node[1], Sym):
        when, inner = _timed(node, "'(at start ...)' or '(at end ...)'")
        if when == "all":
            raise error("expected '(at start ...)' or '(at end ...)' in an effect, "
                        "found '(over all ...)'", node)
        out[when].extend(read_effects(symbols, inner, env, "discrete"))
    elif head_of(node) == "and" or not len(node):
        for part in node[1:]:
            _timed_effects(part, symbols, env, out)
    else:
        for effect in read_effects(symbols, node, env, "continuous"):
            if not isinstance(effect, ContinuousEffect):
                raise error("a discrete effect of a durative action must be inside "
                            "'(at start ...)' or '(at end ...)'", node)
            out["continuous"].append(effect)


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
