"""Durative actions: duration constraints, timed conditions and effects."""
from __future__ import annotations

from typing import Mapping

from ..expr import COMPARISONS, Condition, DurationConstraint, make_and
from .ast import ContinuousEffect, Domain, DurativeActionSchema, Effect
from .effects import read_effects
from .expressions import read_condition, read_expr
from .reader import Node, SList, Sym
from .symbols import Symbols
from .operators import operator_head
from .syntax import DURATION_VAR, error, expect_list, found, head_of, position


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
