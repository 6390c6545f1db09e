"""Numbers and numeric expressions: the node classes and what is computed on them.

Numbers are exact rationals, but the validator simulates and the plan is
printed in doubles: a number outside a double's normal range (or its text
1e-999999999, whose exact value has a billion digits) is refused where it is
written, and exact powers stop where their digits would explode. Grounding is
a substitution (``substitute``), constant folding keeps values exact
(``simplify``), and the encoder reads linear forms and degrees.
"""
from __future__ import annotations

import math
import sys
from fractions import Fraction
from typing import Callable, Iterator, Mapping, Union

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

ZERO = Num(Fraction(0))
ONE = Num(Fraction(1))


def num(value) -> Num:
    return Num(Fraction(value))


# --------------------------------------------------------------------------
# numbers

def _exprel(z: float) -> float:
    """(exp(z) - 1) / z, 1 at 0; beyond exp's range as exp(z/2)^2 / z, which
    stays finite while the value does."""
    if z > 700.0:
        half = math.exp(z / 2)
        return half / z * half
    return math.expm1(z) / z if z else 1.0


# 1/(k+2)! for k < 20: the series of exprel2 where |z| < 1 (its terms
# fall below 1e-17 of the sum by then)
_EXPREL2 = tuple(1 / math.factorial(k + 2) for k in range(20))


def _exprel2(z: float) -> float:
    """(exp(z) - 1 - z) / z^2, 1/2 at 0: the series sum z^k/(k+2)! where |z| < 1
    (the difference would cancel there), else the difference, which loses at
    most a few bits."""
    if abs(z) < 1.0:
        out = 0.0
        for c in reversed(_EXPREL2):
            out = out * z + c
        return out
    if z > 700.0:
        half = math.exp(z / 2) / z
        return half * half
    return (math.expm1(z) - z) / z / z


# Not in PDDL: closed-form integrals of sin, cos and exp, and the flows of a
# rate that is affine in its own fluent, use them (casplan.task.dynamics),
# stated so that a rate of 0 divides nothing.
INTERNAL: dict[str, Callable[[float], float]] = {
    "sinc": lambda z: math.sin(z) / z if z else 1.0,        # sin(z) / z
    "exprel": _exprel,                                      # (exp(z) - 1) / z
    "exprel2": _exprel2,                                    # (exp(z) - 1 - z) / z^2
}


def format_number(value: Fraction | float) -> str:
    if isinstance(value, Fraction) and value.denominator == 1:
        return str(value.numerator)
    return repr(float(value))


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
    magnitude = abs(value)
    bits = magnitude.numerator.bit_length() - magnitude.denominator.bit_length()
    exponent = math.floor(bits * math.log10(2))     # within one of the decimal exponent
    mantissa = float(magnitude / Fraction(10) ** exponent)
    while mantissa >= 10:
        mantissa, exponent = mantissa / 10, exponent + 1
    while mantissa < 1:
        mantissa, exponent = mantissa * 10, exponent - 1
    shown = round(mantissa, 1)
    if shown == 10:
        shown, exponent = 1, exponent + 1
    return f"{'-' if value < 0 else ''}about {shown:g}e{exponent}"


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
        return math.pow(args[0], args[1])   # as C's pow: never complex (** is, for (-1) ** 0.5)
    if op in INTERNAL:
        return INTERNAL[op](args[0])
    return getattr(math, "fabs" if op == "abs" else op)(args[0])


def apply_exact(op: str, args: list[Fraction]) -> Fraction | None:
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


# --------------------------------------------------------------------------
# computing on expressions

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
    if all(isinstance(a, Num) for a in args):
        value = apply_exact(expr.op, [a.value for a in args])
        return Op(expr.op, tuple(args)) if value is None else Num(value)
    rule = _SIMPLIFY.get(expr.op)
    return rule(args) if rule else Op(expr.op, tuple(args))


def _operands(op: str, args: list[Expr]) -> tuple[list[Expr], list[Fraction]]:
    """The operands of ``args`` with nested ``op`` flattened, constants apart."""
    terms: list[Expr] = []
    constants: list[Fraction] = []
    for a in args:
        for b in (a.args if isinstance(a, Op) and a.op == op else (a,)):
            if isinstance(b, Num):
                constants.append(b.value)
            else:
                terms.append(b)
    return terms, constants


def _simplify_sum(args: list[Expr]) -> Expr:
    terms, constants = _operands("+", args)
    const = sum(constants, Fraction(0))
    if const != 0:
        terms.append(Num(const))
    if not terms:
        return ZERO
    return terms[0] if len(terms) == 1 else Op("+", tuple(terms))


def _simplify_difference(args: list[Expr]) -> Expr:
    if len(args) == 1:
        return simplify(Op("neg", tuple(args)))
    rest = [a for a in args[1:] if not (isinstance(a, Num) and a.value == 0)]
    if not rest:
        return args[0]
    if isinstance(args[0], Num) and args[0].value == 0 and len(rest) == 1:
        return simplify(Op("neg", (rest[0],)))
    return Op("-", (args[0],) + tuple(rest))


def _simplify_negation(args: list[Expr]) -> Expr:
    (a,) = args
    if isinstance(a, Op) and a.op == "neg":
        return a.args[0]
    return Op("neg", (a,))


def _simplify_product(args: list[Expr]) -> Expr:
    factors, constants = _operands("*", args)
    const = Fraction(1)
    for c in constants:
        const *= c
    if const == 0:
        return ZERO
    if not factors:
        return Num(const)
    if const != 1:
        factors.insert(0, Num(const))
    return factors[0] if len(factors) == 1 else Op("*", tuple(factors))


def _simplify_quotient(args: list[Expr]) -> Expr:
    a, b = args
    if isinstance(b, Num) and b.value == 1:
        return a
    if isinstance(a, Num) and a.value == 0 and isinstance(b, Num) and b.value != 0:
        return ZERO
    return Op("/", (a, b))


def _simplify_power(args: list[Expr]) -> Expr:
    a, b = args
    if isinstance(b, Num) and b.value == 1:
        return a
    if isinstance(b, Num) and b.value == 0:
        return ONE
    return Op("^", (a, b))


_SIMPLIFY: dict[str, Callable[[list[Expr]], Expr]] = {
    "+": _simplify_sum, "-": _simplify_difference, "neg": _simplify_negation,
    "*": _simplify_product, "/": _simplify_quotient, "^": _simplify_power,
}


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
            value = apply_exact("^", [k, k2])
            return None if value is None else ({}, value)
        if k2 == 1:
            return c, k
        return None
    if not any(c for c, _ in parts):
        value = apply_exact(op, [k for _, k in parts])
        return None if value is None else ({}, value)
    return None


