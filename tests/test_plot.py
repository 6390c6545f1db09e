"""Plan plots: the sampled series are the validator's trajectory (checked against
closed forms and against its trace), and `casplan plot` / `plan --plot` write
the pictures; on the project's own fixtures, so that no benchmark suite is needed."""
import math
from pathlib import Path

import pytest

from casplan.errors import CasplanError
from casplan.plot import timeline
from casplan.task import load_task
from casplan.expr import Fluent
from casplan.validate import read_plan, validate
from tests.helpers import casplan

DATA = Path(__file__).parent / "data"
TANK = DATA / "tank" / "domain.pddl", DATA / "tank" / "problem.pddl"
TANK_PLAN = "0.000: (open-valve)\n2.000: (stir) [2.000]\n4.000: (close-valve)\n"
DECAY = DATA / "transcendental" / "decay-domain.pddl", DATA / "transcendental" / "decay-problem.pddl"
LEVEL = Fluent("level")


def test_tank_series_is_the_validators_trajectory():
    task = load_task(*TANK)
    plan = read_plan(TANK_PLAN, task)
    line = timeline(task, plan)
    assert line.report.valid and line.end == 4
    inside = [(t, v) for t, v in zip(line.times, line.values[LEVEL]) if 0 < t < 4]
    assert len(inside) > 100                          # densely, not only at happenings
    for t, v in inside:
        assert v == pytest.approx(1 + 2 * t, abs=1e-9)  # the process fills at 2 a unit
    assert line.processes == {"(fill)": [(0.0, 4.0)]}
    assert line.events == [(3.5, ("(high)",))]        # 1 + 2 t = 8
    assert [t for t, _ in line.happenings] == [0.0, 2.0, 4.0]
    for entry in line.report.trace:                   # every state the validator recorded
        assert any(t == float(entry.time) and v == float(entry.values[LEVEL])
                   for t, v in zip(line.times, line.values[LEVEL]))
    assert line.values[LEVEL][-1] == validate(task, plan).state[LEVEL]
    assert line.changing() == [LEVEL]


def test_integrated_flow_is_sampled_between_happenings():
    task = load_task(*DECAY)
    line = timeline(task, read_plan("0: (open_valve)\n3: (close_valve)\n", task))
    assert line.report.valid
    samples = [(t, v) for t, v in zip(line.times, line.values[LEVEL]) if 0 < t < 3]
    assert len(samples) > 100
    for t, v in samples:                              # level' = 2 exp(-t/2)
        assert v == pytest.approx(4 * (1 - math.exp(-0.5 * t)), abs=1e-7)


def test_invalid_plan_is_followed_to_its_flaw():
    task = load_task(*TANK)
    line = timeline(task, read_plan("0: (open-valve)\n1: (close-valve)\n", task))
    assert not line.report.valid and line.report.category == "goal-not-satisfied"
    assert line.end == 1 and max(line.values[LEVEL]) == pytest.approx(3)


@pytest.mark.parametrize("suffix,magic", [(".png", b"\x89PNG"), (".svg", b"<?xml")])
def test_plot_command_writes_the_picture(tmp_path, suffix, magic):
    plan = tmp_path / "tank.plan"
    plan.write_text(TANK_PLAN)
    out = tmp_path / f"tank{suffix}"
    done = casplan("plot", *TANK, plan, "-o", out, "--fluents", "level")
    assert done.returncode == 0 and done.stdout.startswith("Plan valid"), done.stderr
    assert out.read_bytes().startswith(magic)


def test_plan_plot_draws_the_plan_found(tmp_path):
    out = tmp_path / "tank.svg"
    done = casplan("plan", *TANK, "-q", "--plot", out)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert out.read_text().startswith("<?xml") and "<svg" in out.read_text()


@pytest.mark.parametrize("args,words", [
    (["-o", "{tmp}/x.pdf"], "expected a picture file ending in .png or .svg"),
    (["-o", "{tmp}/x.png", "--fluents", "volume"], "no numeric fluent volume in the task"),
])
def test_plot_refuses_what_it_cannot_draw(tmp_path, args, words):
    plan = tmp_path / "tank.plan"
    plan.write_text(TANK_PLAN)
    done = casplan("plot", *TANK, plan, *[a.format(tmp=tmp_path) for a in args])
    assert done.returncode == 2 and words in done.stderr and "Traceback" not in done.stderr


def test_missing_matplotlib_is_said_plainly(monkeypatch):
    import importlib.util

    from casplan.plot import figure
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "matplotlib" else real(name, *a))
    with pytest.raises(CasplanError, match=r"pip install 'casplan\[plot\]'"):
        figure.check_format("plan.png")
