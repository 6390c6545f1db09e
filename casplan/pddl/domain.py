"""The domain file: its declarations, then its operators."""
from __future__ import annotations

from typing import Callable

from .ast import Domain
from .declarations import Symbols, declared_types, object_list, signatures
from .operators import constraint, durative_action, instant
from .reader import Document, SList
from .syntax import (Warnings, error, expect_sym, found, ignore_trailing, keyed_sections,
                     read_sections, section_items)

_DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions",
                    ":action", ":durative-action", ":process", ":event", ":constraint")


def read_domain(doc: Document) -> Domain:
    name, sections = read_sections(doc.form, "domain")
    ignore_trailing(doc.trailing)
    warnings = Warnings()
    keyed = keyed_sections(sections, _DOMAIN_SECTIONS, "domain")
    declarations = {key: s for key, s in keyed if key in (":requirements", ":types", ":constants",
                                                          ":predicates", ":functions")}
    if ":requirements" not in declarations:
        warnings.once("requirements", "domain has no :requirements section; reading it as PDDL+",
                      doc.form.where)
    requirements = _requirements(declarations.get(":requirements"))
    types = declared_types(declarations.get(":types"), warnings)
    constants = object_list(section_items(declarations.get(":constants")), types, warnings, "constant")
    predicates = signatures(declarations.get(":predicates"), types, warnings, "predicate")
    functions = signatures(declarations.get(":functions"), types, warnings, "function")
    domain = Domain(name, doc.form.file, requirements, types, constants, predicates, functions)
    symbols = Symbols(types, predicates, functions, constants, warnings, domain.undeclared_constants,
                      domain.implicit_functions)
    for key, section in keyed:
        if key in _OPERATORS:
            _OPERATORS[key](domain, section, symbols)
    return domain


def _requirements(section: SList | None) -> tuple[str, ...]:
    out = []
    for node in section_items(section):
        sym = expect_sym(node, "a requirement such as ':fluents'")
        if not sym.text.startswith(":"):
            raise error(f"expected a requirement such as ':fluents', found {found(sym)}", sym)
        out.append(sym.text)
    return tuple(out)


_OPERATORS: dict[str, Callable[[Domain, SList, Symbols], None]] = {
    ":action": instant,
    ":process": instant,
    ":event": instant,
    ":durative-action": durative_action,
    ":constraint": lambda domain, section, symbols: domain.constraints.append(constraint(section, symbols)),
}
