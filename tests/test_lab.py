"""The Downward Lab experiment (bench/lab_experiment.py) against `casplan bench`:
the same runs, so the same problems solved with a validated plan."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("lab", reason="Downward Lab is not installed (pip install 'casplan[lab]')")

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ["generator-linear", "generator-events"]      # plans, and no plan within 40 steps
ONLY = "p0[12]"


@pytest.mark.slow
@pytest.mark.shared
def test_lab_report_lists_what_casplan_bench_solves(tmp_path):
    experiment = tmp_path / "exp"
    subprocess.run([sys.executable, ROOT / "bench" / "lab_experiment.py", "--folders", *FOLDERS,
                    "--only", ONLY, "--path", experiment, "--jobs", "1", "--all"],
                   check=True, capture_output=True, timeout=900)
    runs = json.loads((tmp_path / "exp-eval" / "properties").read_text()).values()
    lab = {(r["domain"], r["problem"]): (r["status"], r["coverage"]) for r in runs}
    assert (tmp_path / "exp-eval" / "report.html").stat().st_size > 0
    subprocess.run([sys.executable, "-m", "casplan", "bench", *FOLDERS, "--only", ONLY,
                    "--out", tmp_path / "bench", "--jobs", "1", "--brief"],
                   check=True, capture_output=True, timeout=900)
    with open(tmp_path / "bench" / "runs.csv", newline="") as file:
        bench = {(r["family"], r["instance"]): (r["status"], int(r["verdict"] == "valid"))
                 for r in csv.DictReader(file)}
    assert lab == bench
    assert {status for status, _ in lab.values()} == {"solved", "unsolved"}
