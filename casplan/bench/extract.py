"""Plans out of planners' outputs, in the standard format casplan's validator reads.

One reader serves every planner, because their step lines differ only in
decoration:

- casplan and VAL-style plans: ``0.000: (generate gen) [1000.000]``;
- SMTPlan+: carriage returns everywhere, ``0.0:<TAB>(generate gen) [1000.0]``,
  ``[0.0]`` on instantaneous steps, ``12.49?`` for inexact numbers;
- ENHSP: a ``Found Plan:`` block whose lines include ``-----waiting---- [T]``
  (a wait until ``T``: when the last wait ends after the last step, the plan
  ends by waiting, at ``T: @PlanEND``) and the processes and events that fired
  (only the domain tells those from actions), a ``@PlanEND`` line in saved
  plans;
- Nyx: ``TIME:<TAB>action(args)<TAB>[0.0]``, without parentheses.

Times and durations are copied as printed (less the ``?``), never re-rounded, so
that the validator sees the planner's exact numbers.
"""
from __future__ import annotations

import json
import re
from fractions import Fraction

from ..plan import Plan, PlanStep
from ..record import record

NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
STEP = re.compile(rf"^\s*(?P<time>{NUMBER})\??\s*:\s*(?P<body>.*?)"
                  rf"\s*(?:\[\s*(?P<duration>{NUMBER})\??\s*\])?\s*$")
NYX_CALL = re.compile(r"^(?P<name>[^\s()]+)\((?P<args>[^()]*)\)$")
NO_PLAN = ("no plan found", "problem unsolvable")   # SMTPlan+ and Nyx, ENHSP
END = re.compile(rf"^\s*(?P<time>{NUMBER})\s*:\s*@PlanEND\s*$", re.I)
WAIT = re.compile(rf"^\s*{NUMBER}\s*:\s*-+waiting-+\s*\[\s*(?P<until>{NUMBER})\s*\]\s*$")
ENHSP_PLAN = "Found Plan:"


@record(frozen=True)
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


@record(frozen=True)
class Step:
    time: str
    name: str                  # 'refuel gen tank1'
    duration: str | None

    def line(self) -> str:
        return f"{self.time}: ({self.name})" + (f" [{self.duration}]" if self.duration is not None else "")


@record(frozen=True)
class Extracted:
    steps: tuple[Step, ...] | None     # None: the output holds no plan
    said_no_plan: bool                 # the planner said it found none
    horizon: int | None = None         # from casplan's --json output, when given
    message: str = ""                  # ... and its word on the outcome
    first_metric: float | None = None  # ... with --optimise: its first plan's metric
    optimality: str = ""               # ... and what it proved about its last plan
    has_metric: bool = True            # ... False: the problem has no metric (in its JSON)
    end: str | None = None             # the plan ends by waiting until then

    def text(self) -> str:
        end = "" if self.end is None else f"{self.end}: @PlanEND\n"
        return "".join(step.line() + "\n" for step in self.steps or ()) + end

    def plan(self) -> Plan:
        """As casplan's plan type, for its length and makespan."""
        return Plan(tuple(PlanStep(Fraction(s.time), s.name, s.duration and Fraction(s.duration))
                          for s in self.steps or ()),
                    None if self.end is None else Fraction(self.end))


def extract(output: str, vocabulary: Vocabulary, ends: bool = False) -> Extracted:
    """The plan in a planner's standard output: casplan's ``--json`` object (the plan's
    text under ``text`` or ``plan``, the horizon under ``horizon``, or ``stats.horizon``
    or ``steps`` from casplans before format version 1), or text. With ``ends``
    (where plans may end by waiting, casplan/semantics.py), a plan keeps its end."""
    data = _json_object(output)
    if data is None:
        return _text_plan(output, vocabulary, ends)
    text = next((data[key] for key in ("text", "plan") if isinstance(data.get(key), str)), None)
    horizon = data.get("horizon", (data.get("stats") or {}).get("horizon", data.get("steps")))
    inner = None if text is None else _text_plan(text, vocabulary, ends, enhsp=False)
    first = _first_metric(data.get("improvements"))
    return Extracted(None if inner is None else inner.steps or (), False,
                     horizon if isinstance(horizon, int) else None,
                     str(data.get("message") or ""),
                     first_metric=first, optimality=str(data.get("optimality") or ""),
                     has_metric=data.get("metric") is not None,
                     end=None if inner is None else inner.end)


def _first_metric(improvements) -> float | None:
    """The metric of the first plan in casplan's ``--optimise`` output, if any."""
    if not isinstance(improvements, list) or not improvements or not isinstance(improvements[0], dict):
        return None
    first = improvements[0].get("metric")
    return first if isinstance(first, (int, float)) else None


def _json_object(output: str) -> dict | None:
    if not output.lstrip().startswith("{"):
        return None
    try:
        data = json.loads(output)
    except ValueError:
        return None
    return data if isinstance(data, dict) and "plan" in data else None


def _text_plan(output: str, vocabulary: Vocabulary, ends: bool = False,
               enhsp: bool = True) -> Extracted:
    lines = output.splitlines()                      # also splits on SMTPlan+'s bare '\r'
    block = _enhsp_block(lines) if enhsp else None
    found = (_step(line, vocabulary) for line in (lines if block is None else block))
    steps = tuple(step for step in found if step is not None)
    said_no_plan = any(phrase in output.lower() for phrase in NO_PLAN)
    return Extracted(steps if steps or block is not None else None, said_no_plan and not steps,
                     end=_end(lines if block is None else block, steps) if ends else None)


def _end(lines: list[str], steps: tuple[Step, ...]) -> str | None:
    """Where a plan ends by waiting: its ``T: @PlanEND``, or the end of ENHSP's
    last wait, when that is after its last step."""
    ends = [m["until"] for m in map(WAIT.match, lines) if m] + \
        [m["time"] for m in map(END.match, lines) if m]
    if not ends:
        return None
    end = max(ends, key=Fraction)
    last = max((Fraction(s.time) + Fraction(s.duration or 0) for s in steps), default=Fraction(0))
    return end if Fraction(end) > last else None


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
