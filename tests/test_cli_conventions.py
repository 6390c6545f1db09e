"""The command line as planning tools call it: --version, the IPC's
`plan DOMAIN PROBLEM PLANFILE`, -q, and the --json format against its JSON Schema
(on the project's own tank fixture: no benchmark suite needed)."""
import json
import subprocess
import sys
from fractions import Fraction
from importlib.metadata import version
from pathlib import Path

import jsonschema

import casplan
from casplan.plan import decimal
from casplan.result_json import SCHEMA_FILE
from tests.helpers import casplan as casplan_run

DATA = Path(__file__).parent / "data" / "tank"
TANK = DATA / "domain.pddl", DATA / "problem.pddl"


def test_version_is_the_installed_one():
    done = casplan_run("--version")
    assert done.returncode == 0
    assert done.stdout.strip() == f"casplan {casplan.__version__}" == f"casplan {version('casplan')}"


def test_planfile_as_the_ipc_gives_it(tmp_path):
    out = tmp_path / "tank.plan"
    done = casplan_run("plan", *TANK, "-q", out)      # positionals after an option too
    assert done.returncode == 0 and done.stderr == ""  # -q: no progress lines
    assert out.read_text() == done.stdout and "(close-valve)" in done.stdout
    assert casplan_run("validate", *TANK, out).stdout.startswith("Plan valid")
    loud = casplan_run("plan", *TANK)
    assert "casplan: 4 steps:" in loud.stderr


def test_planfile_and_output_together_are_refused(tmp_path):
    done = casplan_run("plan", *TANK, tmp_path / "a.plan", "-o", tmp_path / "b.plan")
    assert done.returncode == 2 and "given twice" in done.stderr
    assert "Traceback" not in done.stderr and not any(tmp_path.iterdir())


def schema():
    return json.loads(SCHEMA_FILE.read_text())


def test_json_with_a_plan_follows_the_schema(tmp_path):
    # one solver thread: several race, and may print another valid plan than this one
    done = casplan_run("plan", *TANK, "--json", "--threads", "1")
    data = json.loads(done.stdout)
    jsonschema.validate(data, schema())
    assert data["format"] == {"name": "casplan-plan-result", "version": 1}
    assert data["casplan_version"] == casplan.__version__ and data["semantics"] == "val"
    assert data["files"] == {"domain": str(TANK[0]), "problem": str(TANK[1])}
    assert data["status"] == "plan" and data["horizon"] == 4
    assert [(s["time"], s["action"], s["arguments"], s["duration"]) for s in data["plan"]] == [
        ("0", "open-valve", [], None), ("2", "stir", [], "2"), ("4", "close-valve", [], None)]
    for step in data["plan"]:
        assert Fraction(step["time"]) == Fraction(step["time_exact"])
    assert data["makespan"] == {"decimal": "4", "exact": "4"}
    assert data["metric"] == {"direction": "minimize", "expression": "(total-time)", "value": 4.0}
    plan = tmp_path / "tank.plan"
    plan.write_text(data["text"])
    assert casplan_run("validate", *TANK, plan).stdout.startswith("Plan valid")


def test_json_of_a_metric_that_overflows_follows_the_schema(tmp_path):
    problem = tmp_path / "problem.pddl"
    problem.write_text(TANK[1].read_text().replace("(:metric minimize (total-time))",
                                                   "(:metric minimize (* 1e308 (total-time)))"))
    done = casplan_run("plan", TANK[0], problem, "--json", "--threads", "1")
    data = json.loads(done.stdout)
    jsonschema.validate(data, schema())
    assert data["status"] == "plan" and data["metric"]["value"] == "inf"    # JSON has no inf


def test_json_without_a_plan_follows_the_schema():
    done = casplan_run("plan", *TANK, "--steps", "2", "--json")
    assert done.returncode == 1
    data = json.loads(done.stdout)
    jsonschema.validate(data, schema())
    assert data["status"] == "bound" and data["plan"] is None and data["horizon"] == 2
    assert data["makespan"] is None and data["metric"]["value"] is None


def test_decimals_are_exact_or_rounded_to_twelve_digits():
    assert [decimal(Fraction(x)) for x in ("0", "5/2", "-1/8", "1000")] == ["0", "2.5", "-0.125", "1000"]
    assert decimal(Fraction(1, 3)) == "0.333333333333"


def test_importing_the_command_line_changes_nothing_for_its_importer():
    """The collector's threshold and argparse's translations are set by the
    ``casplan`` process's entry point only, not by ``import casplan.cli``."""
    done = subprocess.run([sys.executable, "-c", "import argparse, gc; before = "
                           "(gc.get_threshold(), argparse._); import casplan.cli; "
                           "print(before == (gc.get_threshold(), argparse._))"],
                          capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "True"
