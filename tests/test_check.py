"""`casplan check` end to end, through the command line."""
import json

import pytest

from .corpus import BENCHMARKS
from .helpers import casplan

pytestmark = pytest.mark.shared



def test_check_summarises_the_car():
    folder = BENCHMARKS / "car-linear"
    result = casplan("check", folder / "domain.pddl", folder / "p01.pddl", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["processes"] == 1 and data["events"] == 1 and data["actions"] == 3
    assert data["fluents"] == {"static": 2, "discrete": 1, "continuous": 3}
    assert "processes" in data["features"] and "events" in data["features"]


def test_check_prints_a_readable_summary_and_warns_about_tolerated_quirks():
    folder = BENCHMARKS / "generator-linear-enhsp"
    result = casplan("check", folder / "domain.pddl", folder / "p01.pddl")
    assert result.returncode == 0
    assert "processes          2" in result.stdout
    assert "global constraints" in result.stdout
    assert "warning: problem is for domain 'generator_linear_duration_mt'" in result.stderr


def test_check_rejects_a_broken_file_with_location_and_status_2():
    folder = BENCHMARKS / "hasp"
    result = casplan("check", folder / "domain-cost.pddl", folder / "p01.pddl")
    assert result.returncode == 2
    assert "domain-cost.pddl:1:1: error:" in result.stderr
    assert "Traceback" not in result.stderr
