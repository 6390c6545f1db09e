"""Numeric expressions and logical conditions shared by the parser, grounder,
encoder and validator.

One set of immutable node classes serves both the lifted domain (arguments may
be variables such as ``?g``) and the ground task (all arguments are objects),
so that grounding is a substitution and nothing downstream needs a second tree.
Constants are exact rationals: the encoder hands them to an exact simplex, and
the validator converts them to floats once.
"""
from __future__ import annotations

import math
import sys
from fractions import Fraction
from typing import Callable, Iterable, Iterator, Mapping, Union

from ..record import record


# --------------------------------------------------------------------------
# numeric expressions

@record(frozen=True, slots=True)
class Num:
    value: Fraction

    def __str__(self) -> str:
        return format_number(self.value)


@record(frozen=True, slots=True)
class Fluent:
    """A numeric fluent ``(name arg ...)``; ground when no argument starts with ``?``."""
    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name,) + self.args) + ")"


@record(frozen=True, slots=True)
class DurationVar:
    """``?duration`` of the enclosing durative action."""

    def __str__(self) -> str:
        return "?duration"


@record(frozen=True, slots=True)
class Op:
    """An operator applied to arguments: ``+ - * / ^ neg sin cos sqrt exp abs``."""
    op: str
    args: tuple["Expr", ...]

    def __str__(self) -> str:
        name = "-" if self.op == "neg" else self.op
        return "(" + " ".join([name] + [str(a) for a in self.args]) + ")"


Expr = Union[Num, Fluent, DurationVar, Op]

ARITHMETIC = {"+", "-", "*", "/", "^", "neg"}
FUNCTIONS = {"sin", "cos", "sqrt", "exp", "abs", "log"}

# Not in PDDL: closed-form integrals of sin, cos and exp use them
# (casplan.task.dynamics), stated so that a rate of 0 divides nothing.
INTERNAL: dict[str, Callable[[float], float]] = {
    "sinc": lambda z: math.sin(z) / z if z else 1.0,        # sin(z) / z
    "exprel": lambda z: math.expm1(z) / z if z else 1.0,    # (exp(z) - 1) / z
}

ZERO = Num(Fraction(0))
ONE = Num(Fraction(1))


def format_number(value: Fraction | float) -> str:
    if isinstance(value, Fraction) and value.denominator == 1:
        return str(value.numerator)
    return repr(float(value))


def num(value) -> Num:
    return Num(Fraction(value))


# Numbers are exact rationals, but the validator simulates and the plan is
# printed in doubles: a number outside a double's normal range (or its text
# 1e-999999999, whose exact value has a billion digits) is refused where it is
# written, and exact powers stop where their digits would explode.
LARGEST = Fraction(sys.float_info.max)
SMALLEST = Fraction(sys.float_info.min)
MAX_NUMBER_TEXT = 1000          # characters of one number
MAX_EXACT_BITS = 100_000        # of an exact power's numerator or denominator
MAX_EXPONENT = 1000             # of a constant integer exponent written in a file


def decimal(text: str) -> Fraction:
    """The exact value of the decimal number ``text`` (12, -0.5, 1e3, .5);
    ValueError saying why not ("too large: ...") when it is too long or outside
    the range of ``in_range``."""
    if len(text) > MAX_NUMBER_TEXT:
        raise ValueError(f"too long ({len(text)} characters): casplan reads numbers of up "
                         f"to {MAX_NUMBER_TEXT}")
    approximate = float(text)
    if approximate == 0 and not any(c in "123456789" for c in text.lower().partition("e")[0]):
        return Fraction(0)          # Fraction("0e999999999") would compute 10 ** 999999999
    value = Fraction(text) if math.isfinite(approximate) and approximate else None
    if value is None or not in_range(value):
        raise ValueError(out_of_range(approximate))
    return value


def in_range(value: Fraction) -> bool:
    """Whether ``value`` is 0 or within the normal range of a double."""
    return value == 0 or SMALLEST <= abs(value) <= LARGEST


def out_of_range(value: Fraction | float) -> str:
    """Why a number outside the range of ``in_range`` is refused."""
    if abs(value) > 1:
        return "too large: casplan takes magnitudes up to 1.8e308 (a double's)"
    return "too small: casplan takes magnitudes from 2.2e-308 (a double's) and 0"


def as_float(value: Fraction) -> float:
    """The double nearest ``value``, infinite beyond the range of doubles (a
    product of numbers in range can leave it) as IEEE arithmetic has it."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def rough(value: Fraction) -> str:
    """``value`` for a message, also where a double cannot hold it."""
    if in_range(value):
        return format_number(value)
    bits = abs(value.numerator).bit_length() - value.denominator.bit_length()
    return f"{'-' if value < 0 else ''}about 1e{round(bits * math.log10(2))}"


def apply_float(op: str, args: list[float]) -> float:
    """The value of ``op`` on floats (the validator's and the numerical method's arithmetic)."""
    if op == "+":
        return sum(args)
    if op == "-":
        return args[0] - sum(args[1:]) if len(args) > 1 else -args[0]
    if op == "neg":
        return -args[0]
    if op == "*":
        r = 1.0
        for a in args:
            r *= a
        return r
    if op == "/":
        return args[0] / args[1]
    if op == "^":
        return args[0] ** args[1]
    if op in INTERNAL:
        return INTERNAL[op](args[0])
    return getattr(math, "fabs" if op == "abs" else op)(args[0])


def _apply_exact(op: str, args: list[Fraction]) -> Fraction | None:
    """Exact value of ``op`` on rationals, or None when it is not rational."""
    if op == "+":
        return sum(args, Fraction(0))
    if op == "-":
        return args[0] - sum(args[1:], Fraction(0)) if len(args) > 1 else -args[0]
    if op == "neg":
        return -args[0]
    if op == "*":
        r = Fraction(1)
        for a in args:
            r *= a
        return r
    if op == "/":
        return None if args[1] == 0 else args[0] / args[1]
    if op == "^":
        base, exponent = args
        size = max(base.numerator.bit_length(), base.denominator.bit_length())
        if exponent.denominator == 1 and (base != 0 or exponent >= 0) \
                and abs(exponent) * size <= MAX_EXACT_BITS:
            return base ** int(exponent)
        return None
    if op == "abs":
        return abs(args[0])
    return None


def evaluate(expr: Expr, values: Mapping[Fluent, float], duration: float | None = None) -> float:
    """Float value of a ground expression; KeyError names an undefined fluent."""
    if isinstance(expr, Num):
        return as_float(expr.value)
    if isinstance(expr, Fluent):
        return values[expr]
    if isinstance(expr, DurationVar):
        if duration is None:
            raise KeyError("?duration")
        return duration
    return apply_float(expr.op, [evaluate(a, values, duration) for a in expr.args])


def compile_expr(expr: Expr, index: Mapping[Fluent, int]) -> Callable:
    """A fast float evaluator ``f(values_list, duration)`` for repeated simulation."""
    if isinstance(expr, Num):
        v = as_float(expr.value)
        return lambda xs, d=None: v
    if isinstance(expr, Fluent):
        i = index[expr]
        return lambda xs, d=None: xs[i]
    if isinstance(expr, DurationVar):
        return lambda xs, d=None: d
    parts = [compile_expr(a, index) for a in expr.args]
    op = expr.op
    if op == "+":
        return lambda xs, d=None: sum(p(xs, d) for p in parts)
    if op == "*" and len(parts) == 2:
        p, q = parts
        return lambda xs, d=None: p(xs, d) * q(xs, d)
    return lambda xs, d=None: apply_float(op, [p(xs, d) for p in parts])


def fluents_of(expr: Expr) -> set[Fluent]:
    out: set[Fluent] = set()
    stack = [expr]
    while stack:
        e = stack.pop()
        if isinstance(e, Fluent):
            out.add(e)
        elif isinstance(e, Op):
            stack.extend(e.args)
    return out


def numbers_of(expr: Expr) -> Iterator[Fraction]:
    """The constants of ``expr``."""
    if isinstance(expr, Num):
        yield expr.value
    elif isinstance(expr, Op):
        for a in expr.args:
            yield from numbers_of(a)


def uses_duration(expr: Expr) -> bool:
    if isinstance(expr, DurationVar):
        return True
    return isinstance(expr, Op) and any(uses_duration(a) for a in expr.args)


def functions_of(expr: Expr) -> set[str]:
    """Operators beyond + - * used in ``expr`` (``/``, ``^``, ``sin``, ...)."""
    out: set[str] = set()
    if isinstance(expr, Op):
        if expr.op not in ("+", "-", "*", "neg"):
            out.add(expr.op)
        for a in expr.args:
            out |= functions_of(a)
    return out


def substitute(expr: Expr, fluent_map: Callable[[Fluent], Expr]) -> Expr:
    """Replace every fluent by ``fluent_map(fluent)`` (grounding, folding statics)."""
    if isinstance(expr, Fluent):
        return fluent_map(expr)
    if isinstance(expr, Op):
        return Op(expr.op, tuple(substitute(a, fluent_map) for a in expr.args))
    return expr


def simplify(expr: Expr) -> Expr:
    """Fold constants and drop neutral terms; keeps the value exactly the same."""
    if not isinstance(expr, Op):
        return expr
    args = [simplify(a) for a in expr.args]
    op = expr.op
    if all(isinstance(a, Num) for a in args):
        value = _apply_exact(op, [a.value for a in args])
        if value is not None:
            return Num(value)
        return Op(op, tuple(args))
    if op == "+":
        flat: list[Expr] = []
        const = Fraction(0)
        for a in args:
            for b in (a.args if isinstance(a, Op) and a.op == "+" else (a,)):
                if isinstance(b, Num):
                    const += b.value
                else:
                    flat.append(b)
        if const != 0:
            flat.append(Num(const))
        if not flat:
            return ZERO
        return flat[0] if len(flat) == 1 else Op("+", tuple(flat))
    if op == "-":
        if len(args) == 1:
            return simplify(Op("neg", tuple(args)))
        rest = [a for a in args[1:] if not (isinstance(a, Num) and a.value == 0)]
        if not rest:
            return args[0]
        if isinstance(args[0], Num) and args[0].value == 0 and len(rest) == 1:
            return simplify(Op("neg", (rest[0],)))
        return Op("-", (args[0],) + tuple(rest))
    if op == "neg":
        (a,) = args
        if isinstance(a, Op) and a.op == "neg":
            return a.args[0]
        return Op("neg", (a,))
    if op == "*":
        flat = []
        const = Fraction(1)
        for a in args:
            for b in (a.args if isinstance(a, Op) and a.op == "*" else (a,)):
                if isinstance(b, Num):
                    const *= b.value
                else:
                    flat.append(b)
        if const == 0:
            return ZERO
        if not flat:
            return Num(const)
        if const != 1:
            flat.insert(0, Num(const))
        return flat[0] if len(flat) == 1 else Op("*", tuple(flat))
    if op == "/":
        a, b = args
        if isinstance(b, Num) and b.value == 1:
            return a
        if isinstance(a, Num) and a.value == 0 and isinstance(b, Num) and b.value != 0:
            return ZERO
        return Op("/", (a, b))
    if op == "^":
        a, b = args
        if isinstance(b, Num) and b.value == 1:
            return a
        if isinstance(b, Num) and b.value == 0:
            return ONE
        return Op("^", (a, b))
    return Op(op, tuple(args))


# --------------------------------------------------------------------------
# polynomial analysis

def degree(expr: Expr, variables: Callable[[Fluent], bool] | None = None) -> int | None:
    """Polynomial degree in the fluents accepted by ``variables`` (all fluents by
    default; others count as constants), or None when not a polynomial."""
    if isinstance(expr, (Num, DurationVar)):
        return 0
    if isinstance(expr, Fluent):
        return 1 if variables is None or variables(expr) else 0
    ds = [degree(a, variables) for a in expr.args]
    if any(d is None for d in ds):
        return None
    op = expr.op
    if op in ("+", "-", "neg"):
        return max(ds)
    if op == "*":
        return sum(ds)
    if op == "/":
        return ds[0] if ds[1] == 0 else None
    if op == "^":
        b = expr.args[1]
        if ds[0] == 0:
            return 0 if ds[1] == 0 else None
        if isinstance(b, Num) and b.value.denominator == 1 and b.value >= 0:
            return ds[0] * int(b.value)
        return None
    return 0 if max(ds) == 0 else None


def linearity(expr: Expr, variables: Callable[[Fluent], bool] | None = None) -> str:
    """'constant', 'linear' or 'nonlinear' in the fluents accepted by ``variables``."""
    d = degree(expr, variables)
    if d == 0:
        return "constant"
    if d == 1:
        return "linear"
    return "nonlinear"


def linear_form(expr: Expr) -> tuple[dict[Fluent, Fraction], Fraction] | None:
    """``expr`` as (coefficients, constant) when it is linear with rational
    coefficients, else None. ``?duration`` is not allowed here."""
    if isinstance(expr, Num):
        return {}, expr.value
    if isinstance(expr, Fluent):
        return {expr: Fraction(1)}, Fraction(0)
    if isinstance(expr, DurationVar):
        return None
    parts = [linear_form(a) for a in expr.args]
    if any(p is None for p in parts):
        return None
    op = expr.op
    if op in ("+", "-", "neg"):
        coeffs: dict[Fluent, Fraction] = {}
        const = Fraction(0)
        for i, (c, k) in enumerate(parts):
            sign = -1 if (op == "neg" or (op == "-" and i > 0)) else 1
            for f, v in c.items():
                coeffs[f] = coeffs.get(f, Fraction(0)) + sign * v
            const += sign * k
        return {f: v for f, v in coeffs.items() if v != 0}, const
    if op == "*":
        coeffs, const = {}, Fraction(1)
        for c, k in parts:
            if c and coeffs:
                return None
            if c:
                coeffs = {f: v * const for f, v in c.items()}
                const = const * k
            else:
                coeffs = {f: v * k for f, v in coeffs.items()}
                const = const * k
        return {f: v for f, v in coeffs.items() if v != 0}, const
    if op == "/":
        (c, k), (c2, k2) = parts
        if c2 or k2 == 0:
            return None
        return {f: v / k2 for f, v in c.items()}, k / k2
    if op == "^":
        (c, k), (c2, k2) = parts
        if c2:
            return None
        if not c:
            value = _apply_exact("^", [k, k2])
            return None if value is None else ({}, value)
        if k2 == 1:
            return c, k
        return None
    if not any(c for c, _ in parts):
        value = _apply_exact(op, [k for _, k in parts])
        return None if value is None else ({}, value)
    return None


# --------------------------------------------------------------------------
# conditions

@record(frozen=True, slots=True)
class Atom:
    """A Boolean fluent ``(predicate arg ...)``, or a static fact."""
    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name,) + self.args) + ")"


@record(frozen=True, slots=True)
class Not:
    arg: "Condition"

    def __str__(self) -> str:
        return f"(not {self.arg})"


@record(frozen=True, slots=True)
class And:
    args: tuple["Condition", ...]

    def __str__(self) -> str:
        return "(and " + " ".join(map(str, self.args)) + ")" if self.args else "(and)"


@record(frozen=True, slots=True)
class Or:
    args: tuple["Condition", ...]

    def __str__(self) -> str:
        return "(or " + " ".join(map(str, self.args)) + ")" if self.args else "(or)"


COMPARISONS = ("<", "<=", "=", ">=", ">")
NEGATED = {"<": ">=", "<=": ">", "=": "!=", ">=": "<", ">": "<=", "!=": "="}


@record(frozen=True, slots=True)
class Compare:
    """A numeric comparison ``(op left right)``."""
    op: str
    left: Expr
    right: Expr

    def __str__(self) -> str:
        return f"({self.op} {self.left} {self.right})"

    def difference(self) -> Expr:
        """``left - right``: the condition is ``difference() op 0``."""
        return simplify(Op("-", (self.left, self.right)))


@record(frozen=True, slots=True)
class Equal:
    """Object equality ``(= ?x ?y)``; disappears when grounded."""
    left: str
    right: str

    def __str__(self) -> str:
        return f"(= {self.left} {self.right})"


@record(frozen=True, slots=True)
class Quantified:
    """``exists`` / ``forall`` over typed variables; expanded when grounded."""
    kind: str
    params: tuple[tuple[str, str], ...]
    body: "Condition"

    def __str__(self) -> str:
        ps = " ".join(f"{v} - {t}" for v, t in self.params)
        return f"({self.kind} ({ps}) {self.body})"


Condition = Union[Atom, Not, And, Or, Compare, Equal, Quantified]

TRUE = And(())
FALSE = Or(())


def conjuncts(cond: Condition) -> Iterator[Condition]:
    if isinstance(cond, And):
        for a in cond.args:
            yield from conjuncts(a)
    else:
        yield cond


def make_and(parts: Iterable[Condition]) -> Condition:
    flat: list[Condition] = []
    for p in parts:
        if p == FALSE:
            return FALSE
        for q in conjuncts(p):
            if q not in flat:
                flat.append(q)
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def make_or(parts: Iterable[Condition]) -> Condition:
    flat: list[Condition] = []
    for p in parts:
        if p == TRUE:
            return TRUE
        for q in (p.args if isinstance(p, Or) else (p,)):
            if q not in flat:
                flat.append(q)
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def compare_values(op: str, left: float, right: float, slack: float = 0.0) -> bool:
    """Comparison with an absolute slack, as VAL does (it uses 1e-4)."""
    if op == "<":
        return left < right + slack
    if op == "<=":
        return left <= right + slack
    if op == ">":
        return left > right - slack
    if op == ">=":
        return left >= right - slack
    if op == "=":
        return abs(left - right) <= slack
    if op == "!=":
        return abs(left - right) > slack
    raise ValueError(op)


def atoms_of(cond: Condition) -> Iterator[tuple[Atom, bool]]:
    """Boolean literals of a condition with their polarity (True = positive)."""
    def walk(c: Condition, positive: bool):
        if isinstance(c, Atom):
            yield c, positive
        elif isinstance(c, Not):
            yield from walk(c.arg, not positive)
        elif isinstance(c, (And, Or)):
            for a in c.args:
                yield from walk(a, positive)
        elif isinstance(c, Quantified):
            yield from walk(c.body, positive)
    yield from walk(cond, True)


def comparisons_of(cond: Condition) -> Iterator[Compare]:
    if isinstance(cond, Compare):
        yield cond
    elif isinstance(cond, Not):
        yield from comparisons_of(cond.arg)
    elif isinstance(cond, (And, Or)):
        for a in cond.args:
            yield from comparisons_of(a)
    elif isinstance(cond, Quantified):
        yield from comparisons_of(cond.body)


def push_negation(cond: Condition, negate: bool = False) -> Condition:
    """Negation normal form: ``not`` only on atoms; negated comparisons flipped."""
    if isinstance(cond, Not):
        return push_negation(cond.arg, not negate)
    if isinstance(cond, And):
        parts = [push_negation(a, negate) for a in cond.args]
        return make_or(parts) if negate else make_and(parts)
    if isinstance(cond, Or):
        parts = [push_negation(a, negate) for a in cond.args]
        return make_and(parts) if negate else make_or(parts)
    if isinstance(cond, Compare) and negate:
        return Compare(NEGATED[cond.op], cond.left, cond.right)
    if isinstance(cond, Quantified):
        kind = {"exists": "forall", "forall": "exists"}[cond.kind] if negate else cond.kind
        return Quantified(kind, cond.params, push_negation(cond.body, negate))
    return Not(cond) if negate else cond
