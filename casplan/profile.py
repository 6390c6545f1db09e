"""Where a planning run's time went: the table of ``plan --stats``, the
``profile`` of ``plan --json``, and what bench/profile.py adds up per folder
(issue 15: which stage to work on).

The parts are wall time, and add up to the run's total: reading the task
(parsing and grounding the PDDL), encoding it, grounding the program (the base
part, each step, each refinement), the ASP search, the non-linear theory's
checks (which run inside the search), validating candidates, and the rest
(start-up is not in it: the CLI's clock starts once the modules are loaded;
the search that explains a "no plan" is in it). With several solver threads
the theory's checks run beside the search, and their time, summed over the
threads, is not a part of the wall time: the search's time includes it.
"""
from __future__ import annotations

from .record import record

PARTS = ("read", "encode", "ground", "search", "theory", "validate", "other")


@record
class Profile:
    seconds: dict[str, float]      # part -> wall seconds (see the module's text)
    total: float
    threads: int
    horizons: int                  # horizons searched
    without_plan: int              # of them, those whose search ended without a plan
    candidates: int                # answer sets decoded and validated
    rejected: int                  # of them, those the validator (or printing) refused
    refinements: dict[str, int]    # kind -> how many
    checks: int                    # the non-linear theory's checks of total assignments
    failed: int                    # of them, those that ended in a nogood
    unproven: int                  # of those, the nogoods kept for one search only (not
                                   # proven: a numerical failure, Z3 undecided; or discretised)
    theory_threads: float          # the theory's time summed over the threads
    choices: int
    conflicts: int
    peak_mib: float                # the process's peak resident memory

    def dominant(self) -> str:
        return max(PARTS, key=lambda part: self.seconds[part])

    def json(self) -> dict:
        fields = ("total", "threads", "horizons", "without_plan", "candidates", "rejected",
                  "refinements", "checks", "failed", "unproven", "theory_threads", "choices",
                  "conflicts", "peak_mib")
        return {"seconds": self.seconds, "dominant": self.dominant(),
                **{name: getattr(self, name) for name in fields}}

    def table(self) -> list[str]:
        """The profile as lines of a table."""
        def share(seconds: float) -> str:
            return f"{100 * seconds / self.total:3.0f} %" if self.total > 0 else "  - %"
        refined = ", ".join(f"{n} {kind}" for kind, n in self.refinements.items() if n) or "none"
        notes = {
            "read": "parsing and grounding the PDDL",
            "ground": f"horizons: {self.horizons}, {self.without_plan} of them without a plan; "
                      f"refinements: {refined}",
            "search": f"{self.choices} choices, {self.conflicts} conflicts"
                      + (f", with the theory's checks ({self.theory_threads:.3f} s over "
                         f"{self.threads} threads)" if self.threads > 1 and self.checks else ""),
            "theory": f"checks: {self.checks}, {self.failed} of them failed (nogoods, "
                      f"{self.unproven} of those unproven)",
            "validate": f"candidates: {self.candidates}, {self.rejected} of them rejected",
        }
        lines = [f"where the time went ({self.threads} solver thread{'s' * (self.threads > 1)}):",
                 f"  {'part':<9} {'seconds':>8} {'share':>6}"]
        for part in PARTS:
            if part == "theory" and self.threads > 1:
                lines.append(f"  {part:<9} {'-':>8} {'-':>6}  {notes[part]}, in the search")
                continue
            lines.append(f"  {part:<9} {self.seconds[part]:8.3f} {share(self.seconds[part]):>6}  "
                         f"{notes.get(part, '')}".rstrip())
        lines.append(f"  {'total':<9} {self.total:8.3f} {share(self.total):>6}  peak memory "
                     f"{self.peak_mib:.0f} MiB; dominant: {self.dominant()}")
        return lines


def profile(result, times: dict[str, float], threads: int) -> Profile:
    """The profile of a planner Result, with the CLI's ``times`` (parse+ground,
    the planner's own, total) and the number of solver ``threads``."""
    progress = result.progress
    last = progress[-1].stats if progress else {}
    theory = float(last.get("z3 time", 0.0))
    solve = sum(p.solve_time for p in progress)
    seconds = {"read": times.get("parse+ground", 0.0), "encode": times.get("encode", 0.0),
               "ground": times.get("setup", 0.0) + sum(p.ground_time for p in progress),
               "search": solve - theory if threads == 1 else solve,
               "theory": theory if threads == 1 else 0.0,
               "validate": times.get("validate", 0.0)}
    total = times.get("total", sum(seconds.values()))
    seconds["other"] = max(0.0, total - sum(seconds.values()))
    outcomes = [p.outcome for p in progress]
    refused = sum(o.startswith(("rejected", "has no room")) for o in outcomes)
    return Profile(seconds=seconds, total=total, threads=threads,
                   horizons=len({p.steps for p in progress}),
                   without_plan=sum(o in ("no plan", "timeout") for o in outcomes),
                   candidates=refused + outcomes.count("plan"), rejected=refused,
                   refinements=dict(result.refinements), checks=int(last.get("z3 checks", 0)),
                   failed=int(last.get("z3 nogoods", 0)),
                   unproven=int(last.get("z3 temporary nogoods", 0)), theory_threads=theory,
                   choices=sum(int(p.stats.get("choices", 0)) for p in progress),
                   conflicts=sum(int(p.stats.get("conflicts", 0)) for p in progress),
                   peak_mib=peak_memory_mib())


def peak_memory_mib() -> float:
    """This process's peak resident memory (Linux counts ``ru_maxrss`` in KiB)."""
    import resource
    import sys
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / (2**20 if sys.platform == "darwin" else 2**10)
