"""Plans that survive printing: the plan casplan prints is valid as it reads,
and satisfies what it requires without VAL's 1e-4 slack wherever a plan with
room is found; otherwise the answer says why (issue 12, items 2 and 3)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from casplan.planner import PlannerOptions, plan
from casplan.task import load_task
from casplan.validate import read_plan, validate

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
TIGHT = SHARED / "scaled-tight" / "generator-nonlinear-enhsp"
EXACT = Path(__file__).resolve().parent / "data" / "exact-time"


@pytest.mark.parametrize("problem", ["p11", "p14"])
def test_a_tank_filled_to_the_brim_gets_room(problem):
    """A plan that refuels so that the tank ends exactly full is valid with
    exact rational times and over the capacity once they are printed (the
    first candidate of p11, mostly). The capacity then gets room, and the
    plan printed is valid as it reads, without VAL's slack."""
    task = load_task(TIGHT / "domain.pddl", TIGHT / f"{problem}.pddl")
    result = plan(task, PlannerOptions(time_limit=60))
    assert result.status == "plan" and result.message == ""
    printed = read_plan(result.text, task)
    assert validate(task, printed, 0.001).valid
    assert validate(task, printed, 0.01, strict=True).valid


def test_the_printed_file_validates(tmp_path):
    out = tmp_path / "p11.plan"
    args = [str(TIGHT / "domain.pddl"), str(TIGHT / "p11.pddl")]
    done = subprocess.run([sys.executable, "-m", "casplan", "plan", *args, "-o", str(out),
                           "--time-limit", "60"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    checked = subprocess.run([sys.executable, "-m", "casplan", "validate", *args, str(out),
                              "-t", "0.001"], capture_output=True, text=True)
    assert checked.returncode == 0 and "Plan valid" in checked.stdout


def test_a_plan_with_no_room_is_printed_with_a_note():
    """finish needs 30000 x - 10000 = 0 exactly, at x = 1/3: printed, the plan is
    valid only within VAL's slack, and no plan has room."""
    task = load_task(EXACT / "domain.pddl", EXACT / "within-slack.pddl")
    result = plan(task, PlannerOptions(max_steps=3))
    assert result.status == "plan" and result.refinements["room"] == 1
    assert "holds only within VAL's slack" in result.message
    assert "no plan with room to spare was found with 2 steps" in result.message
    printed = read_plan(result.text, task)
    assert validate(task, printed, 0.01).valid
    assert not validate(task, printed, 0.01, strict=True).valid


def test_a_plan_that_breaks_once_printed_is_no_plan(tmp_path):
    """With 3e9 x - 1e9 = 0 the printed plan misses by 1e-3, beyond VAL's slack:
    status 1 and the reason, never status 2."""
    done = subprocess.run([sys.executable, "-m", "casplan", "plan", str(EXACT / "domain.pddl"),
                           str(EXACT / "beyond-slack.pddl"), "--max-steps", "3"],
                          capture_output=True, text=True)
    assert done.returncode == 1, done.stderr
    assert done.stdout == ""
    assert ("no plan with at most 3 steps stays valid once its times are printed in decimal: "
            "the plans found with 2 steps hold only with exact rational times") in done.stderr
