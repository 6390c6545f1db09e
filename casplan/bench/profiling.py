"""Profiles of casplan runs, one process each, added up per benchmark folder
(bench/profile.py's table, bench/threads.py's comparison).

A run is ``casplan plan --json`` with the time limit given to casplan; its
JSON has the profile of the run (casplan/profile.py: wall seconds per part).
The wall time and peak memory are the OS's (casplan.bench.measure), so the
process's start-up, which casplan's own clock does not see, is a part here too.
"""
from __future__ import annotations

import json
import re
import shlex
from datetime import datetime, timezone
from pathlib import Path

from ..profile import PARTS
from ..record import record
from .measure import measure
from .session import DEFAULT_CASPLAN, own_environment

COLUMNS = ("start", *PARTS, "cut")
# a progress line of casplan plan on stderr, and the statistics line after it (--stats)
_PROGRESS = re.compile(r"^casplan: (\d+) steps: ground ([\d.]+) s, solve ([\d.]+) s: (.*)$", re.M)
_STATISTICS = re.compile(r"^casplan:   (atoms .*)$", re.M)
HEADER = ("| folder | problems | solved | wall s | " + " | ".join(COLUMNS) + " | dominant "
          "| horizons without plan | candidates (rejected) | refinements "
          "| theory checks (failed, unproven) "
          "| peak MiB |\n|" + "---|" * (len(COLUMNS) + 10))


@record
class Run:
    folder: str
    problem: str
    threads: int
    status: str                # 'plan', 'bound', 'timeout', or 'killed' / 'error'
    wall: float
    peak_mib: float
    data: dict                 # the JSON result (without one: status and profile only)

    @property
    def profile(self) -> dict:
        return self.data["profile"]


def run(folder: str, domain: Path, problem: Path, limit: float, logs: Path, threads: int,
        extra: str = "") -> Run:
    """One casplan process on ``problem`` with ``threads`` solver threads; its
    output stays in ``logs``."""
    command = (f"{DEFAULT_CASPLAN} plan {shlex.quote(str(domain))} {shlex.quote(str(problem))} "
               f"--json --stats --time-limit {limit:g} --threads {threads} {extra}")
    out, err = _logs(logs, folder, problem.stem, threads)
    m = measure(command, out, err, limit + 15, env=own_environment())
    return load(folder, problem.stem, threads, logs, m.wall, m.max_rss / 2**20, m.timed_out)


def load(folder: str, problem: str, threads: int, logs: Path, wall: float, peak_mib: float,
         timed_out: bool = False) -> Run:
    """The Run whose output ``run`` left in ``logs``, with its measurements."""
    out, err = _logs(logs, folder, problem, threads)
    try:
        data = json.loads(out.read_text())
        progress = data["progress"][-1] if data.get("progress") else {}
        # (a casplan that reported no count of unproven nogoods in its profile)
        data["profile"].setdefault("unproven", progress.get("z3 temporary nogoods", 0))
    except ValueError:
        # ended by casplan's watcher inside a call it cannot interrupt (a
        # grounding, mostly), or killed here: what its progress lines say
        log = err.read_text(errors="replace")
        data = {"profile": cut_short(log, wall), "horizon": _last_horizon(log)}
        data["status"] = "timeout" if "casplan: time limit reached" in log else \
            "killed" if timed_out else "error"
    return Run(folder, problem, threads, data["status"], wall, peak_mib, data)


def _last_horizon(log: str) -> int:
    """The horizon of the last progress line in a run's stderr (0 without one)."""
    lines = _PROGRESS.findall(log)
    return int(lines[-1][0]) if lines else 0


def _logs(logs: Path, folder: str, problem: str, threads: int) -> tuple[Path, Path]:
    stem = f"{folder}-{problem}-t{threads}"
    return logs / f"{stem}.json", logs / f"{stem}.stderr"


def cut_short(log: str, wall: float) -> dict:
    """The profile of a run that ended without its JSON, from its stderr: the
    grounding and search of each horizon it reported, and the rest as ``cut``
    (before the first line, reading and encoding; after the last, the call
    the time limit cut short)."""
    lines = _PROGRESS.findall(log)
    statistics = _STATISTICS.findall(log)
    last = dict(item.rsplit(" ", 1) for item in statistics[-1].split(", ")) if statistics else {}
    seconds = dict.fromkeys(COLUMNS[1:], 0.0)
    seconds["ground"] = sum(float(g) for _, g, _, _ in lines)
    seconds["theory"] = float(last.get("z3 time", 0))
    seconds["search"] = max(0.0, sum(float(s) for _, _, s, _ in lines) - seconds["theory"])
    seconds["cut"] = max(0.0, wall - sum(seconds.values()))
    outcomes = [o for _, _, _, o in lines]
    rejected = sum(o.startswith(("rejected", "has no room")) for o in outcomes)
    return {"seconds": seconds, "total": wall, "without_plan": outcomes.count("no plan"),
            "candidates": rejected + outcomes.count("plan"), "rejected": rejected,
            "refinements": {}, "checks": int(last.get("z3 checks", 0)),
            "failed": int(last.get("z3 nogoods", 0)),
            "unproven": int(last.get("z3 temporary nogoods", 0))}


def row(folder: str, runs: list[Run]) -> str:
    """The folder's row of HEADER: each part's share of the summed wall time."""
    wall = sum(r.wall for r in runs)
    parts = dict.fromkeys(COLUMNS, 0.0)
    counts = {"without_plan": 0, "candidates": 0, "rejected": 0, "checks": 0, "failed": 0,
              "unproven": 0}
    refinements: dict[str, int] = {}
    for r in runs:
        p = r.profile
        parts["start"] += max(0.0, r.wall - p["total"])
        for part, seconds in p["seconds"].items():
            parts[part] += seconds
        for key in counts:
            counts[key] += p.get(key, 0)
        for kind, n in p["refinements"].items():
            refinements[kind] = refinements.get(kind, 0) + n

    def share(x: float) -> str:
        return f"{100 * x / wall:.0f} %" if wall else "-"
    dominant = max(COLUMNS, key=parts.get) if wall else "-"
    refined = ", ".join(f"{kind} {n}" for kind, n in refinements.items() if n) or "-"
    solved = sum(r.status == "plan" for r in runs)
    return (f"| {folder} | {len(runs)} | {solved} | {wall:.1f} | "
            + " | ".join(share(parts[c]) for c in COLUMNS)
            + f" | {dominant} | {counts['without_plan']} | {counts['candidates']} "
              f"({counts['rejected']}) | {refined} | {counts['checks']} ({counts['failed']}, "
              f"{counts['unproven']}) "
              f"| {max((r.peak_mib for r in runs), default=0):.0f} |")


NOTES = """Columns: `problems` run (the folder's first ones), `solved` (a plan printed,
validated by casplan before printing); `wall s`: the processes' summed wall time;
then each part's share of it: `start` (process start-up and imports, outside
casplan's clock), `read` (parsing and grounding the PDDL), `encode`, `ground`
(the program: base part, steps, refinements), `search` (clingo and clingo-lpx,
less the non-linear theory's checks), `theory` (those checks: Z3, the numerical
method, the exact reduction), `validate`, `other` (decoding answers, deciding
refinements, output); `cut`: of the runs that the time limit ended inside a
call casplan cannot interrupt (a grounding, mostly; they print no JSON), the
time their progress lines on stderr do not account for; `dominant`: the
largest part. Then the counts summed over the folder: horizons whose search
ended without a plan (or at the limit), candidates validated (rejected by the
validator or by printing), refinements by kind, the theory's checks (failed:
ended in a nogood; unproven: of those, the nogoods kept for one search only, as
the numerical method failed, Z3 did not decide, or the flows were discretised),
and the largest peak memory of one process."""


def write_table(path: Path, title: str, source: str, rows: list[str]) -> None:
    """The profile table of ``rows`` in a markdown file, with what made it and when."""
    when = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"# {title}\n\n{source}, {when}.\n\n{HEADER}\n" + "\n".join(rows)
                    + f"\n\n{NOTES}\n")
