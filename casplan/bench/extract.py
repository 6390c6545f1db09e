"""Plans out of planners' outputs, in the standard format casplan's validator reads.

One reader serves every planner, because their step lines differ only in
decoration:

- casplan and VAL-style plans: ``0.000: (generate gen) [1000.000]``;
- SMTPlan+: carriage returns everywhere, ``0.0:<TAB>(generate gen) [1000.0]``,
  ``[0.0]`` on instantaneous steps, ``12.49?`` for inexact numbers;
- ENHSP: a ``Found Plan:`` block whose lines include ``-----waiting----``
  and the processes and events that fired (only the domain tells those from
  actions), a ``@PlanEND`` line in saved plans;
- Nyx: ``TIME:<TAB>action(args)<TAB>[0.0]``, without parentheses.

Times and durations are copied as printed (less the ``?``), never re-rounded, so
that the validator sees the planner's exact numbers.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from fractions import Fraction

from ..plan import Plan, PlanStep

NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
STEP = re.compile(rf"^\s*(?P<time>{NUMBER})\??\s*:\s*(?P<body>.*?)"
                  rf"\s*(?:\[\s*(?P<duration>{NUMBER})\??\s*\])?\s*$")
NYX_CALL = re.compile(r"^(?P<name>[^\s()]+)\((?P<args>[^()]*)\)$")
NO_PLAN = ("no plan found", "problem unsolvable")   # SMTPlan+ and Nyx, ENHSP
ENHSP_PLAN = "Found Plan:"


@dataclass(frozen=True)
class Vocabulary:
    """What the domain says about names in a plan: which schemas are durative (their
    ``[d]`` is a duration) and which are processes or events (never plan steps)."""
    durative: frozenset[str]
    happenings: frozenset[str]

    @classmethod
    def of_domain(cls, path) -> "Vocabulary":
        from ..pddl.parser import parse_domain
        domain = parse_domain(str(path))
        return cls(durative=frozenset(d.name.lower() for d in domain.durative_actions),
                   happenings=frozenset(o.name.lower() for o in (*domain.processes, *domain.events)))


@dataclass(frozen=True)
class Step:
    time: str
    name: str                  # 'refuel gen tank1'
    duration: str | None

    def line(self) -> str:
        return f"{self.time}: ({self.name})" + (f" [{self.duration}]" if self.duration is not None else "")


@dataclass(frozen=True)
class Extracted:
    steps: tuple[Step, ...] | None     # None: the output holds no plan
    said_no_plan: bool                 # the planner said it found none
    horizon: int | None = None         # from casplan's --json output, when given
    message: str = ""                  # ... and its word on the outcome
    first_metric: float | None = None  # ... with --optimise: its first plan's metric
    optimality: str = ""               # ... and what it proved about its last plan

    def text(self) -> str:
        return "".join(step.line() + "\n" for step in self.steps or ())

    def plan(self) -> Plan:
        """As casplan's plan type, for its length and makespan."""
        return Plan(tuple(PlanStep(Fraction(s.time), s.name, s.duration and Fraction(s.duration))
                          for s in self.steps or ()))


def extract(output: str, vocabulary: Vocabulary) -> Extracted:
    """The plan in a planner's standard output: casplan's ``--json`` object (the plan's
    text under ``text`` or ``plan``, the horizon under ``horizon``, or ``stats.horizon``
    or ``steps`` from casplans before format version 1), or text."""
    data = _json_object(output)
    if data is None:
        return _text_plan(output, vocabulary)
    text = next((data[key] for key in ("text", "plan") if isinstance(data.get(key), str)), None)
    horizon = data.get("horizon", (data.get("stats") or {}).get("horizon", data.get("steps")))
    steps = None if text is None else _text_plan(text, vocabulary).steps or ()
    improvements = data.get("improvements") or [{}]
    first = improvements[0].get("metric") if isinstance(improvements[0], dict) else None
    return Extracted(steps, False, horizon if isinstance(horizon, int) else None,
                     str(data.get("message") or ""),
                     first if isinstance(first, (int, float)) else None,
                     str(data.get("optimality") or ""))


def _json_object(output: str) -> dict | None:
    if not output.lstrip().startswith("{"):
        return None
    try:
        data = json.loads(output)
    except ValueError:
        return None
    return data if isinstance(data, dict) and "plan" in data else None


def _text_plan(output: str, vocabulary: Vocabulary) -> Extracted:
    lines = output.splitlines()                      # also splits on SMTPlan+'s bare '\r'
    block = _enhsp_block(lines)
    found = (_step(line, vocabulary) for line in (lines if block is None else block))
    steps = tuple(step for step in found if step is not None)
    said_no_plan = any(phrase in output.lower() for phrase in NO_PLAN)
    return Extracted(steps if steps or block is not None else None, said_no_plan and not steps)


def _enhsp_block(lines: list[str]) -> list[str] | None:
    """The lines from ENHSP's ``Found Plan:`` to the blank line (or ``Plan-Length``) after
    it; None without that header."""
    start = next((i for i, line in enumerate(lines) if line.strip() == ENHSP_PLAN), None)
    if start is None:
        return None
    block = []
    for line in lines[start + 1:]:
        if not line.strip() or line.startswith("Plan-Length"):
            break
        block.append(line)
    return block


def _step(line: str, vocabulary: Vocabulary) -> Step | None:
    match = STEP.match(line)
    if match is None:
        return None
    body = match["body"].strip()
    if body.startswith("(") and body.endswith(")"):
        words = body[1:-1].split()
    elif (call := NYX_CALL.match(body)) is not None:
        words = [call["name"], *call["args"].replace(",", " ").split()]
    else:
        words = body.split()
    if not words or words[0].startswith(("-", "@")):  # ENHSP '-----waiting----', '@PlanEND'
        return None
    name = " ".join(words).lower()
    schema = words[0].lower()
    if schema in vocabulary.happenings:
        return None
    duration = match["duration"] if schema in vocabulary.durative else None
    return Step(match["time"], name, duration)
