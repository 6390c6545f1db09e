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


# Pairs that are really broken upstream: (folder, domain file, problems or None for all,
# words of the error).
BROKEN = [
    ("hasp", "domain-cost.pddl", None, "expected '(define ...)' at the start of the file, found 'qq'"),
    ("car-nyx", "domain.pddl", ["p12.pddl"],
     "PDDL3 trajectory constraints (:constraints) are not supported"),
]


def expected_failure(domain, problem):
    """The words of the error a broken pair must fail with, or None for a good pair."""
    for folder, domain_name, problems, words in BROKEN:
        if (domain.parent.name == folder and domain.parent.parent == BENCHMARKS
                and domain.name == domain_name and (problems is None or problem.name in problems)):
            return words
    return None
