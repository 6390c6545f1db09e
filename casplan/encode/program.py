"""The whole program for a fixed number of steps, as one text (clingo-lpx syntax).

The planner grounds base.lp's parts incrementally; for reading, and for running
``clingo-lpx`` by hand, ``single_shot`` writes out base.lp's parts instantiated
for steps 0..K-1 (the part parameters ``s`` and ``t`` replaced by numbers), with
the goal check of step K-1 switched on.
"""
from __future__ import annotations

import re

from .facts import Encoding, base_program
from .specialise import parts

def _instantiate(body: str, param: str, value: int) -> str:
    code = "\n".join(line.split("%", 1)[0].rstrip() for line in body.splitlines())
    code = re.sub(rf"\b{param}\b", str(value), code)
    return "\n".join(line for line in code.splitlines() if line.strip()) + "\n"


def single_shot(encoding: Encoding, steps: int) -> str:
    """base.lp and the task's facts for exactly ``steps`` steps (goal after the last)."""
    base = base_program()
    header, first = base.split("#program base.", 1)
    out = [header.rstrip() + f"\n%\n% Instantiated for {steps} steps: the goal is checked after step {steps - 1}.\n",
           "#program base." + parts("#program base." + first)[0][2]]
    out.append("% ---------------------------------------------------------------- the task\n")
    out.append(encoding.facts)
    for name, params, body in parts(base):
        if name == "state":
            out.extend(f"% state {s}\n" + _instantiate(body, "s", s) for s in range(steps + 1))
        elif name == "step" or name in encoding.step_parts:
            out.extend(f"% {name} {t}\n" + _instantiate(body, "t", t) for t in range(steps))
        elif name == "check":
            text = _instantiate(body, "t", steps - 1)
            out.append("% goal\n" + text.replace(f"#external query({steps - 1}).", f"query({steps - 1})."))
    return "".join(out)
