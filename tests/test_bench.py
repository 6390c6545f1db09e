"""casplan bench: measuring, plan extraction from peers' outputs, sessions, reports.

The sessions run fake planners (tests/data/bench/) on copies of small benchmark
problems, so that every status (valid, invalid, no plan, timeout) occurs in a few
seconds; the plans are checked by the real validator.
"""
from __future__ import annotations

import csv
import importlib.util
import os
import re
import shlex
import shutil
import sys
import time
from fractions import Fraction
from pathlib import Path

import pytest

from casplan.bench.extract import Vocabulary, extract
from casplan.bench.measure import measure
from casplan.bench.report import splice
from casplan.cli import main

from .corpus import BENCHMARKS, VALIDATION
from .helpers import casplan

DATA = Path(__file__).parent / "data" / "bench"
NO_VOCABULARY = Vocabulary(frozenset(), frozenset())


def script(name: str, *args: str) -> str:
    return shlex.join([sys.executable, str(DATA / name), *args])


def peer(name: str, style: str) -> str:
    return f"{name}={script('fake_peer.py', style)} {{domain}} {{problem}}"


def copy_problems(root: Path, folder: str, *problems: str) -> str:
    target = root / folder
    target.mkdir(parents=True)
    for name in ("domain", *problems):
        shutil.copy(BENCHMARKS / folder / f"{name}.pddl", target)
    return str(target)


def read_runs(out: Path) -> dict[tuple[str, str, str], dict]:
    with open(out / "runs.csv", newline="") as handle:
        return {(r["family"], r["instance"], r["planner"]): r for r in csv.DictReader(handle)}


def vocabulary(folder: str) -> Vocabulary:
    return Vocabulary.of_domain(BENCHMARKS / folder / "domain.pddl")


def steps(text: str, folder: str | None = None) -> list[tuple]:
    found = extract(text, vocabulary(folder) if folder else NO_VOCABULARY)
    return [(Fraction(s.time), s.name, s.duration and Fraction(s.duration)) for s in found.steps]


# --------------------------------------------------------------------------
# measuring one process

def test_measure_exit_status_and_peak_memory(tmp_path):
    m = measure(shlex.join([sys.executable, "-c", "b = b'x' * (200 * 2**20); raise SystemExit(3)"]),
                tmp_path / "out", tmp_path / "err", time_limit=30)
    assert (m.exit_code, m.timed_out) == (3, False)
    assert m.max_rss >= 200 * 2**20
    assert m.wall > 0


def test_measure_kills_the_whole_process_group_at_the_limit(tmp_path):
    pid_file = tmp_path / "pid"
    m = measure(f"sleep 60 & echo $! > {pid_file}; wait", tmp_path / "out", tmp_path / "err", time_limit=0.5)
    assert m.timed_out and m.exit_code is None and m.wall >= 0.5
    child = Path(f"/proc/{pid_file.read_text().strip()}/stat")
    deadline = time.monotonic() + 5          # the orphaned sleep is killed, then reaped by init
    while child.exists() and child.read_text().split(")")[-1].split()[0] != "Z" and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not child.exists() or child.read_text().split(")")[-1].split()[0] == "Z"


# --------------------------------------------------------------------------
# plans out of planners' outputs

@pytest.mark.shared
def test_smtplan_output():
    output = ("\r" * 20 + "0.0:\t(accelerate) [0.0]\r\n1.0:\t(decelerate) [0.0]\r\n"
              "31.0?:\t(decelerate) [0.0]\r\n32.0:\t(stop) [0.0]\r\n")
    assert steps(output, "car-linear") == [(0, "accelerate", None), (1, "decelerate", None),
                                           (31, "decelerate", None), (32, "stop", None)]
    durative = "\r\r0.0:\t(generate gen) [1000.0]\n12.49?:\t(refuel gen tank1) [10.0?]\n"
    assert steps(durative, "generator-linear") == [(0, "generate gen", 1000),
                                                   (Fraction("12.49"), "refuel gen tank1", 10)]
    none = extract("\r\r\rNo plan found in 4 happenings\n", vocabulary("car-linear"))
    assert none.steps is None and none.said_no_plan


@pytest.mark.shared
def test_enhsp_output_drops_waiting_processes_and_events():
    output = (BENCHMARKS / "car-linear-patty" / "plans" / "p01.plan").read_text()
    assert steps(output, "car-linear-patty") == [
        (0, "start_car", None), (0, "accelerate", None), (16, "decelerate", None), (18, "decelerate", None),
        (22, "accelerate", None), (23, "decelerate", None), (35, "stop_car", None)]   # not the event idle
    unsolvable = extract("Domain parsed\nProblem unsolvable\nPlanning Time (msec): 12\n", NO_VOCABULARY)
    assert unsolvable.steps is None and unsolvable.said_no_plan
    empty = extract("Problem Solved\n\nFound Plan:\n\nPlan-Length:0\n", NO_VOCABULARY)
    assert empty.steps == () and not empty.said_no_plan


@pytest.mark.shared
def test_nyx_output_without_parentheses():
    output = "     0.000:\tgenerate(gen)\t[1000.0]\n   990.000:\trefuel(gen, tank1)\t[10.0]\n"
    assert steps(output, "generator-linear") == [(0, "generate gen", 1000), (990, "refuel gen tank1", 10)]
    assert steps("     0.000:\taccelerate\t[0.0]\n", "car-linear") == [(0, "accelerate", None)]
    assert extract("No Plan Found!\n", NO_VOCABULARY).said_no_plan


@pytest.mark.parametrize("output", [
    '{"plan": "0.000: (generate gen) [1000.000]\\n", "stats": {"horizon": 3}}',
    '{"status": "plan", "steps": 3, "plan": [{"time": 0.0, "action": "generate gen", "duration": 1000.0}],'
    ' "text": "0.000: (generate gen) [1000.000]\\n"}'])
@pytest.mark.shared
def test_casplan_json_output_gives_the_horizon(output):
    found = extract(output, vocabulary("generator-linear"))
    assert [s.line() for s in found.steps] == ["0.000: (generate gen) [1000.000]"] and found.horizon == 3
    bound = extract('{"status": "bound", "message": "no plan with at most 1 steps", "steps": 1, "plan": null}',
                    NO_VOCABULARY)
    assert bound.steps is None and bound.message == "no plan with at most 1 steps"


UPSTREAM = sorted(p for p in BENCHMARKS.glob("*/plans/*.plan")
                  if (VALIDATION / "plans" / p.parent.parent.name / f"{p.stem}.upstream.plan").exists())


@pytest.mark.parametrize("path", UPSTREAM, ids=lambda p: f"{p.parent.parent.name}/{p.stem}")
def test_upstream_plans_extract_as_the_validation_corpus_read_them(path):
    """ENHSP, Nyx, OPTIC and VAL-style plan files give the plans of ../shared/validation."""
    folder = path.parent.parent.name
    reference = VALIDATION / "plans" / folder / f"{path.stem}.upstream.plan"
    assert steps(path.read_text(errors="replace"), folder) == steps(reference.read_text(), folder)


# --------------------------------------------------------------------------
# sessions

@pytest.mark.shared
def test_session_with_fake_planners(tmp_path, capsys):
    generator = copy_problems(tmp_path, "generator-linear", "p01", "p02")
    car = copy_problems(tmp_path, "car-linear", "p01")
    out = tmp_path / "out"
    status = main(["bench", generator, car, "--time-limit", "2", "--jobs", "2", "--out", str(out),
                   "--casplan-command", script("fake_casplan.py"),
                   "--peer", peer("smtplan", "smtplan"), "--peer", peer("enhsp", "enhsp")])
    assert status == 0                                # casplan printed no rejected plan
    runs = read_runs(out)
    assert len(runs) == 9
    mine = runs["generator-linear", "p01", "casplan"]
    assert (mine["status"], mine["verdict"], mine["horizon"], mine["plan_length"]) == ("solved", "valid", "4", "2")
    assert float(mine["makespan"]) == 1000 and float(mine["memory"]) > 1 and float(mine["wall"]) > 0
    assert (runs["generator-linear", "p02", "casplan"]["status"],
            runs["generator-linear", "p02", "casplan"]["reason"]) == ("unsolved", "no plan within 3 steps")
    assert runs["generator-linear", "p02", "casplan"]["confirmed"] == "yes"
    assert mine["confirmed"] == "" and runs["generator-linear", "p02", "enhsp"]["confirmed"] == ""
    slow = runs["car-linear", "p01", "casplan"]
    assert slow["status"] == "timeout" and 2 <= float(slow["wall"]) < 5
    for name in ("smtplan", "enhsp"):                # the peers' plans, checked by casplan's validator
        assert runs["generator-linear", "p01", name]["verdict"] == "valid"
        assert runs["car-linear", "p01", name]["verdict"] == "valid"
        rejected = runs["generator-linear", "p02", name]
        assert (rejected["status"], rejected["verdict"]) == ("solved", "invalid")
        assert rejected["reason"].startswith("duration")
    assert "--json" in (out / "logs" / "generator-linear" / "p01.casplan.stderr").read_text()

    text = (out / "report.md").read_text()
    assert "Table 2, cumulative times" in text and "### generator-linear" in text
    assert "| casplan/smtplan |" in text and "| generator-linear | enhsp | 1/2 |" in text
    table = text[text.index("### generator-linear"):]
    assert "| enhsp |" in table and "| inv |" in table and "| no |" in table
    assert "| car-linear | casplan | 1 | 0 | 0 | 0 | 1 | 0 | 0 | p01: timeout: time limit 2 s |" in text
    for png in ("cactus.png", "time-generator-linear.png", "time-car-linear.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({png})" in text
    progress = capsys.readouterr().err
    assert "[9/9] " in progress and "generator-linear/p01 casplan solved valid" in progress


@pytest.mark.shared
def test_fixed_mode_gives_casplan_the_horizon_and_results_are_spliced(tmp_path):
    generator = copy_problems(tmp_path, "generator-linear", "p01")
    out, results = tmp_path / "results" / "paper-fixed", tmp_path / "RESULTS.md"
    results.write_text("# Results\n\nThe planner engineer's own section.\n")
    assert main(["bench", generator, "--mode", "fixed", "--steps", "4", "--out", str(out), "--results",
                 str(results), "--casplan-command", script("fake_casplan.py")]) == 0
    assert "--steps 4" in (out / "logs" / "generator-linear" / "p01.casplan.stderr").read_text()
    text = results.read_text()
    assert text.startswith("# Results\n\nThe planner engineer's own section.\n")
    assert "<!-- bench:begin paper-fixed -->\n## casplan bench: 1 folder(s), 1 problem(s), fixed mode, horizon 4" in text
    assert "Table 1, fixed horizon" in text and "](results/paper-fixed/cactus.png)" in text


@pytest.mark.shared
def test_no_plan_answers_are_confirmed_without_symmetry_breaking(tmp_path, capsys):
    """The fake casplan finds no plan for p02 and p03; without symmetry breaking
    it finds none for p02 either, but a valid one for p03: a disagreement."""
    generator = copy_problems(tmp_path, "generator-linear", "p02", "p03")
    out = tmp_path / "out"
    assert main(["bench", generator, "--out", str(out), "--casplan-command", script("fake_casplan.py")]) == 1
    runs = read_runs(out)
    assert runs["generator-linear", "p02", "casplan"]["confirmed"] == "yes"
    contradicted = runs["generator-linear", "p03", "casplan"]
    assert (contradicted["status"], contradicted["confirmed"]) == ("unsolved", "no")
    assert contradicted["confirm_reason"] == "without symmetry breaking: a valid plan of 3 step(s) at horizon 4"
    assert "--no-symmetry" in (out / "logs" / "generator-linear" / "p03.casplan.confirm.stderr").read_text()
    text = (out / "report.md").read_text()
    assert "**DISAGREEMENT: 1 \"no plan\" answer(s) of casplan contradicted" in text
    assert "2 run(s); each was run again with symmetry breaking off (`--no-symmetry`): 1 confirmed, " \
           "1 contradicted" in text
    assert "| generator-linear | p03 | **NO** | without symmetry breaking: a valid plan" in text
    err = capsys.readouterr().err
    assert re.search(r"p02 casplan unsolved .*\(no plan within 3 steps\) confirmed without symmetry breaking", err)
    assert re.search(r"p03 casplan unsolved .* DISAGREEMENT: NOT CONFIRMED without symmetry breaking "
                     r"\(without symmetry breaking: a valid plan", err)
    assert "casplan bench: DISAGREEMENT" in err

    assert main(["bench", generator, "--no-confirm", "--out", str(tmp_path / "off"),
                 "--casplan-command", script("fake_casplan.py")]) == 0
    assert {r["confirmed"] for r in read_runs(tmp_path / "off").values()} == {""}
    assert "not confirmed (`--no-confirm`)" in (tmp_path / "off" / "report.md").read_text()


@pytest.mark.shared
def test_give_up_and_budget_skip_runs(tmp_path):
    car = copy_problems(tmp_path, "car-linear", "p01", "p02")
    fake = script("fake_casplan.py")
    main(["bench", car, "--jobs", "1", "--time-limit", "1", "--give-up", "1", "--out", str(tmp_path / "a"),
          "--casplan-command", fake])
    runs = read_runs(tmp_path / "a")
    assert runs["car-linear", "p01", "casplan"]["status"] == "timeout"
    assert runs["car-linear", "p02", "casplan"]["status"] == "skipped"
    main(["bench", car, "--budget", "0", "--out", str(tmp_path / "b"), "--casplan-command", fake])
    assert {r["status"] for r in read_runs(tmp_path / "b").values()} == {"skipped"}


@pytest.mark.parametrize("args, message", [
    (["no-such-folder"], "no benchmark folder 'no-such-folder'"),
    (["car-linear", "--mode", "fixed"], "--mode fixed needs --steps K"),
    (["car-linear", "--peer", "smtplan"], "expected NAME='COMMAND {domain} {problem}'"),
])
def test_bad_options_are_one_line_errors(tmp_path, capsys, args, message):
    assert main(["bench", *args, "--out", str(tmp_path), "--casplan-command", script("fake_casplan.py")]) == 2
    assert message in capsys.readouterr().err


def test_splice_replaces_only_its_own_section(tmp_path):
    path = tmp_path / "RESULTS.md"
    splice(path, "a", "first A")
    splice(path, "b", "first B")
    path.write_text(path.read_text() + "\nhand-written\n")
    splice(path, "a", "second A")
    text = path.read_text()
    assert "second A" in text and "first A" not in text and "first B" in text and "hand-written" in text
    assert text.index("second A") < text.index("first B")


# --------------------------------------------------------------------------
# the real planner

HAS_PLAN = importlib.util.find_spec("casplan.commands.plan") is not None


@pytest.mark.skipif(not HAS_PLAN, reason="casplan plan does not exist yet")
@pytest.mark.shared
def test_real_casplan_plan_on_a_tiny_instance(tmp_path):
    generator = copy_problems(tmp_path, "generator-linear", "p01")
    main(["bench", generator, "--time-limit", "60", "--out", str(tmp_path / "out")])
    run = read_runs(tmp_path / "out")["generator-linear", "p01", "casplan"]
    assert (run["status"], run["verdict"]) == ("solved", "valid"), run["reason"]


def test_real_casplan_no_plan_is_confirmed(tmp_path):
    """A small folder of blocks problems: one plans within 4 steps, one never."""
    folder = tmp_path / "blocks"
    folder.mkdir()
    symmetry = Path(__file__).parent / "data" / "symmetry"
    shutil.copy(symmetry / "blocks-domain.pddl", folder / "domain.pddl")
    shutil.copy(symmetry / "blocks-chain.pddl", folder / "p01.pddl")
    text = (symmetry / "blocks-chain.pddl").read_text()
    (folder / "p02.pddl").write_text(text.replace("(on b c)", "(on b a)"))
    assert main(["bench", str(folder), "--steps", "4", "--jobs", "1", "--out", str(tmp_path / "out")]) == 0
    runs = read_runs(tmp_path / "out")
    assert (runs["blocks", "p01", "casplan"]["verdict"], runs["blocks", "p01", "casplan"]["confirmed"]) == ("valid", "")
    assert (runs["blocks", "p02", "casplan"]["status"], runs["blocks", "p02", "casplan"]["confirmed"]) == \
        ("unsolved", "yes")
    assert "1 run(s); each was run again with symmetry breaking off (`--no-symmetry`): 1 confirmed" in \
        (tmp_path / "out" / "report.md").read_text()


@pytest.mark.shared
def test_sigterm_stops_the_run_in_progress(tmp_path):
    """`kill` of a bench ends it as Ctrl-C does: the planner it is running
    (the fake casplan sleeps on car-linear p01) does not live on without its limit."""
    import os
    import signal
    import subprocess
    car = copy_problems(tmp_path, "car-linear", "p01")
    bench = subprocess.Popen([sys.executable, "-m", "casplan", "bench", car, "--out", str(tmp_path / "out"),
                              "--time-limit", "300", "--casplan-command", script("fake_casplan.py")],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def planners() -> list[int]:
        found = []
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
            except OSError:
                continue
            if b"fake_casplan.py\0plan\0" in cmdline and str(tmp_path).encode() in cmdline:
                found.append(int(pid))
        return found

    try:
        deadline = time.monotonic() + 30
        while not planners() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert planners(), "the fake planner never started"
        bench.send_signal(signal.SIGTERM)
        assert bench.wait(timeout=30) == 128 + signal.SIGTERM
        deadline = time.monotonic() + 5
        while planners() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not planners()
    finally:
        bench.kill()
        for pid in planners():
            os.kill(pid, signal.SIGKILL)



def test_casplan_runs_get_the_threads_of_their_share_of_the_cores():
    """bench gives each casplan run the cores divided by the runs at a time."""
    from casplan.bench.session import DEFAULT_CASPLAN, casplan_planner
    planner = casplan_planner(DEFAULT_CASPLAN, "cumulative", None, threads=1)
    assert " --threads 1" in planner.command and " --threads 1" in planner.confirm_command


@pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="no CPU affinity here")
def test_bench_and_plan_count_the_cores_this_process_may_use():
    """Under an affinity of one core (as taskset or a container gives), bench
    runs one job at a time and plan searches with one thread."""
    one = lambda: os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    for command in ("bench", "plan"):
        shown = " ".join(casplan(command, "--help", preexec_fn=one).stdout.split())
        assert "the cores this process may use, here 1" in shown, command
