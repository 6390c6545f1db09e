"""The expression language shared by the parser, grounder, encoder and validator.

One set of immutable node classes serves both the lifted domain (arguments may
be variables such as ``?g``) and the ground task (all arguments are objects),
so that grounding is a substitution and nothing downstream needs a second tree.
Constants are exact rationals: the encoder hands them to an exact simplex, and
the validator converts them to floats once.

This package is the bottom layer: it imports nothing of casplan but
``casplan.record``. ``numeric`` holds numbers and numeric expressions,
``conditions`` the logical ones.
"""
from .conditions import (COMPARISONS, FALSE, NEGATED, TRUE, And, Atom, Compare, Condition,
                         DurationConstraint, Equal, Not, Or, Quantified, atoms_of, compare_values,
                         comparisons_of, conjuncts, make_and, make_or, push_negation)
from .numeric import (ARITHMETIC, FUNCTIONS, INTERNAL, LARGEST, MAX_EXACT_BITS, MAX_EXPONENT,
                      MAX_NUMBER_TEXT, ONE, SMALLEST, ZERO, DurationVar, Expr, Fluent, Num, Op,
                      apply_exact, apply_float, as_float, compile_expr, decimal, degree, evaluate,
                      fluents_of, format_number, functions_of, in_range, linear_form, linearity,
                      num, numbers_of, out_of_range, rough, simplify, substitute, uses_duration)
