"""Records: the plain data classes every stage hands to the next.

``record`` does what ``dataclasses.dataclass`` does for casplan's classes: an
``__init__`` over the fields (the class's own annotations, with defaults and
``field(default_factory=...)``), a ``__repr__``, and value equality, with a
hash when ``frozen``; ``slots`` gives the class ``__slots__``. No inheritance
of fields. Type checkers see it as a dataclass (``dataclass_transform``).

It exists for start-up time: ``dataclass`` compiles four or five methods per
class (and builds slotted classes twice) when the class is defined, where
``record`` compiles only ``__init__``, when the first instance is made, shares
the other methods, and adds them to the class itself (only a slotted class is
made again). With plain dataclasses ``casplan plan
examples/generator`` started 1.44 to 1.54 times as slowly (medians of 20
interleaved runs); with ``record`` it is as fast as with the code templates
this module once used.
"""
from __future__ import annotations

from operator import attrgetter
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


@dataclass_transform(field_specifiers=(field,))
def record(cls=None, /, *, frozen: bool = False, slots: bool = False, eq: bool = True):
    """``cls`` with an ``__init__`` over its annotated fields, a ``__repr__``,
    and value equality (with a hash when frozen), like ``dataclass``."""
    def wrap(cls):
        return _make(cls, frozen, slots, eq)
    return wrap if cls is None else wrap(cls)


def fields(x) -> tuple[str, ...]:
    """The field names of a record or record class, in order."""
    return x._fields


def is_record(x) -> bool:
    """Whether ``x`` is a record (an instance, not the class)."""
    return not isinstance(x, type) and hasattr(type(x), "_fields")


def replace(instance, **changes):
    """A copy of ``instance`` with some fields changed."""
    return type(instance)(**{**as_dict(instance), **changes})


def as_dict(instance) -> dict[str, Any]:
    """The fields of a record by name (values as they are, not converted)."""
    return {name: getattr(instance, name) for name in instance._fields}


def _make(cls, frozen: bool, slots: bool, eq: bool) -> type:
    names = tuple(cls.__dict__.get("__annotations__", {}))
    defaults = {name: cls.__dict__[name] for name in names if name in cls.__dict__}
    methods: dict[str, Any] = {"_fields": names, "__match_args__": names}

    def __init__(self, *args, **kwargs):
        """Compiled at the first instance: a run makes instances of only some classes."""
        made.__init__ = _init(cls.__name__, names, defaults, frozen, "__post_init__" in cls.__dict__)
        made.__init__(self, *args, **kwargs)

    methods["__init__"] = __init__
    if "__repr__" not in cls.__dict__:
        methods["__repr__"] = _repr
    if eq:
        methods["__eq__"], methods["__hash__"] = _comparison(names, frozen)
    if frozen:
        methods.update(__setattr__=_frozen_setattr, __delattr__=_frozen_delattr)
    if slots:
        # __slots__ must be there when the class is made: make it again, without
        # the fields' defaults as class attributes (they live in __init__)
        attributes = {k: v for k, v in cls.__dict__.items()
                      if k not in ("__dict__", "__weakref__") and k not in names}
        made = type(cls)(cls.__name__, cls.__bases__, {**attributes, **methods, "__slots__": names})
        return made
    made = cls
    for name, default in defaults.items():
        if isinstance(default, _Factory):
            delattr(cls, name)
    for name, value in methods.items():
        setattr(cls, name, value)
    return made


_MISSING = object()


def _init(class_name: str, names: tuple[str, ...], defaults: dict[str, Any], frozen: bool, post: bool):
    """``__init__(self, *names)`` compiled from source, as dataclass makes it;
    a default is a default argument, a factory's is called for ``_MISSING``."""
    namespace: dict[str, Any] = {"_MISSING": _MISSING, "_set": object.__setattr__}
    params, body = [], []
    for name in names:
        default = defaults.get(name, _MISSING)
        value = name
        if isinstance(default, _Factory):
            namespace[f"_make_{name}"] = default.make
            params.append(f"{name}=_MISSING")
            value = f"_make_{name}() if {name} is _MISSING else {name}"
        elif default is not _MISSING:
            namespace[f"_default_{name}"] = default
            params.append(f"{name}=_default_{name}")
        elif params and "=" in params[-1]:
            raise TypeError(f"{class_name}: field {name} without a default follows one with a default")
        else:
            params.append(name)
        body.append(f"    _set(self, {name!r}, {value})" if frozen else f"    self.{name} = {value}")
    if post:
        body.append("    self.__post_init__()")
    exec("\n".join([f"def __init__(self, {', '.join(params)}):", *body, "    pass"]), namespace)
    return namespace["__init__"]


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
