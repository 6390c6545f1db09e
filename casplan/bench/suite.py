"""Which instances a session runs: benchmark folders of ``domain.pddl`` plus ``pNN.pddl``.

A folder is named by a path or by its name under ``../shared/benchmarks`` beside
the project, so that ``casplan bench car-linear`` works from the checkout.
"""
from __future__ import annotations

import fnmatch
import re
from pathlib import Path

from ..errors import CasplanError
from ..record import record

PACKAGE_ROOT = Path(__file__).resolve().parents[2]     # the directory holding casplan/
BENCHMARKS = PACKAGE_ROOT.parent / "shared" / "benchmarks"


@record(frozen=True)
class Instance:
    family: str        # the folder's name: one table of the report
    name: str          # 'p03'
    index: int         # position in the folder, 0-based: scheduling goes breadth-first by it
    domain: Path
    problem: Path

    @property
    def label(self) -> str:
        return f"{self.family}/{self.name}"


def resolve_folder(name: str) -> Path:
    """A folder given as a path, or by its name under the shared benchmarks."""
    for candidate in (Path(name), BENCHMARKS / name):
        if candidate.is_dir():
            return candidate
    raise CasplanError(f"no benchmark folder '{name}' (neither a directory nor a folder of {BENCHMARKS})")


def _natural(path: Path) -> list:
    """p2 before p10: numbers compare as numbers."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.stem)]


def instances(folders: list[str], only: str | None = None) -> list[Instance]:
    """The problems of every folder, in natural order; ``only`` is a glob on the problem name."""
    found: list[Instance] = []
    for name in folders:
        folder = resolve_folder(name)
        domain = folder / "domain.pddl"
        if not domain.is_file():
            raise CasplanError("benchmark folder has no domain.pddl", str(folder))
        problems = sorted(folder.glob("p*.pddl"), key=_natural)
        if only:
            problems = [p for p in problems if fnmatch.fnmatch(p.stem, only)]
        if not problems:
            raise CasplanError("benchmark folder has no problem p*.pddl" + (f" matching '{only}'" if only else ""),
                               str(folder))
        if any(i.family == folder.name for i in found):
            raise CasplanError(f"two benchmark folders are named '{folder.name}'", str(folder))
        found += [Instance(folder.name, p.stem, k, domain, p) for k, p in enumerate(problems)]
    return found
