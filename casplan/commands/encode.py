"""Print the CASP encoding of a PDDL+ domain and problem for a number of steps:
in the syntax of clingo-lpx (runnable as it is: `python -m clingolpx FILE`) or
in the EZCSP syntax of the paper (cspdomain, cspvar, required)."""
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


def run(args) -> int:
    from fractions import Fraction

    from ..encode.facts import Options, encode
    from ..planner import DEFAULT_VARIANT
    from ..task import load_task
    task = load_task(args.domain, args.problem)
    encoding = encode(task, Options(variant=args.encoding or DEFAULT_VARIANT,
                                    separation=Fraction(str(args.tolerance))))
    if args.format == "ezcsp":
        from ..encode.ezcsp import ezcsp
        print(ezcsp(encoding, args.steps), end="")
    else:
        from ..encode.program import single_shot
        print(single_shot(encoding, args.steps), end="")
    return 0
