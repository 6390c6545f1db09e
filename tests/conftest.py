"""Tests marked ``shared`` read the benchmark suite beside the checkout
(tests/corpus.py says where); without it they are skipped with that reason, and
the rest of the suite runs on the project's own files in tests/data and examples/."""
import pytest

from tests.corpus import BENCHMARKS


def pytest_collection_modifyitems(config, items):
    if BENCHMARKS.is_dir():
        return
    skip = pytest.mark.skip(reason=f"needs the benchmark suite at {BENCHMARKS}, which is absent")
    for item in items:
        if item.get_closest_marker("shared") is not None:
            item.add_marker(skip)
