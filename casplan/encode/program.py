"""The whole program for a fixed number of steps, as one text (clingo-lpx syntax).

The planner grounds the parts of ``Encoding.base`` (base.lp without the
statements that cannot apply to the task) incrementally; for reading, and for
running ``clingo-lpx`` by hand, ``single_shot`` writes out those parts
instantiated for steps 0..K-1 (the part parameters ``s`` and ``t`` replaced by
numbers), with the goal check of step K-1 switched on, under base.lp's header
comment (its glossary of predicates).
"""
from __future__ import annotations

import re

from .facts import Encoding, base_program
from .specialise import parts


def _code(body: str) -> str:
    """``body`` without its comments and blank lines."""
    code = (line.split("%", 1)[0].rstrip() for line in body.splitlines())
    return "\n".join(line for line in code if line) + "\n"


def _instantiate(body: str, param: str, value: int) -> str:
    return re.sub(rf"\b{param}\b", str(value), _code(body))


def single_shot(encoding: Encoding, steps: int) -> str:
    """The program the planner grounds for ``encoding`` (``encoding.base`` and
    the task's facts) for exactly ``steps`` steps, the goal after the last."""
    header = base_program().split("#program base.", 1)[0].rstrip()
    left_out = (f"{encoding.left_out} statements of base.lp are left out: no fact of this task "
                "can make their bodies hold (casplan encode --full prints them)"
                if encoding.left_out else "base.lp in full")
    out = [header + f"\n%\n% Instantiated for {steps} steps: the goal is checked after step "
           f"{steps - 1}. {left_out}.\n"]
    for name, params, body in parts(encoding.base):
        if name == "base":
            out.append("#program base.\n" + _code(body))
            out.append("% ---------------------------------------------------------------- the task\n")
            out.append(encoding.facts)
        elif name == "state":
            out.extend(f"% state {s}\n" + _instantiate(body, "s", s) for s in range(steps + 1))
        elif name == "step" or name in encoding.step_parts:
            out.extend(f"% {name} {t}\n" + _instantiate(body, "t", t) for t in range(steps))
        elif name == "check":
            text = _instantiate(body, "t", steps - 1)
            out.append("% goal\n" + text.replace(f"#external query({steps - 1}).", f"query({steps - 1})."))
    return "".join(out)
