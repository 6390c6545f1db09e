"""Planning time against the number of tanks on tight generator instances
(issue 15, item 4: growth you can show).

    nice .venv/bin/python bench/tight_growth.py [--out bench/results/tight]
        [--sizes 10,15,20,25,30,35,40] [--seed 15] [--time-limit 60]

Writes the instances of bench/tight_generator.py to OUT/instances (not
committed: the same sizes and seed give the same files), plans them and
../shared/scaled-tight/generator-linear with `casplan bench` (one run at a time,
every plan validated, every "no plan" confirmed without symmetry breaking; its
CSV, report and logs go to OUT/bench), and from its runs writes OUT/growth.tsv
(one line per instance), OUT/growth.png (wall time against the number of tanks,
with SMTPlan+'s published times where known) and OUT/README.md (the table).
SMTPlan+ was measured on ../shared/scaled/generator-linear, whose capacities
leave room for every refuel at once; no SMTPlan+ times on tight instances are
published.
"""
from __future__ import annotations

import argparse
import csv
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from casplan.commands import cores

import tight_generator

SHARED = Path(__file__).resolve().parents[2] / "shared"
TIGHT = SHARED / "scaled-tight" / "generator-linear"
SMTPLAN = SHARED / "scaled" / "smtplan-results.tsv"
FAMILY = "generator-linear-tight"       # the folder of the generated instances
TARGET = 10.0                           # seconds, issue 15's acceptance
COLUMNS = ("set", "instance", "tanks", "fuel", "capacity", "tanks_needed", "status", "verdict",
           "wall_s", "memory_MB", "horizon", "plan_length")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "tight")
    parser.add_argument("--sizes", default="10,15,20,25,30,35,40", help="tank counts (comma-separated)")
    parser.add_argument("--seed", type=int, default=15)
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    folder = args.out / "instances" / FAMILY
    tight_generator.write(folder, sizes, args.seed)
    load = [os.getloadavg()[0]]
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    bench = args.out / "bench"
    subprocess.run([sys.executable, "-m", "casplan", "bench", "--jobs", "1", "--time-limit",
                    str(args.time_limit), "--out", str(bench), str(folder), str(TIGHT)], check=False)
    load.append(os.getloadavg()[0])
    rows = _rows(bench / "runs.csv", {FAMILY: folder, TIGHT.name: TIGHT})
    with open(args.out / "growth.tsv", "w") as f:
        f.write("\t".join(COLUMNS) + "\n")
        f.writelines("\t".join(str(r[c]) for c in COLUMNS) + "\n" for r in rows)
    smtplan = _smtplan()
    _plot(rows, smtplan, args.time_limit, args.out / "growth.png")
    _readme(rows, smtplan, args, started, load, args.out / "README.md")
    return 0 if all(r["verdict"] == "valid" for r in rows) else 1


def _parameters(problem: Path) -> dict[str, str]:
    """The ``key=value`` parameters of the ``;;`` line that opens a generated problem."""
    first = problem.read_text().splitlines()[0]
    return dict(re.findall(r"(\w+)=(\d+)", first))


def _rows(runs: Path, folders: dict[str, Path]) -> list[dict]:
    rows = []
    with open(runs, newline="") as f:
        for run in csv.DictReader(f):
            if run["planner"] != "casplan" or run["family"] not in folders:
                continue
            params = _parameters(folders[run["family"]] / f"{run['instance']}.pddl")
            rows.append({"set": "generated" if run["family"] == FAMILY else "scaled-tight",
                         "instance": run["instance"], **{k: params.get(k, "") for k in COLUMNS[2:6]},
                         "status": run["status"], "verdict": run["verdict"] or "-",
                         "wall_s": run["wall"], "memory_MB": run["memory"],
                         "horizon": run["horizon"] or "-", "plan_length": run["plan_length"] or "-"})
    return sorted(rows, key=lambda r: (r["set"], int(r["tanks"])))


def _smtplan() -> list[tuple[int, str, float]]:
    """(tanks, status, wall seconds) of SMTPlan+ on the roomy generator-linear instances."""
    if not SMTPLAN.exists():
        return []
    with open(SMTPLAN, newline="") as f:
        return [(int(r["instance"][1:]), r["status"].split("(")[0], float(r["wall_s"]))
                for r in csv.DictReader(f, delimiter="\t") if r["family"] == "generator-linear"]


def _plot(rows: list[dict], smtplan: list, limit: float, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import pyplot
    figure, axes = pyplot.subplots(figsize=(7, 4.5))
    for name, marker in (("generated", "o"), ("scaled-tight", "s")):
        mine = [r for r in rows if r["set"] == name]
        solved = [(int(r["tanks"]), float(r["wall_s"])) for r in mine if r["verdict"] == "valid"]
        failed = [int(r["tanks"]) for r in mine if r["verdict"] != "valid"]
        if solved:
            axes.plot(*zip(*solved), marker=marker, label=f"casplan, {name} (tight)")
        if failed:
            axes.plot(failed, [limit] * len(failed), "rx", markersize=9, label=f"casplan, {name}: no plan by {limit:g} s")
    if smtplan:
        solved = [(n, t) for n, s, t in smtplan if s == "solved"]
        failed = [(n, s) for n, s, t in smtplan if s != "solved"]
        axes.plot(*zip(*solved), "^--", color="grey", label="SMTPlan+ (published), roomy ../shared/scaled")
        axes.plot([n for n, _ in failed], [120.0] * len(failed), "v", color="grey",
                  label="SMTPlan+: timeout (120 s) or out of memory")
    axes.axhline(TARGET, color="green", linestyle=":", label=f"target {TARGET:g} s")
    axes.set_yscale("log")
    axes.set_xlabel("tanks (N)")
    axes.set_ylabel("wall time, whole process (s)")
    axes.set_title("generator-linear: planning time against N")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=7, loc="upper left")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    pyplot.close(figure)


def _readme(rows: list[dict], smtplan: list, args, started: str, load: list[float], path: Path) -> None:
    smt = {n: (f"{t:.2f}" if s == "solved" else s) for n, s, t in smtplan}
    threads = cores()       # casplan bench --jobs 1 gives its one run every core
    lines = ["# Growth on tight generator instances (issue 15, item 4)", "",
             f"Made by `nice .venv/bin/python bench/tight_growth.py --sizes {args.sizes} --seed {args.seed} "
             f"--time-limit {args.time_limit:g}` on {started}, one run at a time, on a {threads}-core machine "
             f"(load average {load[0]:.1f} at the start, {load[1]:.1f} at the end), with "
             f"`--threads {threads}` (`casplan bench --jobs 1` gives each run every core): "
             "wall times of whole `casplan plan` processes, start-up included. Each plan was validated by "
             "`casplan bench`'s separate validation step (verdict). `growth.tsv` holds the table, "
             "`growth.png` the plot, `bench/` the bench's own report, CSV and logs.", "",
             "SMTPlan+'s times are the published ones (../shared/peers/RESULTS.md) on "
             "../shared/scaled/generator-linear, whose capacity lets every tank refuel at once "
             "(3 happenings); none are published on tight instances, where the refuels must be spread out.", "",
             "| set | instance | N | fuel | capacity | tanks needed | verdict (or status) | wall s | steps | SMTPlan+ roomy N, s |",
             "|---|---|---:|---:|---:|---:|---|---:|---:|---|"]
    for r in rows:
        lines.append(f"| {r['set']} | {r['instance']} | {r['tanks']} | {r['fuel']} | {r['capacity']} | "
                     f"{r['tanks_needed']} | {r['verdict'] if r['verdict'] != '-' else r['status']} | {r['wall_s']} | {r['horizon']} | "
                     f"{smt.get(int(r['tanks']), '')} |")
    worst = max((float(r["wall_s"]) for r in rows), default=0.0)
    lines += ["", f"Solved and valid: {sum(r['verdict'] == 'valid' for r in rows)}/{len(rows)}; "
              f"slowest {worst:g} s (target: each under {TARGET:g} s).", ""]
    path.write_text("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
