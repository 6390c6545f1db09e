"""Print the CASP encoding of a PDDL+ domain and problem for a number of steps:
in the syntax of clingo-lpx (runnable as it is: `python -m clingolpx FILE`) or
in the EZCSP syntax of the paper (cspdomain, cspvar, required). It is the
program the planner grounds: base.lp without the statements that cannot apply
to the task (casplan/encode/specialise.py), or with ``--full`` all of base.lp."""
from __future__ import annotations

from . import positive_int, positive_number

HELP = "print the CASP program for DOMAIN and PROBLEM"


def configure(parser) -> None:
    parser.add_argument("domain", help="PDDL+ domain file")
    parser.add_argument("problem", help="PDDL+ problem file")
    parser.add_argument("--steps", type=positive_int, required=True, metavar="K", help="number of steps")
    parser.add_argument("--format", choices=("lpx", "ezcsp"), default="lpx",
                        help="lpx: clingo + clingo-lpx (default); ezcsp: the paper's syntax")
    parser.add_argument("--encoding", choices=("basic", "heur", "estim"), default=None,
                        help="encoding variant")
    parser.add_argument("--tolerance", type=positive_number, default=0.01, metavar="T",
                        help="least separation of interfering happenings (default 0.01)")
    parser.add_argument("--semantics", choices=("val", "exact"), default="val",
                        help="the reading the program plans for, as plan --semantics: val "
                             "(VAL's, with its 1e-4 slack on comparisons; default) or exact "
                             "(exact comparisons, the plan may end by waiting)")
    parser.add_argument("--full", action="store_true",
                        help="all of base.lp, not only the statements the planner grounds for this task")


def run(args) -> int:
    from fractions import Fraction

    from ..encode.facts import base_program, encode, options_for
    from ..planner import DEFAULT_VARIANT
    from ..semantics import semantics
    from ..task import load_task
    task = load_task(args.domain, args.problem)
    encoding = encode(task, options_for(semantics(args.semantics),
                                        variant=args.encoding or DEFAULT_VARIANT,
                                        separation=Fraction(str(args.tolerance))))
    if args.full:        # what the left-out statements add can never hold for this task
        encoding.base, encoding.left_out = base_program(), 0
    if args.format == "ezcsp":
        from ..encode.ezcsp import ezcsp
        print(ezcsp(encoding, args.steps), end="")
    else:
        from ..encode.program import single_shot
        print(single_shot(encoding, args.steps), end="")
    return 0
