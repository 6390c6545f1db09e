"""Where the time went: plan --stats's table and the profile of plan --json
(casplan/profile.py), on a benchmark problem whose horizons and theory
failures are known: car-linear p02 has its first plan at 4 steps, and the
non-linear theory refutes horizons 1 to 3 with a nogood each, but one."""
from __future__ import annotations

import json

import jsonschema
import pytest

from casplan.profile import PARTS
from casplan.result_json import SCHEMA_FILE

from .corpus import BENCHMARKS
from .helpers import casplan

pytestmark = pytest.mark.shared

CAR = BENCHMARKS / "car-linear" / "domain.pddl", BENCHMARKS / "car-linear" / "p02.pddl"


def test_the_json_profile_adds_up_to_the_run():
    done = casplan("plan", *CAR, "--json", "--threads", "1")
    data = json.loads(done.stdout)
    jsonschema.validate(data, json.loads(SCHEMA_FILE.read_text()))
    profile = data["profile"]
    assert set(profile["seconds"]) == set(PARTS)
    assert sum(profile["seconds"].values()) == pytest.approx(profile["total"])
    assert profile["total"] == data["times"]["total"]
    assert profile["dominant"] == max(PARTS, key=profile["seconds"].get)
    assert (profile["threads"], profile["horizons"], profile["without_plan"]) == (1, 4, 3)
    assert (profile["candidates"], profile["rejected"]) == (1, 0)
    assert profile["checks"] >= 3 and profile["failed"] == 2
    assert profile["peak_mib"] > 10        # clingo and Python alone take more


def test_stats_print_the_table():
    done = casplan("plan", *CAR, "--stats", "--threads", "1")
    assert done.returncode == 0
    table = done.stderr[done.stderr.index("where the time went"):].splitlines()
    rows = [line.split()[1] for line in table[2:]]
    assert rows == [*PARTS, "total"]
    assert "horizons: 4, 3 of them without a plan" in done.stderr
    assert "checks: 3, 2 of them failed (nogoods, 0 of those unproven)" in done.stderr


def test_a_folder_row_from_real_runs(tmp_path):
    from casplan.bench.profiling import COLUMNS, cut_short, row, run
    done = run("car-linear", *CAR, 60, tmp_path, threads=1)
    assert (done.status, done.threads) == ("plan", 1) and done.wall > done.profile["total"]
    cells = [c.strip() for c in row("car-linear", [done]).strip("|").split("|")]
    assert cells[:3] == ["car-linear", "1", "1"]
    shares = [int(c.removesuffix(" %")) for c in cells[4:4 + len(COLUMNS)]]
    assert 97 <= sum(shares) <= 103 and cells[4 + len(COLUMNS)] in COLUMNS
    # a run cut short is read from its progress lines: here they agree with the JSON
    log = (tmp_path / "car-linear-p02-t1.stderr").read_text()
    short = cut_short(log, done.wall)
    assert short["seconds"]["ground"] + short["seconds"]["search"] + short["seconds"]["theory"] \
        == pytest.approx(done.profile["seconds"]["ground"] - done.data["times"]["setup"]
                         + done.profile["seconds"]["search"] + done.profile["seconds"]["theory"],
                         abs=0.01)
    assert (short["without_plan"], short["candidates"], short["failed"]) == (3, 1, 2)
