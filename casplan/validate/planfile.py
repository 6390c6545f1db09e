"""Reading plans in the standard timed format::

    ; a comment
    0.000: (generate gen) [1000.000]
    990:   (refuel gen tank1) [10]
    1000:  @PlanEND

The last line ``T: @PlanEND`` says that the plan ends at ``T`` by waiting
after its last happening; only ``--semantics exact`` allows it.
Times and durations are kept as the exact rationals of their decimal text.
Unlike VAL, which silently drops a line it cannot read together with every line
after it, any line that is not a plan step is an error here: a truncated plan
would be validated as if it were the plan the user meant.
"""
from __future__ import annotations

import math
import os
import re
from fractions import Fraction

from ..errors import CasplanError, warn
from ..pddl.reader import read_source
from ..plan import Plan, PlanStep
from ..semantics import VAL, Semantics
from ..task.model import DurativeAction, Task

_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_STEP = re.compile(
    rf"\s*(?P<time>{_NUMBER})\s*:\s*\(\s*(?P<body>[^()\[\];]*?)\s*\)"
    rf"\s*(?:\[\s*(?P<duration>{_NUMBER})\s*\])?\s*$")
_END = re.compile(rf"\s*(?P<time>{_NUMBER})\s*:\s*(?P<mark>@PlanEND)\s*$", re.IGNORECASE)


def read_plan(source: str | os.PathLike, task: Task, name: str | None = None,
              semantics: Semantics = VAL) -> Plan:
    """The plan in ``source`` (a path, or the plan text itself when it is a str
    holding a newline or a parenthesis, or is blank). Every step must name an
    action of ``task`` with the right arguments, and an end line ``T: @PlanEND``
    comes last and only where ``semantics`` lets a plan end by waiting;
    CasplanError otherwise, with the location ``plan:line:col``."""
    if isinstance(source, os.PathLike) or not _looks_like_text(source):
        path = os.fspath(source)
        text = read_source(path, "the plan")
        if not text.strip():        # a planner that crashed leaves such a file
            warn("empty plan file: it is validated as the plan of no steps", path)
        name = name or path
    else:
        text = source
        name = name or "plan"
    steps = []
    end = None
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.split(";", 1)[0]
        if not content.strip():
            continue
        if end is not None:
            raise CasplanError("nothing may follow the end of the plan (@PlanEND)",
                               f"{name}:{number}:{len(content) - len(content.lstrip()) + 1}")
        marked = _END.fullmatch(content)
        if marked is None:
            steps.append(_read_step(content, number, name, task))
            continue
        if not semantics.end_by_waiting:
            raise CasplanError(f"the plan states its end (@PlanEND), which --semantics "
                               f"{semantics.name} does not allow: a plan ends at its last "
                               "happening (use --semantics exact for plans that end by waiting)",
                               f"{name}:{number}:{marked.start('mark') + 1}")
        end = Fraction(marked["time"])
        if math.isinf(float(end)):
            raise CasplanError(f"the time {marked['time']} is too large",
                               f"{name}:{number}:{marked.start('time') + 1}")
    return Plan(tuple(steps), end)


def _looks_like_text(source: str) -> bool:
    return not source.strip() or "\n" in source or "(" in source


def _read_step(line: str, number: int, name: str, task: Task) -> PlanStep:
    def error(message: str, column: int) -> CasplanError:
        return CasplanError(message, f"{name}:{number}:{column + 1}")

    match = _STEP.fullmatch(line)
    if match is None:
        raise error(*_diagnose(line))
    for group in ("time", "duration"):      # the simulation computes in floats too
        if match[group] and math.isinf(float(match[group])):
            raise error(f"the {group} {match[group]} is too large", match.start(group))
    time = Fraction(match["time"])
    if time < 0:
        raise error(f"negative time {match['time']}", match.start("time"))
    words = match["body"].lower().split()
    if not words:
        raise error("a plan step needs an action name", match.start("body"))
    action_name = " ".join(words)
    try:
        op = task.operator(action_name)
    except CasplanError as problem:
        raise error(problem.message, match.start("body")) from None
    if op is None:
        raise error(f"unknown action '{words[0]}'", match.start("body"))
    duration = None if match["duration"] is None else Fraction(match["duration"])
    if isinstance(op, DurativeAction):
        if duration is None:
            raise error(f"durative action '{words[0]}' needs a duration [d]", len(line.rstrip()))
        if duration < 0:
            raise error(f"negative duration {match['duration']}", match.start("duration"))
    elif duration is not None:
        if duration != 0:
            raise error(f"'{words[0]}' is instantaneous: it takes no duration",
                        match.start("duration"))
        duration = None
    return PlanStep(time, action_name, duration, number)


def _diagnose(line: str) -> tuple[str, int]:
    """Why a line is not a plan step, in the terms of the format, and where."""
    indent = len(line) - len(line.lstrip())
    head = re.compile(rf"({_NUMBER})?\s*(:)?\s*(\()?").match(line, indent)
    if not head.group(1):
        if line.lstrip().lower().startswith("(define"):
            return "this is a PDDL file, not a plan (the plan file comes after the problem)", indent
        return f"expected 'TIME: (action args) [duration]', got '{line.strip()}'", indent
    if not head.group(2):
        return f"expected ':' after the time {head.group(1)}", head.end(1)
    if not head.group(3):
        return "expected '(' before the action name", head.end(2)
    if line.count("(") != line.count(")"):
        return "unbalanced parentheses in the plan step", head.start(3)
    close = line.index(")", head.end(3))
    if "(" in line[head.end(3):close]:
        return "expected '(action args)', found a '(' inside it", line.index("(", head.end(3))
    rest = re.compile(rf"\s*(\[\s*{_NUMBER}\s*\])?\s*").match(line, close + 1)
    if line[rest.end():].startswith("[") and not rest.group(1):
        return "expected the duration as '[NUMBER]'", rest.end()
    return f"unexpected '{line[rest.end():].strip()}' after the plan step", rest.end()
