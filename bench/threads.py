"""One solver thread against two, in one run, per benchmark folder.

    .venv/bin/python bench/threads.py [--limit SECONDS] [--problems N] [--out DIR]
        [--profile FILE.md] [--exact FOLDER]... [--logs DIR [--resume]] FOLDER ...

Each problem is planned twice, `casplan plan --threads 1` and `--threads 2`,
one process at a time and next to each other (the order alternating from one
problem to the next), so that the load of the machine falls on both alike.
Every printed plan is checked again by `casplan validate` from its text. DIR
gets `threads.tsv` (one line per run) and `threads.md` (per folder: solved
counts and total wall time of each, and their ratio, a run that reached the
limit counted with its wall time). With --profile, the one-thread runs also
give bench/profile.py's table (casplan/bench/profiling.py).
"""
from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from casplan.bench.profiling import Run, load, row, run, write_table
from casplan.bench.session import DEFAULT_CASPLAN, compile_bytecode, own_environment
from casplan.bench.suite import instances

THREADS = (1, 2)


def valid(domain: Path, problem: Path, r: Run, logs: Path, semantics: str) -> str:
    """'yes' / 'no' for a printed plan (casplan validate on its text), '-' without one."""
    text = r.data.get("text")
    if r.status != "plan" or text is None:
        return "-"
    plan = logs / f"{r.folder}-{r.problem}-t{r.threads}.plan"
    plan.write_text(text)
    done = subprocess.run(f"{DEFAULT_CASPLAN} validate {shlex.quote(str(domain))} "
                          f"{shlex.quote(str(problem))} {shlex.quote(str(plan))} --semantics {semantics}",
                          shell=True,
                          capture_output=True, text=True, env=own_environment(), timeout=300)
    return "yes" if done.stdout.startswith("Plan valid") else "no"


def _measured(tsv: Path) -> dict[tuple[str, ...], tuple[str, ...]]:
    """The runs of an earlier threads.tsv: (folder, problem, threads, semantics) ->
    (status, wall, valid, peak memory)."""
    if not tsv.exists():
        return {}
    rows = [line.split("\t") for line in tsv.read_text().splitlines()[1:]]
    return {(f, p, t, sem): (status, wall, v, peak) for f, p, t, sem, status, wall, _, v, peak in rows}


def summary(folder: str, runs: list[tuple[Run, str]]) -> str:
    """The folder's line of the markdown table."""
    cells = [folder, str(len(runs) // len(THREADS))]
    walls, reached = {}, []
    for threads in THREADS:
        mine = [(r, v) for r, v in runs if r.threads == threads]
        walls[threads] = sum(r.wall for r, _ in mine)
        solved = sum(r.status == "plan" for r, _ in mine)
        invalid = sum(v == "no" for _, v in mine)
        cells += [f"{solved}" + (f" ({invalid} INVALID)" if invalid else ""), f"{walls[threads]:.1f}"]
        reached.append(sum(int(r.data.get("horizon") or 0) for r, _ in mine if r.status != "plan"))
    ratio = walls[2] / walls[1] if walls[1] else float("nan")
    return "| " + " | ".join(cells) + f" | {ratio:.2f} | {reached[0]} / {reached[1]} |"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--limit", type=float, default=60.0, help="casplan's --time-limit per run")
    parser.add_argument("--problems", type=int, default=2, help="the first N problems of each folder")
    parser.add_argument("--out", type=Path, default=Path("bench/results/threads"))
    parser.add_argument("--profile", type=Path, help="write the one-thread runs' profile table here")
    parser.add_argument("--exact", action="append", default=[], metavar="FOLDER",
                        help="plan (and validate) this folder under --semantics exact (repeatable)")
    parser.add_argument("--resume", action="store_true",
                        help="take the runs that DIR/threads.tsv lists from there (and --logs), "
                             "run the others")
    parser.add_argument("--logs", type=Path, help="keep each run's JSON and stderr in this folder")
    args = parser.parse_args()
    compile_bytecode()
    args.out.mkdir(parents=True, exist_ok=True)
    header = ("| folder | problems | solved, 1 thread | wall s, 1 thread | solved, 2 threads "
              "| wall s, 2 threads | ratio 2/1 | horizons reached unsolved, 1 / 2 |\n"
              "|---|---|---|---|---|---|---|---|")
    lines, profiles, everything = [], [], []
    tsv = ["folder\tproblem\tthreads\tsemantics\tstatus\twall_s\thorizon\tvalid\tpeak_mib"]
    done = _measured(args.out / "threads.tsv") if args.resume else {}
    with tempfile.TemporaryDirectory() as scratch:
        logs = args.logs or Path(scratch)
        logs.mkdir(parents=True, exist_ok=True)
        for path in args.folders:
            folder, runs = Path(path).name, []
            for k, instance in enumerate(instances([path])[:args.problems]):
                for threads in THREADS if k % 2 == 0 else reversed(THREADS):
                    semantics = "exact" if folder in args.exact else "val"
                    key = (folder, instance.name, str(threads), semantics)
                    if key in done:
                        status, wall, v, peak = done[key]
                        r = load(folder, instance.name, threads, logs, float(wall), float(peak),
                                 status == "killed")
                    else:
                        r = run(folder, instance.domain, instance.problem, args.limit,
                                logs, threads, f"--semantics {semantics}")
                        v = valid(instance.domain, instance.problem, r, logs, semantics)
                    runs.append((r, v))
                    tsv.append(f"{folder}\t{r.problem}\t{threads}\t{semantics}\t{r.status}\t"
                               f"{r.wall:.3f}\t{r.data.get('horizon', '')}\t{v}\t{r.peak_mib:.0f}")
                    print(f"{folder}/{r.problem} threads {threads}: {r.status} {r.wall:.1f} s "
                          f"valid {v}", file=sys.stderr, flush=True)
            everything += runs
            lines.append(summary(folder, runs))
            profiles.append(row(folder, [r for r, _ in runs if r.threads == 1]))
            print(lines[-1], flush=True)
            # written after every folder: a run cut short keeps what it measured
            (args.out / "threads.tsv").write_text("\n".join(tsv) + "\n")
    total = summary("all", everything)
    when = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    command = f"bench/threads.py {' '.join(sys.argv[1:])}"
    (args.out / "threads.md").write_text(
        f"# One solver thread against two\n\n`{command}`, {when}.\n\n{header}\n"
        + "\n".join(lines) + f"\n{total.replace('| all |', '| **all** |')}\n\n"
        "Wall time per process as the OS measures it (start-up included), a run that "
        "reached the limit counted with its wall time; `ratio 2/1`: total wall time with two "
        "threads over that with one (below 1: two threads are faster); `horizons reached "
        "unsolved`: the horizons that the runs without a plan had reached, summed (where both "
        "reach the limit, the deeper search went further). Every printed plan was "
        "checked again by `casplan validate` from its text (INVALID would say if not). "
        "One run per configuration and problem: `threads.tsv`.\n")
    if args.profile:
        write_table(args.profile, "Where the time goes (one solver thread)",
                    f"The one-thread runs of `{command}`", profiles)
    return 0


if __name__ == "__main__":
    sys.exit(main())
