"""Plain data classes, made cheaply at import.

``dataclasses.dataclass`` compiles each generated method separately (and makes
slotted classes twice); on casplan's roughly sixty record classes that took
about 30 ms of every run's 130 ms start-up, measured (5 ms with ``record``).
``record`` makes only ``__init__``, when the first instance is made, from
code compiled once for all classes of its shape;
``__eq__``, ``__hash__`` and ``__repr__`` are shared functions over the field
values. It covers what casplan uses: fields from the class's own annotations,
defaults, ``field(default_factory=...)``, ``frozen``, ``slots`` and ``eq``; no
inheritance of fields.
"""
from __future__ import annotations

from operator import attrgetter
from types import CodeType, FunctionType
from typing import Any, Callable, dataclass_transform


class FrozenInstanceError(AttributeError):
    """Assignment to a field of a frozen record."""


class _Factory:
    __slots__ = ("make",)

    def __init__(self, make: Callable[[], Any]) -> None:
        self.make = make


def field(*, default_factory: Callable[[], Any]) -> Any:
    """A field whose default is made afresh for each instance."""
    return _Factory(default_factory)


@dataclass_transform(field_specifiers=(field,))     # type checkers see records as dataclasses
def record(cls=None, /, *, frozen: bool = False, slots: bool = False, eq: bool = True):
    """Give ``cls`` an ``__init__`` over its annotated fields, a ``__repr__``,
    and value equality (with a hash when frozen), like ``dataclass``."""
    def wrap(cls):
        return _make(cls, frozen, slots, eq)
    return wrap if cls is None else wrap(cls)


def fields(instance) -> tuple[str, ...]:
    """The field names of a record, in order."""
    return type(instance)._fields


def is_record(x) -> bool:
    return not isinstance(x, type) and hasattr(type(x), "_fields")


def replace(instance, **changes):
    """A copy of ``instance`` with some fields changed."""
    values = {name: getattr(instance, name) for name in instance._fields}
    values.update(changes)
    return type(instance)(**values)


def as_dict(instance) -> dict[str, Any]:
    """The fields of a record by name (values as they are, not converted)."""
    return {name: getattr(instance, name) for name in instance._fields}


def _repr(self) -> str:
    inner = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._fields)
    return f"{type(self).__qualname__}({inner})"


def _comparison(names: tuple[str, ...], frozen: bool):
    """``__eq__`` and ``__hash__`` (None unless frozen) over the fields' values."""
    key = attrgetter(*names) if names else (lambda self: ())

    def __eq__(self, other):
        if other.__class__ is self.__class__:
            return key(self) == key(other)
        return NotImplemented

    def __hash__(self):
        return hash(key(self))
    return __eq__, (__hash__ if frozen else None)


def _frozen_setattr(self, name, value):
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


def _frozen_delattr(self, name):
    raise FrozenInstanceError(f"cannot delete field {name!r}")


_MISSING = object()
# the code of __init__ by shape (frozen, __post_init__, which fields have a
# default factory), over the placeholder fields _f0, _f1, ...: compiling costs
# 40-75 microseconds a class (41 classes in a small plan: 3 ms, measured), and
# classes of one shape differ only in names, which code.replace() changes
_TEMPLATES: dict[tuple, CodeType] = {}


def _template(frozen: bool, post: bool, factories: tuple[bool, ...]) -> CodeType:
    shape = (frozen, post, factories)
    code = _TEMPLATES.get(shape)
    if code is None:
        params = [f"_f{k}" for k in range(len(factories))]
        body = []
        for name, factory in zip(params, factories):
            value = f"_make{name}() if {name} is _MISSING else {name}" if factory else name
            body.append(f"    _set(self, {name!r}, {value})" if frozen else f"    self.{name} = {value}")
        if post:
            body.append("    self.__post_init__()")
        namespace: dict[str, Any] = {}
        exec("\n".join([f"def __init__(self, {', '.join(params)}):", *(body or ["    pass"])]), namespace)
        code = _TEMPLATES[shape] = namespace["__init__"].__code__
    return code


def _init(names: tuple[str, ...], defaults: dict[str, Any], makers: dict[str, Callable[[], Any]],
          frozen: bool, post: bool) -> FunctionType:
    """``__init__(self, *names)``: a template's code with the field names put in."""
    code = _template(frozen, post, tuple(name in makers for name in names))
    rename = {f"_f{k}": name for k, name in enumerate(names)}
    rename.update({f"_make_f{k}": f"_make_{name}" for k, name in enumerate(names)})
    code = code.replace(co_varnames=tuple(rename.get(n, n) for n in code.co_varnames),
                        co_names=tuple(rename.get(n, n) for n in code.co_names),
                        co_consts=tuple(rename.get(c, c) if isinstance(c, str) else c
                                        for c in code.co_consts))
    namespace = {"_MISSING": _MISSING, "_set": object.__setattr__,
                 **{f"_make_{name}": make for name, make in makers.items()}}
    values = [_MISSING if name in makers else defaults.get(name, _MISSING) for name in names]
    first = next((k for k, name in enumerate(names) if name in defaults or name in makers), len(names))
    return FunctionType(code, namespace, "__init__", tuple(values[first:]) or None)


def _make(cls, frozen: bool, slots: bool, eq: bool):
    names = tuple(cls.__dict__.get("__annotations__", {}))
    defaults: dict[str, Any] = {}
    makers: dict[str, Callable[[], Any]] = {}
    for name in names:
        default = cls.__dict__.get(name, _MISSING)
        if isinstance(default, _Factory):
            makers[name] = default.make
        elif default is not _MISSING:
            defaults[name] = default
        elif defaults or makers:
            raise TypeError(f"{cls.__name__}: field {name} without a default follows one with a default")
    post = "__post_init__" in cls.__dict__
    made: list[type] = []

    def __init__(self, *args, **kwargs):
        # made at the first instance: a run makes instances of about half of
        # the record classes
        made[0].__init__ = _init(names, defaults, makers, frozen, post)
        made[0].__init__(self, *args, **kwargs)

    # defaults live in __init__; a slotted class cannot also keep them as class attributes
    attributes = {k: v for k, v in cls.__dict__.items()
                  if k not in ("__dict__", "__weakref__") and not (k in names and slots)
                  and not isinstance(v, _Factory)}
    attributes.update(__init__=__init__, _fields=names, __match_args__=names)
    attributes.setdefault("__repr__", _repr)
    if eq:
        attributes["__eq__"], attributes["__hash__"] = _comparison(names, frozen)
    if frozen:
        attributes.update(__setattr__=_frozen_setattr, __delattr__=_frozen_delattr)
    if slots:
        attributes["__slots__"] = names
    made.append(type(cls)(cls.__name__, cls.__bases__, attributes))
    return made[0]
