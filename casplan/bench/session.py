"""A benchmark session: every planner on every instance, measured, extracted, validated.

Runs are scheduled breadth-first (the first problem of every folder, then the
second, ...) with the planners of one instance next to each other, in an order
that rotates from instance to instance: machine drift then affects casplan and
its peers alike, and a session cut short by its budget has lost the largest
problems of every folder rather than whole folders.
"""
from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import threading
import time
from collections import Counter, deque
from concurrent.futures import ThreadPoolExecutor
from datetime import datetime, timezone
from pathlib import Path
from typing import TextIO

from ..errors import CasplanError
from ..record import field, record, replace
from .extract import Extracted, Vocabulary, extract
from .measure import Measurement, kill_running, measure
from .suite import PACKAGE_ROOT, Instance

_SCRIPT = Path(sys.executable).with_name("casplan")   # what a user runs: no runpy at start-up
DEFAULT_CASPLAN = (shlex.quote(str(_SCRIPT)) if _SCRIPT.exists()
                   else f"{shlex.quote(sys.executable)} -m casplan")
REASON_LENGTH = 200
CONFIRMATION = {"yes": "confirmed without symmetry breaking",
                "no": "DISAGREEMENT: NOT CONFIRMED without symmetry breaking",
                "unknown": "not confirmed"}
ERROR_WORD = re.compile(r"\berror\b", re.I)
TRACEBACK = "Traceback (most recent call last):"


@record(frozen=True)
class Planner:
    name: str
    command: str             # shell command; {domain} and {problem} are replaced per instance
    is_casplan: bool = False  # speaks casplan's exit statuses (0 plan, 1 none within the bound)
    # the command that confirms a "no plan" answer: the same with symmetry breaking off
    # ('' where the planner has no such option)
    confirm_command: str = ""

    def command_for(self, instance: Instance, command: str | None = None) -> str:
        """The command (or ``command``) for one instance, with absolute paths (a wrapper
        may change directory)."""
        return ((command or self.command).replace("{domain}", shlex.quote(str(instance.domain.resolve())))
                .replace("{problem}", shlex.quote(str(instance.problem.resolve()))))


def casplan_planner(casplan_command: str, mode: str, steps: int | None,
                    optimise_within: float | None = None, semantics: str = "val",
                    threads: int | None = None) -> Planner:
    """``casplan plan`` in the session's mode and semantics; with ``--json`` when that
    casplan has it, for the horizon it reached; with ``--optimise`` and a time limit of
    its own of ``optimise_within`` seconds when given (it then ends with its best plan,
    before the session's limit would kill it); with ``--threads`` when given and that
    casplan has it."""
    if mode == "fixed" and steps is None:
        raise CasplanError("--mode fixed needs --steps K (the horizon of every run)")
    args = f" --steps {steps}" if mode == "fixed" else f" --max-steps {steps}" if steps else ""
    if optimise_within is not None:
        args += f" --optimise --time-limit {optimise_within:g}"
    if semantics != "val":
        args += f" --semantics {semantics}"
    try:
        help_text = subprocess.run(f"{casplan_command} plan --help", shell=True, capture_output=True,
                                   text=True, env=own_environment(), timeout=60).stdout
    except subprocess.TimeoutExpired:
        help_text = ""
    if threads is not None and "--threads" in help_text:
        args += f" --threads {threads}"
    json_flag = " --json" if "--json" in help_text else ""
    compile_bytecode()
    command = f"{casplan_command} plan {{domain}} {{problem}}{args}{json_flag}"
    confirm = f"{command} --no-symmetry" if "--no-symmetry" in help_text else ""
    return Planner("casplan", command, True, confirm)


def compile_bytecode() -> None:
    """Compile casplan's modules now, so that no run pays for it: with
    PYTHONDONTWRITEBYTECODE set, or sources edited since, every process would
    compile them again, and its start-up would count in its time, which an
    installed casplan never pays."""
    import compileall
    compileall.compile_dir(str(PACKAGE_ROOT / "casplan"), quiet=2)


def peer_planner(spec: str) -> Planner:
    """A ``NAME=COMMAND {domain} {problem}`` option."""
    name, sep, command = spec.partition("=")
    name = name.strip()
    if not sep or not name or "{problem}" not in command:
        raise CasplanError(f"--peer '{spec}': expected NAME='COMMAND {{domain}} {{problem}}'")
    if name == "casplan" or not name.replace("-", "").replace("_", "").isalnum():
        raise CasplanError(f"--peer '{spec}': the name must be a word other than 'casplan'")
    return Planner(name, command.strip())


def own_environment() -> dict[str, str]:
    """The environment for casplan's own processes: its package importable even when
    it is not installed (a checkout run with the venv's python)."""
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "PYTHONPATH": str(PACKAGE_ROOT) + (os.pathsep + path if path else "")}


@record(frozen=True)
class Settings:
    mode: str                      # 'cumulative' | 'fixed'
    steps: int | None
    time_limit: float              # seconds per run, planner and validator alike
    jobs: int
    tolerance: float
    logs: Path
    give_up: int = 0               # after this many timeouts in a folder, skip its later problems
    budget: float | None = None    # seconds for the whole session; later runs are skipped
    optimise: bool = False         # casplan runs with --optimise
    semantics: str = "val"         # how casplan plans and every plan is judged (casplan/semantics.py)
    confirm: bool = True           # run casplan again without symmetry breaking where it found no plan


@record(frozen=True)
class Run:
    """One row of the CSV: one planner on one instance."""
    family: str
    instance: str
    planner: str
    mode: str
    status: str                    # solved | unsolved | timeout | error | skipped
    verdict: str = ""              # valid | invalid | unchecked ('' without a plan)
    wall: float | None = None      # seconds
    memory: float | None = None    # peak resident set, MiB
    horizon: int | None = None
    plan_length: int | None = None
    makespan: float | None = None
    metric: float | None = None
    exit_code: int | None = None
    reason: str = ""               # why it is not a validated plan, in one line
    first_metric: float | None = None   # with --optimise: the metric of casplan's first plan
    optimality: str = ""           # with --optimise: what casplan proved about its last plan
    has_metric: bool = True        # False: the problem has none (casplan's JSON says so)
    # a "no plan" of casplan, run again with symmetry breaking off: yes (no plan
    # either), no (a valid plan: the two disagree), unknown (no answer); '' not run
    confirmed: str = ""
    confirm_reason: str = ""       # what the second run gave, unless it agreed

    @property
    def validated(self) -> bool:
        return self.verdict == "valid"


@record
class Session:
    settings: Settings
    planners: list[Planner]
    instances: list[Instance]
    started: datetime = field(default_factory=lambda: datetime.now(timezone.utc))
    seconds: float = 0.0
    runs: list[Run] = field(default_factory=list)

    def families(self) -> dict[str, list[str]]:
        """Family -> the names of its problems, in the session's order."""
        families: dict[str, list[str]] = {}
        for instance in self.instances:
            families.setdefault(instance.family, []).append(instance.name)
        return families


def schedule(instances: list[Instance], planners: list[Planner]) -> list[tuple[Instance, Planner]]:
    """Breadth-first over the folders, the planners' order rotating per instance."""
    order = sorted(instances, key=lambda i: i.index)     # stable: folders keep their order
    return [(instance, planners[(k + j) % len(planners)])
            for k, instance in enumerate(order) for j in range(len(planners))]


def run_session(session: Session, progress: TextIO | None = None) -> Session:
    """Run every planner on every instance with ``settings.jobs`` runs at a time;
    a line per run on ``progress`` (stderr)."""
    runner = _Runner(session, progress or sys.stderr)
    clock = time.monotonic()
    with ThreadPoolExecutor(max_workers=session.settings.jobs) as pool:
        workers = [pool.submit(runner.work) for _ in range(session.settings.jobs)]
        try:
            for worker in workers:
                worker.result()
        except BaseException:
            runner.stop()
            raise
    session.seconds = time.monotonic() - clock
    order = {(i.family, i.name): n for n, i in enumerate(session.instances)}
    planners = [p.name for p in session.planners]
    session.runs.sort(key=lambda r: (order[r.family, r.instance], planners.index(r.planner)))
    return session


class _Runner:
    """The shared state of the workers: what is left to run, what has been seen."""

    def __init__(self, session: Session, progress: TextIO):
        self.session = session
        self.settings = session.settings
        self.progress = progress
        self.pending = deque(schedule(session.instances, session.planners))
        self.total = len(self.pending)
        self.timeouts: Counter[tuple[str, str]] = Counter()   # (family, planner) -> timeouts seen
        self.timed_out_at: dict[tuple[str, str], int] = {}    # ... and the smallest index
        self.vocabularies: dict[Path, Vocabulary] = {}
        self.lock = threading.Lock()
        self.started = time.monotonic()
        self.stopped = False

    def stop(self) -> None:
        self.stopped = True
        kill_running()

    def work(self) -> None:
        while (job := self._next()) is not None:
            instance, planner = job
            run = self._skipped(instance, planner) or self._execute(instance, planner)
            with self.lock:
                self.session.runs.append(run)
                if run.status == "timeout":
                    key = (instance.family, planner.name)
                    self.timeouts[key] += 1
                    self.timed_out_at[key] = min(self.timed_out_at.get(key, instance.index), instance.index)
                done = len(self.session.runs)
            self._report(done, instance, run)

    def _next(self) -> tuple[Instance, Planner] | None:
        with self.lock:
            return None if self.stopped or not self.pending else self.pending.popleft()

    def _skipped(self, instance: Instance, planner: Planner) -> Run | None:
        settings = self.settings
        reason = ""
        if settings.budget is not None and time.monotonic() - self.started > settings.budget:
            reason = f"session budget of {settings.budget:g} s spent"
        key = (instance.family, planner.name)
        with self.lock:
            if (settings.give_up and self.timeouts[key] >= settings.give_up
                    and instance.index > self.timed_out_at[key]):
                reason = f"{planner.name} timed out {self.timeouts[key]} time(s) on earlier problems"
        if not reason:
            return None
        return Run(instance.family, instance.name, planner.name, settings.mode, "skipped", reason=reason)

    def _execute(self, instance: Instance, planner: Planner) -> Run:
        return execute(instance, planner, self.settings, self._vocabulary(instance.domain))

    def _vocabulary(self, domain: Path) -> Vocabulary:
        with self.lock:
            if domain not in self.vocabularies:
                self.vocabularies[domain] = vocabulary_of(domain)
            return self.vocabularies[domain]

    def _report(self, done: int, instance: Instance, run: Run) -> None:
        words = [f"[{done}/{self.total}]", instance.label, run.planner, run.status]
        if run.verdict:
            words.append(run.verdict)
        if run.wall is not None:
            words += [f"{run.wall:.2f}s", f"{run.memory:.0f}MiB"]
        if run.reason and not run.validated:
            words.append(f"({run.reason})")
        if run.confirmed:
            words.append(CONFIRMATION[run.confirmed] + (f" ({run.confirm_reason})" if run.confirm_reason else ""))
        print(" ".join(words), file=self.progress, flush=True)


def vocabulary_of(domain: Path) -> Vocabulary:
    """What the domain says about names in a plan; every name kept for a domain
    casplan cannot read (the validator will say what is wrong with it)."""
    try:                   # the parser's warnings are in the planner's own stderr already
        with contextlib.redirect_stderr(io.StringIO()):
            return Vocabulary.of_domain(domain)
    except CasplanError:
        return Vocabulary(frozenset(), frozenset())


def execute(instance: Instance, planner: Planner, settings: Settings, vocabulary: Vocabulary) -> Run:
    """One planner on one instance: measured, its plan extracted and validated (a
    session's run, and ``casplan.bench.one``'s for campaigns on Downward Lab)."""
    base = settings.logs / instance.family / f"{instance.name}.{planner.name}"
    base.parent.mkdir(parents=True, exist_ok=True)
    out, err = _log(base, "stdout"), _log(base, "stderr")
    m = measure(planner.command_for(instance), out, err, settings.time_limit,
                env=own_environment() if planner.is_casplan else None)
    stdout = out.read_text(errors="replace")
    stderr = err.read_text(errors="replace")
    found = extract(stdout, vocabulary, settings.semantics != "val")
    status = _status(m, found, planner.is_casplan)
    common = dict(family=instance.family, instance=instance.name, planner=planner.name,
                  mode=settings.mode, status=status, wall=round(m.wall, 3),
                  memory=round(m.max_rss / 2**20, 1), exit_code=m.exit_code)
    if status != "solved":
        reason = (f"time limit {settings.time_limit:g} s" if status == "timeout"
                  else _one_line(found.message) if found.message else _reason(stdout, stderr, m))
        run = Run(**common, reason=reason)
        if status == "unsolved" and planner.is_casplan and settings.confirm:
            run = replace(run, **_confirm(instance, planner, settings, vocabulary, base))
        return run
    plan = found.plan()
    plan_file = _log(base, "plan")
    plan_file.write_text(found.text())
    verdict, metric, reason = _validate(plan_file, base, instance, settings, planner.is_casplan)
    horizon = found.horizon
    if horizon is None and planner.is_casplan and settings.mode == "fixed":
        horizon = settings.steps
    return Run(**common, verdict=verdict, horizon=horizon, plan_length=len(plan.steps),
               makespan=float(plan.makespan()), metric=metric, reason=reason,
               first_metric=found.first_metric, optimality=found.optimality,
               has_metric=found.has_metric)


def _confirm(instance: Instance, planner: Planner, settings: Settings, vocabulary: Vocabulary,
             base: Path) -> dict[str, str]:
    """Run casplan again with symmetry breaking off, after it found no plan:
    the fields ``confirmed`` and ``confirm_reason`` of the run."""
    if not planner.confirm_command:
        return {"confirmed": "unknown", "confirm_reason": "this casplan has no --no-symmetry"}
    base = base.with_name(base.name + ".confirm")
    out, err = _log(base, "stdout"), _log(base, "stderr")
    m = measure(planner.command_for(instance, planner.confirm_command), out, err,
                settings.time_limit, env=own_environment())
    stdout = out.read_text(errors="replace")
    found = extract(stdout, vocabulary, settings.semantics != "val")
    status = _status(m, found, True)
    if status == "unsolved":
        return {"confirmed": "yes"}
    if status != "solved":
        reason = (f"time limit {settings.time_limit:g} s" if status == "timeout"
                  else _reason(stdout, err.read_text(errors="replace"), m))
        return {"confirmed": "unknown", "confirm_reason": f"without symmetry breaking: {reason}"}
    plan_file = _log(base, "plan")
    plan_file.write_text(found.text())
    verdict, _, reason = _validate(plan_file, base, instance, settings)
    horizon = f" at horizon {found.horizon}" if found.horizon is not None else ""
    if verdict == "valid":
        return {"confirmed": "no", "confirm_reason": f"without symmetry breaking: a valid plan of "
                                                     f"{len(found.plan().steps)} step(s){horizon}"}
    return {"confirmed": "unknown",
            "confirm_reason": f"without symmetry breaking: a plan the validator calls {verdict} ({reason})"}


def _validate(plan_file: Path, base: Path, instance: Instance, settings: Settings,
              is_casplan: bool = True) -> tuple[str, float | None, str]:
    """The validation step in its own process: (verdict, metric, reason). A
    peer's actions at one instant are sequenced under exact semantics
    (casplan.bench.check)."""
    q = shlex.quote
    semantics = settings.semantics if is_casplan or settings.semantics == "val" \
        else f"{settings.semantics} sequenced"
    command = (f"{q(sys.executable)} -m casplan.bench.check {q(str(instance.domain))} "
               f"{q(str(instance.problem))} {q(str(plan_file))} {settings.tolerance} {semantics}")
    out, err = _log(base, "check.stdout"), _log(base, "check.stderr")
    m = measure(command, out, err, settings.time_limit, env=own_environment())
    stdout = out.read_text(errors="replace")
    if m.timed_out:
        return "unchecked", None, f"validator: time limit {settings.time_limit:g} s"
    if m.exit_code != 0:
        return "unchecked", None, "validator: " + _reason(stdout, err.read_text(errors="replace"), m)
    report = json.loads(stdout)
    if report["verdict"] == "valid":
        return "valid", report["metric"], ""
    verdict = "invalid" if report["verdict"] == "invalid" else "unchecked"
    return verdict, None, _one_line(f"{report['category']}: {report['message']}")


def _log(base: Path, suffix: str) -> Path:
    return base.with_name(f"{base.name}.{suffix}")


def _status(m: Measurement, found: Extracted, is_casplan: bool) -> str:
    """casplan's exit status is its word; a peer's (ENHSP exits 0 either way) is not:
    its output says whether it found a plan."""
    if m.timed_out:
        return "timeout"
    if is_casplan:
        return {0: "solved", 1: "unsolved"}.get(m.exit_code, "error")
    if found.steps is not None:
        return "solved"
    return "unsolved" if found.said_no_plan else "error"


def _reason(stdout: str, stderr: str, m: Measurement) -> str:
    """One line saying why a run gave no plan: the signal that killed it, else the
    first line of stderr that says ``error`` (``file:line:col: error: ...``), else its
    last line (the exception, after a traceback), else stdout's last line."""
    if m.signal:
        return f"killed by {signal.Signals(m.signal).name}"
    errors = [line.strip() for line in stderr.splitlines() if line.strip()]
    outputs = [line.strip() for line in stdout.splitlines() if line.strip()]
    flagged = [line for line in errors if ERROR_WORD.search(line)]
    if flagged and TRACEBACK not in stderr:
        return _one_line(flagged[0])
    if errors or outputs:
        return _one_line((errors or outputs)[-1])
    return f"exit status {m.exit_code}, no output"


def _one_line(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= REASON_LENGTH else text[:REASON_LENGTH - 3] + "..."
