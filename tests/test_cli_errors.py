"""The command line under misuse: every mistake is one clear message naming the
file (and line and column where there is one), a non-zero exit status and no
traceback; nothing the user gave is overwritten."""
import os
import signal
import subprocess
import sys

import pytest

from casplan.errors import CasplanError
from casplan.pddl.parser import parse_domain
from casplan.pddl.reader import MAX_DEPTH, read_text
from casplan.task import load_task
from casplan.validate import read_plan
from tests.corpus import BENCHMARKS
from tests.helpers import casplan

GENERATOR = BENCHMARKS / "generator-linear"
DOMAIN, PROBLEM = GENERATOR / "domain.pddl", GENERATOR / "p01.pddl"
PLAN = "0.0: (generate gen) [1000]\n990: (refuel gen tank1) [10]\n"


def refused(done, *words):
    """The run failed with status 2, one message holding ``words``, no traceback."""
    assert done.returncode == 2, done.stdout
    assert "Traceback" not in done.stderr, done.stderr
    for word in words:
        assert word in done.stderr, done.stderr


@pytest.fixture(scope="module")
def task():
    return load_task(DOMAIN, PROBLEM)


@pytest.mark.parametrize("args,words", [
    (("plan", "--steps", "0"), ["--steps", "at least 1"]),
    (("plan", "--max-steps", "-2"), ["--max-steps", "at least 1"]),
    (("plan", "--step", "0"), ["--step", "at least 1"]),
    (("plan", "--time-limit", "-1"), ["--time-limit", "positive"]),
    (("plan", "--tolerance", "nan"), ["--tolerance", "positive"]),
    (("plan", "--tolerance", "inf"), ["--tolerance", "positive"]),
    (("encode", "--steps", "x"), ["--steps", "whole number"]),
    (("encode", "--steps", "2", "--tolerance", "0"), ["--tolerance", "positive"]),
])
def test_meaningless_numbers_are_refused_before_any_work(args, words):
    refused(casplan(args[0], DOMAIN, PROBLEM, *args[1:]), *words)


def test_validate_refuses_a_tolerance_of_nan(tmp_path):
    plan = tmp_path / "plan.txt"
    plan.write_text(PLAN)
    refused(casplan("validate", DOMAIN, PROBLEM, plan, "-t", "nan"), "--tolerance", "positive")


@pytest.mark.parametrize("where,words", [
    ("missing/plan.txt", ["cannot write the plan", "no directory"]),
    (".", ["is a directory"]),
])
def test_an_unusable_output_is_refused_before_planning(tmp_path, where, words):
    done = casplan("plan", DOMAIN, PROBLEM, "-o", tmp_path / where)
    refused(done, *words)
    assert "steps:" not in done.stderr          # no horizon was tried


@pytest.mark.shared
def test_output_refuses_a_hard_link_to_an_input(tmp_path):
    problem = tmp_path / "p01.pddl"
    problem.write_text(PROBLEM.read_text())
    alias = tmp_path / "alias.pddl"
    os.link(problem, alias)
    refused(casplan("plan", DOMAIN, problem, "-o", alias), "refusing to overwrite")
    assert "(define" in problem.read_text()


@pytest.mark.shared
def test_swapped_domain_and_problem_say_so():
    refused(casplan("check", PROBLEM, DOMAIN), f"{PROBLEM}:1:9:", "this is a problem file",
            "the domain comes first")


@pytest.mark.shared
def test_a_pddl_file_given_as_the_plan_says_so():
    refused(casplan("validate", DOMAIN, PROBLEM, PROBLEM), f"{PROBLEM}:1:1:",
            "this is a PDDL file, not a plan")


def test_a_binary_file_is_an_error_at_its_first_nul(tmp_path):
    path = tmp_path / "domain.pddl"
    path.write_bytes(b"(define\n  (do\0main")
    with pytest.raises(CasplanError) as info:
        parse_domain(str(path))
    assert info.value.location == f"{path}:2:6" and "binary file" in info.value.message


def test_latin1_is_read_with_a_warning(tmp_path, capsys):
    path = tmp_path / "domain.pddl"
    path.write_bytes(b"; caf\xe9\n(define (domain d) (:requirements :typing) (:predicates (p)))")
    assert parse_domain(str(path)).name == "d"
    assert f"{path}:1:6: warning: not UTF-8 (byte 0xe9)" in capsys.readouterr().err


@pytest.mark.shared
def test_a_byte_order_mark_is_dropped(tmp_path, task):
    domain = tmp_path / "domain.pddl"
    domain.write_bytes(b"\xef\xbb\xbf" + DOMAIN.read_bytes())
    plan = tmp_path / "plan.txt"
    plan.write_bytes(b"\xef\xbb\xbf" + PLAN.encode())
    assert load_task(domain, PROBLEM).domain_name == task.domain_name
    assert len(read_plan(plan, task).steps) == 2


def test_nesting_deeper_than_the_limit_is_an_error_not_a_crash():
    deep = "(define (problem p) " + "(and " * MAX_DEPTH + "(p)" + ")" * (MAX_DEPTH + 1)
    with pytest.raises(CasplanError) as info:
        read_text(deep, "deep.pddl")
    assert "nested more than" in info.value.message and info.value.location.startswith("deep.pddl:1:")
    read_text("(define (problem p) " + "(and " * 100 + "(p)" + ")" * 101, "fine.pddl")


@pytest.mark.parametrize("line,column,words", [
    ("0: (generate gen) [1e400]", 20, "the duration 1e400 is too large"),
    ("1e400: (generate gen) [10]", 1, "the time 1e400 is too large"),
    ("0: (generate gen) [10] extra", 24, "unexpected 'extra' after the plan step"),
    ("0: (generate gen) 10", 19, "unexpected '10' after the plan step"),
    ("0: ((generate gen)) [10]", 5, "found a '(' inside it"),
    ("0: (generate gen) [ten]", 19, "expected the duration as '[NUMBER]'"),
])
@pytest.mark.shared
def test_odd_plan_lines_are_errors_at_their_place(task, line, column, words):
    with pytest.raises(CasplanError) as info:
        read_plan(line + "\n", task)
    assert info.value.location == f"plan:1:{column}" and words in info.value.message


@pytest.mark.shared
def test_stdout_closed_early_is_no_traceback():
    run = subprocess.Popen([sys.executable, "-m", "casplan", "check", DOMAIN, PROBLEM],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    run.stdout.close()
    err = run.stderr.read()
    assert run.wait(timeout=60) == 1 and "Traceback" not in err, err


@pytest.mark.shared
def test_ctrl_c_while_planning_exits_130_in_a_line():
    """SIGINT while clingo solves (after the first horizon): one short line."""
    folder = BENCHMARKS / "utc2"
    run = subprocess.Popen([sys.executable, "-m", "casplan", "plan", folder / "domain.pddl",
                            folder / "p20.pddl", "--time-limit", "60"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = []
    for line in run.stderr:
        seen.append(line)
        if line.startswith("casplan: 1 steps"):
            break
    run.send_signal(signal.SIGINT)
    out, err = run.communicate(timeout=60)
    assert run.returncode == 130, "".join(seen) + err
    assert err.strip().endswith("casplan: interrupted") and "Traceback" not in err
    assert "error in" not in err and out == ""


@pytest.mark.shared
def test_an_empty_plan_file_is_validated_with_a_warning(tmp_path):
    plan = tmp_path / "plan.txt"
    plan.write_text("\n")
    done = casplan("validate", DOMAIN, PROBLEM, plan)
    assert done.returncode == 1 and f"{plan}: warning: empty plan file" in done.stderr


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.shared
def test_a_failed_plan_write_still_prints_the_plan():
    done = casplan("plan", DOMAIN, PROBLEM, "-o", "/dev/full")
    refused(done, "/dev/full: error: cannot write the plan")
    assert done.stdout.startswith("0.000: (generate gen)")


@pytest.mark.shared
def test_the_plan_file_is_written_when_stdout_is_gone(tmp_path):
    out = tmp_path / "plan.txt"
    run = subprocess.Popen([sys.executable, "-m", "casplan", "plan", DOMAIN, PROBLEM, "-o", out],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    run.stdout.close()
    err = run.stderr.read()
    assert run.wait(timeout=60) == 1 and "Traceback" not in err, err
    assert out.read_text().startswith("0.000: (generate gen)")
