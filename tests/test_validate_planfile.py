"""Reading plan files: the timed format, and errors with their line and column."""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from casplan.errors import CasplanError
from casplan.task import load_task
from casplan.validate import read_plan

DATA = Path(__file__).parent / "data" / "validator"


@pytest.fixture(scope="module")
def counter():
    return load_task(DATA / "counter-domain.pddl", DATA / "counter-problem.pddl")


@pytest.fixture(scope="module")
def ball():
    return load_task(DATA / "ball-domain.pddl", DATA / "ball-problem.pddl")


def test_the_timed_format_with_its_liberties(counter):
    text = ("; a comment\r\n\r\n  0.000: ( BUMP )   ; trailing comment\r\n"
            "0.5:(bump-also) [0.0]\r\n1:\t(finish)\r\n")
    plan = read_plan(text, counter)
    assert [(s.time, s.name, s.duration, s.line) for s in plan.steps] == [
        (Fraction(0), "bump", None, 3), (Fraction(1, 2), "bump-also", None, 4),
        (Fraction(1), "finish", None, 5)]


def test_times_and_durations_are_exact(ball):
    plan = read_plan("0.1: (throw)\n0.1: (watch) [12.4999999999]\n", ball)
    assert plan.steps[0].time == Fraction(1, 10)
    assert plan.steps[1].duration == Fraction("12.4999999999")


def test_a_plan_file_and_an_empty_plan(counter, tmp_path):
    path = tmp_path / "p.plan"
    path.write_text("0: (bump)\n")
    assert read_plan(path, counter).steps[0].name == "bump"
    assert read_plan(str(path), counter).steps[0].name == "bump"
    assert read_plan("", counter).steps == ()


@pytest.mark.parametrize("text, location, words", [
    ("0: (bump)\nthis is not a step\n", "plan:2:1", "expected 'TIME: (action args)"),
    ("0: (bump)\n1 (bump)\n", "plan:2:2", "expected ':'"),
    ("0: bump)\n", "plan:1:3", "expected '('"),
    ("0: (bump\n", "plan:1:4", "unbalanced"),
    ("-1: (bump)\n", "plan:1:1", "negative time"),
    ("0: (no-such-action)\n", "plan:1:5", "unknown action 'no-such-action'"),
    ("0: (bump extra)\n", "plan:1:5", "takes 0 argument"),
    ("0: (bump) [2]\n", "plan:1:12", "instantaneous"),
])
def test_unusable_lines_are_errors_with_their_location(counter, text, location, words):
    with pytest.raises(CasplanError) as error:
        read_plan(text, counter)
    assert error.value.location == location
    assert words in error.value.message


def test_durative_actions_need_a_nonnegative_duration(ball):
    with pytest.raises(CasplanError, match="needs a duration"):
        read_plan("0: (watch)\n", ball)
    with pytest.raises(CasplanError, match="negative duration"):
        read_plan("0: (watch) [-1]\n", ball)
