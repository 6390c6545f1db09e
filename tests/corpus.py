"""Where the shared benchmark data lives, for the tests (CI puts shared/ beside the checkout)."""
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
BENCHMARKS = SHARED / "benchmarks"
SCALED = SHARED / "scaled"
VALIDATION = SHARED / "validation"


def problem_pairs():
    """Every (domain, problem) pair of benchmarks/ and scaled/: each pNN.pddl with
    its folder's domain.pddl, and with every domain-<variant>.pddl beside it."""
    for root in (BENCHMARKS, SCALED):
        for folder in sorted(p for p in root.iterdir() if p.is_dir()):
            problems = sorted(folder.glob("p*.pddl"))
            for domain in sorted(folder.glob("domain*.pddl")):
                for problem in problems:
                    yield domain, problem
