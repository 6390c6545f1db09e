"""Actions, processes, events and constraints: an operator's name, fields and parameters."""
from __future__ import annotations

from ..expr import TRUE
from .ast import ActionSchema, ConstraintSchema, ContinuousEffect, Domain, Parameters
from .declarations import parameters
from .effects import read_effects
from .expressions import read_condition
from .reader import Node, SList
from .symbols import Symbols
from .syntax import error, expect_name, expect_sym, found, position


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
