"""plan --optimise: plans with a better metric, anytime, proved optimal within the bound."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

import pytest

from casplan.cli import main
from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.validate import read_plan, validate

from .corpus import BENCHMARKS

DATA = Path(__file__).parent / "data" / "optimise"
DOMAIN = DATA / "domain.pddl"


def optimised(problem: Path, **options):
    task = load_task(str(DOMAIN), str(problem))
    found = []
    result = plan(task, PlannerOptions(optimise=True, **options), on_plan=found.append)
    return task, result, found


@pytest.mark.parametrize("problem, first, best", [
    ("quickest", 30, Fraction("7.01")),          # walk (30 s) first, then taxi, then drive
    ("least-fuel", 10, 3),                       # the taxi (10 units) first, then the car (3)
    ("most-time-left", 18, Fraction("40.99")),   # maximize (- 48 (total-time))
])
def test_the_first_plan_is_improved_until_proved_optimal(problem, first, best):
    path = DATA / f"{problem}.pddl"
    task = load_task(str(DOMAIN), str(path))
    plain = plan(task, PlannerOptions(max_steps=6))
    assert plain.metric == first                 # the task is one where optimising matters
    task, result, found = optimised(path, max_steps=6)
    assert result.status == "plan" and result.metric == best
    assert result.optimality == "optimal within 6 steps"
    assert [r.metric for r in found][0] == first and found[-1] is result
    values = [r.metric for r in found]
    better = (lambda a, b: b < a) if task.metric.direction == "minimize" else (lambda a, b: b > a)
    assert all(better(a, b) for a, b in zip(values, values[1:]))
    for r in found:                              # every plan on the way was a valid one
        report = validate(task, read_plan(r.plan.format(9), task), 0.01)
        assert report.valid and float(report.metric) == pytest.approx(float(r.metric), abs=1e-9)


def test_without_a_metric_total_time_is_minimised(tmp_path):
    problem = tmp_path / "no-metric.pddl"
    problem.write_text((DATA / "quickest.pddl").read_text().replace("(:metric minimize (total-time))", ""))
    task, result, _ = optimised(problem, max_steps=6)
    assert task.metric is None
    assert result.metric == Fraction("7.01") and result.objective == "minimize (total-time)"


def test_a_metric_beyond_doubles_ends_the_optimisation_with_the_plan(tmp_path):
    """Its value in the validator's floating point is inf: no better plan can be
    told apart (an exact rational of inf once raised OverflowError)."""
    problem = tmp_path / "least-fuel.pddl"
    problem.write_text((DATA / "least-fuel.pddl").read_text()
                       .replace("(:metric minimize (fuel-used))", "(:metric minimize (* 1e308 (fuel-used)))"))
    _, result, _ = optimised(problem, max_steps=6)
    assert result.status == "plan" and result.metric == float("inf")
    assert result.optimality.startswith("not optimised: its metric is inf in floating point")


def test_the_fixed_mode_horizon_is_optimised_too():
    _, result, found = optimised(DATA / "quickest.pddl", steps=4)
    assert result.metric == Fraction("7.01") and result.optimality == "optimal within 4 steps"


@pytest.mark.shared
def test_a_metric_that_improves_continuously_takes_few_searches():
    """car-linear p01: the car can always brake a little earlier; bounds that
    only ask for one tolerance better would need thousands of plans."""
    folder = BENCHMARKS / "car-linear"
    task = load_task(str(folder / "domain.pddl"), str(folder / "p01.pddl"))
    found = []
    result = plan(task, PlannerOptions(optimise=True, max_steps=5), on_plan=found.append)
    assert result.optimality == "optimal within 5 steps"
    assert len(found) < 40 and result.metric < Fraction(found[0].metric) - 20
    assert validate(task, result.plan, 0.01).valid


def test_the_command_reports_each_plan_and_the_proof(tmp_path):
    out = tmp_path / "best.plan"
    done = subprocess.run([sys.executable, "-m", "casplan", "plan", str(DOMAIN),
                           str(DATA / "quickest.pddl"), "--optimise", "--max-steps", "6",
                           "-o", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = [l for l in done.stderr.splitlines() if "plan with metric" in l]
    assert [l.split()[4] for l in lines] == ["30", "10", "7.01"]
    assert "metric 7.01 (minimize (total-time)): optimal within 6 steps" in done.stderr
    assert out.read_text() == done.stdout and "(drive ann)" in done.stdout


@pytest.mark.shared
def test_killing_an_optimising_run_leaves_no_file_or_a_valid_plan(tmp_path):
    """The -o file is replaced whole at each improvement: at any moment it is
    absent or holds a complete plan that validates."""
    folder = BENCHMARKS / "car-linear"
    domain, problem = folder / "domain.pddl", folder / "p01.pddl"
    task = load_task(str(domain), str(problem))
    seen = set()
    for delay in (0.3, 0.6, 0.9, 1.2, 1.5, 2.0):
        out = tmp_path / f"kill-{delay}.plan"
        run = subprocess.Popen([sys.executable, "-m", "casplan", "plan", str(domain), str(problem),
                                "--optimise", "-o", str(out)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
        time.sleep(delay)
        os.killpg(run.pid, signal.SIGKILL)
        run.wait()
        if out.exists():
            text = out.read_text()
            assert validate(task, read_plan(text, task), 0.01).valid, text
            seen.add(text)
    assert seen                                  # some kill came after a plan was written


def test_bench_reports_the_first_and_the_optimised_metric(tmp_path):
    folder = tmp_path / "commute"
    folder.mkdir()
    shutil.copy(DOMAIN, folder / "domain.pddl")
    shutil.copy(DATA / "quickest.pddl", folder / "p01.pddl")
    (folder / "p02.pddl").write_text(                   # no metric: total-time, the plan's end
        (DATA / "quickest.pddl").read_text().replace("(:metric minimize (total-time))", ""))
    out = tmp_path / "out"
    assert main(["bench", str(folder), "--optimise", "--steps", "6", "--time-limit", "60",
                 "--jobs", "1", "--out", str(out), "--brief"]) == 0
    report = (out / "report.md").read_text()
    assert "| commute | p01 | 30 | 7.01 | 76.6 % | yes |" in report
    assert "| commute | p02 | 30 | 7.01 | 76.6 % | yes |" in report
    assert "--optimise --time-limit 54" in report      # casplan's own limit, under the session's
