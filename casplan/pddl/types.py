"""Which objects belong to which type: subtypes, and ``either`` types (kept by
the parser as the string ``"either t1 t2"``)."""
from __future__ import annotations

from typing import Mapping


class Types:
    """The objects of each type, given each type's parent and each object's type."""

    def __init__(self, parent: Mapping[str, str], objects: Mapping[str, str]):
        self.parent = dict(parent)
        self.objects = objects
        self._cache: dict[str, tuple[str, ...]] = {}

    def is_subtype(self, sub: str, sup: str) -> bool:
        seen = set()
        while sub not in seen:
            if sub == sup:
                return True
            seen.add(sub)
            sub = self.parent.get(sub, "object")
        return sup == "object"

    def accepts(self, type_name: str, obj_type: str) -> bool:
        if type_name.startswith("either "):
            return any(self.is_subtype(obj_type, t) for t in type_name.split()[1:])
        return self.is_subtype(obj_type, type_name)

    def members(self, type_name: str) -> tuple[str, ...]:
        found = self._cache.get(type_name)
        if found is None:
            found = tuple(o for o, t in self.objects.items() if self.accepts(type_name, t))
            self._cache[type_name] = found
        return found
