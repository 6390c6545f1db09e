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

import os

from ..errors import CasplanError, warn
from ..pddl.reader import MAX_NAME, read_source, shown_path
from ..pddl.syntax import NUMBER
from ..plan import Plan, PlanStep
from ..semantics import VAL, Semantics
from ..expr import decimal
from ..task.model import DurativeAction, Task
from .happenings import end_beyond_range



def read_plan(source: str | os.PathLike, task: Task, name: str | None = None,
              semantics: Semantics = VAL) -> Plan:
    """The plan in ``source``: the plan text itself when it is a str holding a
    newline or a parenthesis, or is blank; otherwise the path of a plan file
    (see ``read_plan_file``). Every step must name an action of ``task`` with
    the right arguments, and an end line ``T: @PlanEND`` comes last and only
    where ``semantics`` lets a plan end by waiting; CasplanError otherwise,
    with the location ``plan:line:col``."""
    if isinstance(source, os.PathLike) or not _looks_like_text(source):
        return read_plan_file(source, task, semantics)
    return _steps(source, name or "plan", task, semantics)


def read_plan_file(path: str | os.PathLike, task: Task, semantics: Semantics = VAL) -> Plan:
    """The plan in the file at ``path``, whatever the path looks like (the
    command line's ``plan(1).txt`` or ' ' are paths too)."""
    text = read_source(path, "the plan")
    if not text.strip():        # a planner that crashed leaves such a file
        warn("empty plan file: it is validated as the plan of no steps", shown_path(path))
    return _steps(text, shown_path(path), task, semantics)


def _steps(text: str, name: str, task: Task, semantics: Semantics) -> Plan:
    steps = []
    end = None
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.split(";", 1)[0]
        if not content.strip():
            continue
        if end is not None:
            raise CasplanError("nothing may follow the end of the plan (@PlanEND)",
                               f"{name}:{number}:{len(content) - len(content.lstrip()) + 1}")
        marked = _end_line(content)
        if marked is None:
            steps.append(_read_step(content, number, name, task))
        else:
            end = _end(marked, semantics, f"{name}:{number}")
    return Plan(tuple(steps), end)


def _end_line(content: str) -> tuple[str, int, int] | None:
    """The time of an end line ``T: @PlanEND`` (in any case) and the columns
    where the time and the mark start; None for any other line."""
    time, colon, mark = content.partition(":")
    if not colon or mark.strip().lower() != "@planend" or not NUMBER.fullmatch(time.strip()):
        return None
    return time.strip(), len(time) - len(time.lstrip()) + 1, len(time) + len(mark) - len(mark.lstrip()) + 2


def _end(marked: tuple[str, int, int], semantics: Semantics, where: str):
    """The time of an end line ``T: @PlanEND``, if ``semantics`` allows one."""
    time, time_column, mark_column = marked
    if not semantics.end_by_waiting:
        raise CasplanError(f"the plan states its end (@PlanEND), which --semantics "
                           f"{semantics.name} does not allow: a plan ends at its last "
                           "happening (use --semantics exact for plans that end by waiting)",
                           f"{where}:{mark_column}")
    try:
        return decimal(time)
    except ValueError as problem:
        raise CasplanError(f"the time {time[:30]} is {problem}",
                           f"{where}:{time_column}") from None


def _looks_like_text(source: str) -> bool:
    return not source.strip() or "\n" in source or "(" in source


class _Malformed(Exception):
    """Why a line is not a plan step, in the terms of the format, and at which column."""

    def __init__(self, message: str, column: int):
        super().__init__(message)
        self.message, self.column = message, column


def _read_step(line: str, number: int, name: str, task: Task) -> PlanStep:
    def error(message: str, column: int) -> CasplanError:
        return CasplanError(message, f"{name}:{number}:{column + 1}")

    try:
        (time_text, time_at), (body, body_at), duration_field = _fields(line)
    except _Malformed as bad:
        raise error(bad.message, bad.column) from None
    values = {}
    for group, (text, at) in (("time", (time_text, time_at)), ("duration", duration_field)):
        if text is not None:
            try:
                values[group] = decimal(text)
            except ValueError as problem:
                raise error(f"the {group} {text[:30]} is {problem}", at) from None
    time = values["time"]
    if time < 0:
        raise error(f"negative time {time_text}", time_at)
    words = body.lower().split()
    if not words:
        raise error("a plan step needs an action name", body_at)
    if any(len(w) > MAX_NAME for w in words):
        longest = max(map(len, words))
        raise error(f"a name of {longest} characters: casplan reads names of up to {MAX_NAME}",
                    body_at)
    action_name = " ".join(words)
    try:
        op = task.operator(action_name)
    except CasplanError as problem:
        raise error(problem.message, body_at) from None
    if op is None:
        raise error(f"unknown action '{words[0]}'", body_at)
    duration = values.get("duration")
    if isinstance(op, DurativeAction):
        if duration is None:
            raise error(f"durative action '{words[0]}' needs a duration [d]", len(line.rstrip()))
        if duration < 0:
            raise error(f"negative duration {duration_field[0]}", duration_field[1])
    elif duration is not None:
        if duration != 0:
            raise error(f"'{words[0]}' is instantaneous: it takes no duration", duration_field[1])
        duration = None
    step = PlanStep(time, action_name, duration, number)
    beyond = end_beyond_range(step)
    if beyond is not None:
        raise error(beyond, duration_field[1])
    return step


def _fields(line: str) -> tuple[tuple[str, int], tuple[str, int], tuple[str | None, int]]:
    """The texts and columns of the time, the body inside ``( )`` (any text
    without parentheses: an object may be named ``tank]1``) and the duration
    (None if there is none) of a plan step; _Malformed otherwise. Read by hand,
    left to right, in time linear in the line (a regular expression with two
    ways to match white space can backtrack for minutes on a long line)."""
    at = _skip(line, 0)
    time = NUMBER.match(line, at)
    if time is None:
        if line[at:at + 7].lower() == "(define":
            raise _Malformed("this is a PDDL file, not a plan (the plan file comes after the "
                             "problem)", at)
        raise _Malformed(f"expected 'TIME: (action args) [duration]', got "
                         f"'{_shown(line.strip())}'", at)
    at = _skip(line, time.end())
    if not line.startswith(":", at):
        raise _Malformed(f"expected ':' after the time {time.group()[:30]}", time.end())
    opening = _skip(line, at + 1)
    if not line.startswith("(", opening):
        raise _Malformed("expected '(' before the action name", at + 1)
    if line.count("(") != line.count(")"):
        raise _Malformed("unbalanced parentheses in the plan step", opening)
    close = line.index(")", opening)
    inner = line.find("(", opening + 1, close)
    if inner >= 0:
        raise _Malformed("expected '(action args)', found a '(' inside it", inner)
    body_at = _skip(line, opening + 1)
    duration: tuple[str | None, int] = (None, close + 1)
    at = _skip(line, close + 1)
    if line.startswith("[", at):
        number = NUMBER.match(line, _skip(line, at + 1))
        end = _skip(line, number.end()) if number else at
        if number is None or not line.startswith("]", end):
            raise _Malformed("expected the duration as '[NUMBER]'", at)
        duration = (number.group(), number.start())
        at = _skip(line, end + 1)
    if at < len(line):
        raise _Malformed(f"unexpected '{_shown(line[at:].strip())}' after the plan step", at)
    return (time.group(), time.start()), (line[body_at:close].rstrip(), body_at), duration


def _skip(line: str, at: int) -> int:
    """The index of the first character at or after ``at`` that is not white space."""
    while at < len(line) and line[at].isspace():
        at += 1
    return at


def _shown(text: str) -> str:
    """``text`` for a message, cut short."""
    return text if len(text) <= 60 else text[:57] + "..."
