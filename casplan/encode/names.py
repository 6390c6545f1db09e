"""ASP terms for the names of a ground task, and rational constants.

Ground names become readable terms (``refuel gen tank1`` -> ``refuel(gen,tank1)``);
a name that is not a valid clingo identifier is mangled, and a quoted string is
used where mangling would make two names meet. Rationals are written as two
integers ``P,Q`` (clingo has no rationals; clingo-lpx reads the theory term
``P/Q`` exactly). An integer beyond clingo's 32 bits (24000.00001 is
2400000001/100000) is written as a decimal string, which clingo-lpx reads as
a number too; the encoding does ASP arithmetic only on small integers.
"""
from __future__ import annotations

import re
from fractions import Fraction

_INVALID = re.compile(r"[^a-z0-9_]")
_RESERVED = {"not"}
INT_LIMIT = 2**31 - 1


class Names:
    """A one-to-one map from PDDL names to ASP identifiers."""

    def __init__(self) -> None:
        self._ident: dict[str, str] = {}
        self._owner: dict[str, str] = {}

    def ident(self, name: str) -> str:
        known = self._ident.get(name)
        if known is not None:
            return known
        ident = _INVALID.sub("_", name.lower())
        if not ident[:1].isalpha() or ident in _RESERVED:
            ident = "x" + ident
        if self._owner.setdefault(ident, name) != name:
            ident = '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
        self._ident[name] = ident
        return ident

    def term(self, name: str, args: tuple[str, ...] = ()) -> str:
        head = self.ident(name)
        if not args:
            return head
        return f"{head}({','.join(self.ident(a) for a in args)})"

    def ground(self, ground_name: str) -> str:
        """The term of an operator named ``schema arg ...``."""
        schema, *args = ground_name.split()
        return self.term(schema, tuple(args))


def integer(value: int) -> str:
    """An integer as a clingo term: a number, or a decimal string where it does
    not fit clingo's 32-bit integers."""
    return str(value) if abs(value) <= INT_LIMIT else f'"{value}"'


def rational(value: Fraction) -> str:
    """``P,Q`` for the fact arguments of a rational constant."""
    value = Fraction(value)
    return f"{integer(value.numerator)},{integer(value.denominator)}"
