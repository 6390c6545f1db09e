"""Fuzzing: benchmark domains, problems and plans from ../shared, mutated by
hypothesis (tokens deleted, duplicated and swapped, extreme numbers, long
names, random bytes, truncation), keep casplan's contract: exit status 0, 1 or
2, never a traceback, an error that names the file it is about, and a bounded
time per run.

The commands run in this process (``casplan.cli.main``), a few in their own
processes; every breach of the contract is collected, so that one run reports
all of them, and the test fails listing each with the input that caused it
(what the mutation changed in the file) and the seed that draws it again.
The slow tier (``-m slow``) runs over ten thousand inputs, from a seed of the
clock, or of ``CASPLAN_FUZZ_SEED`` to draw a failing run's inputs again.
"""
from __future__ import annotations

import contextlib
import csv
import difflib
import io
import os
import re
import subprocess
import sys
import time
import traceback
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from hypothesis import seed as hypothesis_seed

from casplan import limits
from casplan.cli import main
from casplan.pddl.reader import shown_path

SHARED = Path(__file__).resolve().parents[2] / "shared"
SEEDS = ("generator-linear/p01.smtplan", "generator-nonlinear/p01.smtplan",
         "car-linear/p01.smtplan", "generator-torricelli/p01.smtplan", "car-nyx/p01.upstream",
         "coffee/p01.upstream", "drive/p01.upstream", "generator-linear-dino/p03.upstream",
         "sleeping-beauty/p01.upstream", "tank-typed/p01.upstream",
         "tanks-torricelli/p01.upstream", "vending-machine/p01.upstream")
RUN_SECONDS = 20        # a run that takes longer breaks the contract (the machine may be loaded)
TOKEN = re.compile(r"\s+|[()\[\]:;]|[^\s()\[\]:;]+")
NUMBERS = ("1e400", "-1e400", "4.9e-324", "1e-999999999", "1e999999999", "0e999999999",
           "99999999999999999999", "-0.0", "nan", "inf", "1e", ".", "-", "+.e5",
           "1.7976931348623157e308", "2.2250738585072014e-308", "1" * 5000, "0." + "0" * 400 + "1")


# numbers in range that make a valid file odd: the validator and planner meet them
VALUES = ("0", "-1", "1e-300", "1e-9", "0.0001", "1e6", "1e15", "1e300", "-1e300",
          "1.7976931348623157e308", "0.333333333333333333333333", "1000000000000000000000")
NUMERIC = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def _cases() -> dict[str, tuple[Path, Path, Path]]:
    with open(SHARED / "validation" / "cases.tsv", encoding="utf-8") as file:
        rows = {row["id"]: row for row in csv.DictReader(file, delimiter="\t")}
    return {case: tuple(SHARED / rows[case][key] for key in ("domain", "problem", "plan"))
            for case in SEEDS}


CASES = _cases()


@st.composite
def mutated(draw, text: str) -> bytes:
    """``text`` after one to three token mutations, then perhaps random bytes or a cut."""
    tokens = TOKEN.findall(text)
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(("delete", "duplicate", "swap", "number", "value", "value",
                                     "name", "flood", "paren")))
        i = draw(st.integers(0, len(tokens) - 1)) if tokens else 0
        numeric = [k for k, t in enumerate(tokens) if NUMERIC.fullmatch(t)]
        if kind in ("number", "value") and numeric:
            i = draw(st.sampled_from(numeric))      # most often a number of the file
        if not tokens:
            tokens = ["("]
        elif kind == "delete":
            del tokens[i]
        elif kind == "duplicate":
            tokens.insert(i, tokens[i])
        elif kind == "swap":
            j = draw(st.integers(0, len(tokens) - 1))
            tokens[i], tokens[j] = tokens[j], tokens[i]
        elif kind == "number":
            tokens[i] = draw(st.sampled_from(NUMBERS))
        elif kind == "value":
            tokens[i] = draw(st.sampled_from(VALUES))
        elif kind == "name":
            length = draw(st.sampled_from((2, 64, 65, 1000, 1001, 100_000)))
            tokens[i] = draw(st.sampled_from(("x", "tank]1", "é", "?", "-", "#t"))) * length
        elif kind == "flood":
            tokens.insert(i, " " * 100_000 + draw(st.sampled_from(("x", ")", "(", ""))))
        else:
            tokens.insert(i, draw(st.sampled_from(("(", ")", "[", "]", ":", ";"))))
    data = "".join(tokens).encode("utf-8")
    ending = draw(st.sampled_from(("keep", "keep", "bytes", "cut")))
    at = draw(st.integers(0, len(data)))
    if ending == "bytes":
        data = data[:at] + draw(st.binary(min_size=1, max_size=64)) + data[at:]
    elif ending == "cut":
        data = data[:at]
    return data


def run(*args: str) -> tuple[int | None, str, float, str | None]:
    """Exit status, stderr, seconds and the traceback of a crash, of ``casplan ARGS``."""
    out, err = io.StringIO(), io.StringIO()
    limits.start(RUN_SECONDS)       # check and validate take no limit: a hang ends as one
    started = time.perf_counter()
    crash = None
    status = None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main(list(args))
    except SystemExit as exit:                 # argparse
        status = exit.code
    except BaseException:                      # noqa: B902 - every escape is a crash here
        crash = traceback.format_exc()
    finally:
        limits.start()
    return status, err.getvalue(), time.perf_counter() - started, crash


def breaches(status, err: str, seconds: float, crash, files) -> list[str]:
    """How one run broke the contract (nothing if it kept it)."""
    found = []
    if crash:
        found.append("crash: " + crash.strip().splitlines()[-1])
    elif status not in (0, 1, 2):
        found.append(f"exit status {status}")
    if "Traceback" in err:
        found.append("a traceback on stderr")
    if seconds > RUN_SECONDS:
        found.append(f"took {seconds:.1f} s")
    if "time limit reached" in err and status != 1:
        found.append(f"exit status {status} after reaching the time limit")
    if status == 2:
        errors = [line for line in err.splitlines() if "error:" in line]
        names = tuple(shown_path(f) + ":" for f in files)
        if not errors or not errors[0].startswith(names):
            found.append(f"an error not naming its file: {errors[:1] or err[-200:]!r}")
        elif len(errors[0]) > 3000:
            found.append(f"an error of {len(errors[0])} characters")
    return found


class Fuzzer:
    """Runs mutated inputs and keeps every breach, with the input that caused it."""

    def __init__(self, folder: Path, seed: int | None = None):
        self.folder, self.runs, self.found, self.seed = folder, 0, {}, seed
        self.statuses: Counter[tuple[str, object]] = Counter()

    def attempt(self, data, command: str, subprocess_run: bool = False) -> None:
        case = data.draw(st.sampled_from(sorted(CASES)))
        domain, problem, plan = CASES[case]
        targets = ("domain", "problem") + (("plan",) if command == "validate" else ())
        target = data.draw(st.sampled_from(targets))
        files = {"domain": domain, "problem": problem, "plan": plan}
        source = files[target]
        text = source.read_text(encoding="utf-8", errors="replace")
        mutant = data.draw(mutated(text))
        path = self.folder / f"{self.runs}-{target}{source.suffix}"
        path.write_bytes(mutant)
        files[target] = path
        args = [command, str(files["domain"]), str(files["problem"])]
        if command == "validate":
            args.append(str(files["plan"]))
        elif command == "plan":
            args += ["--time-limit", "5", "--max-steps", "4"]
        if subprocess_run:
            status, err, seconds, crash = _in_process_of_its_own(args)
        else:
            status, err, seconds, crash = run(*args)
        self.runs += 1
        self.statuses[command, status] += 1
        for breach in breaches(status, err, seconds, crash, files.values()):
            where = [line for line in (crash or "").splitlines() if line.startswith("  File")]
            key = f"{command}: {breach.split(':')[0]} {where[-1:]}"
            if key not in self.found:
                kept = self.folder / f"breach-{len(self.found)}{source.suffix}"
                kept.write_bytes(mutant)
                self.found[key] = (f"{command} ({case}, {target} mutated, kept as {kept}): "
                                   f"{breach}\n{crash or err[-500:]}\nthe input, as it differs "
                                   f"from {source}:\n{changes(text, mutant)}")
        path.unlink()

    def report(self) -> str:
        statuses = ", ".join(f"{c} {s}: {n}" for (c, s), n in sorted(self.statuses.items(), key=str))
        again = ("the same inputs come again on every run (derandomised)" if self.seed is None else
                 f"seed {self.seed}: CASPLAN_FUZZ_SEED={self.seed} draws these inputs again")
        return (f"{len(self.found)} breaches in {self.runs} runs ({statuses}); {again}\n"
                + "\n".join(self.found.values()))


def changes(text: str, mutant: bytes, most: int = 40, width: int = 300) -> str:
    """What the mutation changed, as a diff of a few short lines."""
    lines = difflib.unified_diff(text.splitlines(), mutant.decode("utf-8", "replace").splitlines(),
                                 "original", "mutated", n=1, lineterm="")
    shown = [line if len(line) <= width else f"{line[:width]}... ({len(line)} characters)"
             for line in lines]
    return "\n".join(shown[:most] + ([f"... ({len(shown) - most} more lines)"]
                                     if len(shown) > most else []))


def _in_process_of_its_own(args: list[str]):
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "casplan", *args], capture_output=True,
                          text=True, timeout=RUN_SECONDS + 10, errors="replace")
    crash = done.stderr if "Traceback" in done.stderr else None
    return done.returncode, done.stderr, time.perf_counter() - started, crash


def fuzz(folder: Path, counts: dict[str, int], seed: int | None = None) -> Fuzzer:
    """Run ``counts[command]`` mutated inputs of each command ("check",
    "validate", "plan", and "process" for plans in their own processes)."""
    fuzzer = Fuzzer(folder, seed)
    for command, count in counts.items():
        @settings(max_examples=count, deadline=None, database=None, derandomize=seed is None,
                  suppress_health_check=list(HealthCheck))
        @given(st.data())
        def one(data):
            fuzzer.attempt(data, "plan" if command == "process" else command,
                           subprocess_run=command == "process")
        (one if seed is None else hypothesis_seed(seed)(one))()
    return fuzzer


def test_mutated_files_keep_the_contract(tmp_path):
    fuzzer = fuzz(tmp_path, {"check": 250, "validate": 250, "plan": 20, "process": 3})
    assert not fuzzer.found, fuzzer.report()
    assert fuzzer.runs >= 500


@pytest.mark.slow
def test_ten_thousand_mutated_files_keep_the_contract(tmp_path):
    seed = int(os.environ.get("CASPLAN_FUZZ_SEED") or time.time())
    fuzzer = fuzz(tmp_path, {"check": 5000, "validate": 4600, "plan": 400, "process": 20},
                  seed=seed)
    print(fuzzer.report())
    assert not fuzzer.found, fuzzer.report()
    assert fuzzer.runs >= 10_000


def test_a_breach_is_reported_with_the_seed_and_the_input_that_draw_it_again(tmp_path,
                                                                             monkeypatch):
    """The fuzzer's own report (the runs of casplan replaced by a record of
    their inputs, one of them a crash): the seed draws the same inputs again."""
    def drawn(seed: int, folder: Path) -> tuple[list[bytes], str]:
        inputs = []

        def recorded(*args):
            inputs.append(b"".join(Path(a).read_bytes() for a in args[1:]))
            return None, "", 0.0, "Traceback ...\nOverflowError: as once" if len(inputs) == 2 else None
        monkeypatch.setattr(sys.modules[__name__], "run", recorded)
        folder.mkdir()
        return inputs, fuzz(folder, {"validate": 5}, seed=seed).report()

    first, report = drawn(7, tmp_path / "first")
    again, _ = drawn(7, tmp_path / "again")
    other, _ = drawn(8, tmp_path / "other")
    assert first == again and first != other
    assert "seed 7: CASPLAN_FUZZ_SEED=7 draws these inputs again" in report
    assert "crash: OverflowError: as once" in report
    assert "the input, as it differs from " in report and "+++ mutated" in report
