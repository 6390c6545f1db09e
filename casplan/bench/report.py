"""What a session leaves behind: the CSV of every run and the Markdown report.

The report has one table per family in the layout of the paper's Tables 1
(fixed horizon) and 2 (cumulative): a row per planner, a column per problem,
wall seconds in the cells, plus casplan/peer ratio rows; then a coverage table
over the folders with the first reason of failure. A time is shown only for a
plan that casplan's validator accepted: an unvalidated plan is not a result.
"""
from __future__ import annotations

import csv
import math
import os
import platform
import re
import statistics
import subprocess
from ..record import as_dict, fields
from pathlib import Path
from typing import Callable, Iterable

from .session import Run, Session
from .suite import PACKAGE_ROOT

CELL = {"timeout": "--", "unsolved": "no", "error": "err", "skipped": "skip"}
VERDICT_CELL = {"invalid": "inv", "unchecked": "unch"}
LEGEND = ("Cells: wall seconds of the whole process, for a plan that casplan's validator accepted "
          "(tolerance {tolerance:g}); `--` time limit reached; `no` no plan within the bound; "
          "`inv` plan rejected by the validator; `unch` validator gave no verdict; `err` error; "
          "`skip` not run. Ratio rows: casplan's time over the peer's where both plans are valid; "
          "last column: their geometric mean.")


def write_csv(runs: Iterable[Run], path: Path) -> None:
    names = list(fields(Run))
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=names)
        writer.writeheader()
        for run in runs:
            writer.writerow({k: "" if v is None else v for k, v in as_dict(run).items()})


def render(session: Session, plots: list[tuple[str, str]], *, level: int = 1, brief: bool = False,
           link: Callable[[str], str] = str) -> str:
    """The report as Markdown. ``plots`` are (title, file name) pairs, ``link`` turns a
    file name of the output folder into a link from where the text will live;
    ``brief`` leaves out the tables per family."""
    h = "#" * level
    settings = session.settings
    table = "Table 1, fixed horizon" if settings.mode == "fixed" else "Table 2, cumulative times"
    horizon = f", horizon {settings.steps}" if settings.steps else ""
    size = f"{len(session.families())} folder(s), {len(session.instances)} problem(s)"
    judged = ("" if settings.semantics == "val" else
              f"; every planner planned for and was judged under --semantics {settings.semantics}")
    parts = [f"{h} casplan bench: {size}, {settings.mode} mode{horizon}, {settings.time_limit:g} s limit"
             f"{judged}", "", _header(session), ""]
    contradicted = [r for r in session.runs if r.confirmed == "no"]
    if contradicted:
        parts += [f"**DISAGREEMENT: {len(contradicted)} \"no plan\" answer(s) of casplan contradicted by a "
                  "run without symmetry breaking** (see No-plan answers).", ""]
    if not brief:
        parts += [f"{h}# Times per family (layout of the paper's {table})", "",
                  LEGEND.format(tolerance=settings.tolerance), ""]
        for family, problems in session.families().items():
            parts += _family_table(session, family, problems, h + "##")
        parts += _ratio_table(session, h + "#")
    if settings.optimise:
        parts += [f"{h}# Plan quality (--optimise)", ""] + _quality_table(session) + [""]
    parts += [f"{h}# Coverage", ""] + _coverage_table(session) + [""]
    parts += [f"{h}# No-plan answers", ""] + _confirmations(session) + [""]
    if plots:
        parts += [f"{h}# Plots", ""] + [f"![{title}]({link(name)})" for title, name in plots] + [""]
    return "\n".join(parts)


def splice(path: Path, name: str, text: str) -> None:
    """Put ``text`` between this session's markers in ``path``, leaving the rest of the
    file (other sessions, other authors' sections) as it is."""
    begin, end = f"<!-- bench:begin {name} -->", f"<!-- bench:end {name} -->"
    block = f"{begin}\n{text.rstrip()}\n{end}"
    old = path.read_text() if path.exists() else ""
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if pattern.search(old):
        path.write_text(pattern.sub(lambda _: block, old))
    else:
        path.write_text((old.rstrip() + "\n\n" if old.strip() else "") + block + "\n")


def machine() -> str:
    """The hardware and system a session ran on, in one line."""
    cpu = _proc_field("/proc/cpuinfo", "model name") or platform.processor() or platform.machine()
    memory = _proc_field("/proc/meminfo", "MemTotal")
    gib = f", {int(memory.split()[0]) / 2**20:.0f} GiB" if memory else ""
    return (f"{platform.system()} {platform.release()} {platform.machine()}, {cpu}, "
            f"{os.cpu_count()} cores{gib}, Python {platform.python_version()}")


def _proc_field(path: str, key: str) -> str | None:
    try:
        lines = Path(path).read_text().splitlines()
    except OSError:
        return None
    return next((line.split(":", 1)[1].strip() for line in lines if line.startswith(key)), None)


def _commit() -> str:
    done = subprocess.run(["git", "-C", str(PACKAGE_ROOT), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def _header(session: Session) -> str:
    s = session.settings
    minutes, seconds = divmod(round(session.seconds), 60)
    planners = "; ".join(f"{p.name}: `{p.command}`" for p in session.planners)
    extra = []
    if s.give_up:
        extra.append(f"a planner's later problems of a folder skipped after {s.give_up} timeout(s) in it")
    if s.budget is not None:
        extra.append(f"session budget {s.budget:g} s")
    return (f"Run on {session.started:%Y-%m-%d %H:%M} UTC, {minutes} min {seconds} s, {s.jobs} run(s) at a "
            f"time, on {machine()}; casplan commit {_commit()}.\n"
            f"Planners: {planners}." + (f"\nLimits: {'; '.join(extra)}." if extra else ""))


def _quality_table(session: Session) -> list[str]:
    """casplan's first and last plan per problem, by the metric (casplan's value for
    the first, the validator's for the last; the plan's end where the problem has
    no metric and casplan minimised total-time), and what casplan proved."""
    rows = ["| family | problem | first plan | optimised plan | improvement | proved |",
            "|---|---|---|---|---|---|"]
    for run in session.runs:
        if run.planner != "casplan":
            continue
        if not run.validated or run.metric is None:
            rows.append(f"| {run.family} | {run.instance} | {CELL.get(run.status, run.verdict)} | | | |")
            continue
        first = run.first_metric
        last = run.makespan if run.optimality and not run.has_metric else run.metric
        gain = ("" if first is None or first == 0
                else f"{100 * abs(first - last) / abs(first):.1f} %")
        proved = "yes" if run.optimality.startswith("optimal") else "no"
        rows.append(f"| {run.family} | {run.instance} | {_number(first)} | {_number(last)} "
                    f"| {gain} | {proved} |")
    return rows


def _number(value: float | None) -> str:
    return "" if value is None else f"{value:.6g}"


def _peers(session: Session) -> list[str]:
    return [p.name for p in session.planners if not p.is_casplan]


def _cell(run: Run | None) -> str:
    if run is None:
        return ""
    if run.status != "solved":
        return CELL[run.status]
    return f"{run.wall:.2f}" if run.validated else VERDICT_CELL[run.verdict]


def _runs(session: Session, family: str) -> dict[tuple[str, str], Run]:
    """(planner, problem) -> run, for one family."""
    return {(r.planner, r.instance): r for r in session.runs if r.family == family}


def _ratios(runs: dict[tuple[str, str], Run], peer: str, problems: list[str]) -> dict[str, float]:
    """casplan's time over the peer's, per problem where both plans are valid."""
    ratios = {}
    for problem in problems:
        mine, theirs = runs.get(("casplan", problem)), runs.get((peer, problem))
        if mine and theirs and mine.validated and theirs.validated:
            ratios[problem] = mine.wall / max(theirs.wall, 1e-3)
    return ratios


def _geomean(values: Iterable[float]) -> float:
    return math.exp(statistics.fmean(math.log(max(v, 1e-6)) for v in values))


def _ratio(value: float) -> str:
    """Two significant digits, whole numbers from 10 on."""
    return f"{value:.0f}" if value >= 10 else f"{value:.2g}"


def _family_table(session: Session, family: str, problems: list[str], h: str) -> list[str]:
    runs = _runs(session, family)
    lines = [f"{h} {family}", "", "| planner | " + " | ".join(problems) + " | valid |",
             "|---|" + "---:|" * (len(problems) + 1)]
    memory = []
    for planner in session.planners:
        mine = [runs.get((planner.name, p)) for p in problems]
        valid = sum(1 for r in mine if r and r.validated)
        lines.append(f"| {planner.name} | " + " | ".join(map(_cell, mine)) + f" | {valid}/{len(problems)} |")
        peaks = [r.memory for r in mine if r and r.memory is not None]
        if peaks:
            memory.append(f"{planner.name} {statistics.median(peaks):.0f} / {max(peaks):.0f}")
    for peer in _peers(session):
        ratios = _ratios(runs, peer, problems)
        mean = _ratio(_geomean(ratios.values())) if ratios else ""
        cells = [_ratio(ratios[p]) if p in ratios else "" for p in problems]
        lines.append(f"| casplan/{peer} | " + " | ".join(cells) + f" | {mean} |")
    if memory:
        lines += ["", "Peak memory (MiB, median / max over the runs): " + "; ".join(memory) + "."]
    return lines + [""]


def _ratio_table(session: Session, h: str) -> list[str]:
    """Per family and peer: how many problems both validated, and the ratios' geometric mean."""
    if not _peers(session):
        return []
    lines = [f"{h} casplan against its peers", "",
             "| family | peer | both valid | casplan/peer (geometric mean) | min | max |",
             "|---|---|---:|---:|---:|---:|"]
    for family, problems in session.families().items():
        runs = _runs(session, family)
        for peer in _peers(session):
            ratios = list(_ratios(runs, peer, problems).values())
            summary = (f"{_ratio(_geomean(ratios))} | {_ratio(min(ratios))} | {_ratio(max(ratios))}"
                       if ratios else " | ")
            lines.append(f"| {family} | {peer} | {len(ratios)}/{len(problems)} | {summary} |")
    return lines + [""]


def _coverage_table(session: Session) -> list[str]:
    """Per folder and planner: runs by outcome, and the first failure with its reason."""
    lines = ["| folder | planner | problems | solved | valid | no plan | timeout | error | skipped "
             "| first failure |", "|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    totals: dict[str, list[int]] = {}
    for family in session.families():
        for planner in session.planners:
            runs = [r for r in session.runs if r.family == family and r.planner == planner.name]
            counts = [len(runs), sum(r.status == "solved" for r in runs), sum(r.validated for r in runs),
                      *(sum(r.status == s for r in runs) for s in ("unsolved", "timeout", "error", "skipped"))]
            total = totals.setdefault(planner.name, [0] * len(counts))
            total[:] = [a + b for a, b in zip(total, counts)]
            failed = next((r for r in runs if not r.validated and r.status != "skipped"), None)
            lines.append(f"| {family} | {planner.name} | " + " | ".join(map(str, counts))
                         + f" | {_escape(_failure(failed)) if failed else ''} |")
    for name, counts in totals.items():
        lines.append(f"| **all** | {name} | " + " | ".join(f"**{c}**" for c in counts) + " | |")
    return lines


def _confirmations(session: Session) -> list[str]:
    """Whether each "no plan within the bound" of casplan was confirmed by a run
    without symmetry breaking; the runs that were not, with what that run gave."""
    unsolved = [r for r in session.runs if r.planner == "casplan" and r.status == "unsolved"]
    if not unsolved:
        return ["casplan found a plan or ran out of time on every problem: no \"no plan\" to confirm."]
    if not session.settings.confirm:
        return [f"casplan found no plan within the bound in {len(unsolved)} run(s), not confirmed "
                "(`--no-confirm`)."]
    counts = {word: sum(r.confirmed == word for r in unsolved) for word in ("yes", "no", "unknown")}
    lines = [f"casplan found no plan within the bound in {len(unsolved)} run(s); each was run again with "
             f"symmetry breaking off (`--no-symmetry`): {counts['yes']} confirmed, {counts['no']} "
             f"contradicted (a valid plan without symmetry breaking), {counts['unknown']} undecided."]
    others = [r for r in unsolved if r.confirmed != "yes"]
    if others:
        lines += ["", "| folder | problem | confirmed | without symmetry breaking |", "|---|---|---|---|"]
        lines += [f"| {r.family} | {r.instance} | {'**NO**' if r.confirmed == 'no' else r.confirmed} | "
                  f"{_escape(r.confirm_reason)} |" for r in others]
    return lines


def _failure(run: Run) -> str:
    """'p03: timeout: time limit 60 s', without saying 'error' twice."""
    outcome = run.verdict or run.status
    return f"{run.instance}: " + (run.reason if run.reason.lower().startswith(outcome) else f"{outcome}: {run.reason}")


def _escape(text: str) -> str:
    return text.replace("|", "\\|").rstrip(": ")
