"""Where casplan's time goes, per benchmark folder: one table row each.

    .venv/bin/python bench/profile.py [--limit SECONDS] [--only GLOB] FOLDER ...

Each problem is planned in its own process (`casplan plan --json`, the time
limit given to casplan, its peak memory as the OS measures it). From the JSON,
the row adds up over the folder's problems: the whole wall time; the shares of
grounding (steps, refinements), the ASP search (less the non-linear theory's
checks, which run inside it), those checks, and validation; the horizons
that had no plan, the candidates the validator rejected and what refined the
encoding; and the largest peak memory. The shares say which stage to work on
for that folder (issue 15); they are not comparable across machines.
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys
import tempfile
from pathlib import Path

from casplan.bench.measure import measure
from casplan.bench.session import DEFAULT_CASPLAN, compile_bytecode, own_environment
from casplan.bench.suite import instances

HEADER = ("| folder | solved | wall s | ground | search | theory | validate | other "
          "| no-plan horizons | rejected | expansions / finer / forbidden | theory checks (failed) "
          "| peak MiB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def profile(domain: Path, problem: Path, limit: float, logs: Path) -> dict:
    """One run: its JSON result (or what is known without it), wall time and memory."""
    command = (f"{DEFAULT_CASPLAN} plan {shlex.quote(str(domain))} {shlex.quote(str(problem))} "
               f"--json --time-limit {limit:g}")
    out, err = logs / f"{problem.stem}.json", logs / f"{problem.stem}.stderr"
    m = measure(command, out, err, limit + 15, env=own_environment())
    try:
        data = json.loads(out.read_text())
    except ValueError:
        data = {"status": "error", "progress": [], "times": {}, "refinements": {}}
    data["wall"], data["rss"] = m.wall, m.max_rss / 2**20
    return data


def row(folder: str, runs: list[dict]) -> str:
    wall = sum(r["wall"] for r in runs)
    ground = sum(p["ground"] for r in runs for p in r["progress"])
    solve = sum(p["solve"] for r in runs for p in r["progress"])
    theory = sum(r["progress"][-1].get("z3 time", 0.0) for r in runs if r["progress"])
    validate = sum(r["times"].get("validate", 0.0) for r in runs)
    other = wall - ground - solve - validate
    share = lambda x: f"{100 * x / wall:.0f} %" if wall else "-"
    horizons = sum(p["outcome"] == "no plan" for r in runs for p in r["progress"])
    rejected = sum(p["outcome"].startswith("rejected") for r in runs for p in r["progress"])
    refined = [sum(r["refinements"].get(k, 0) for r in runs) for k in ("checkpoint", "discretise", "forbid")]
    checks = sum(r["progress"][-1].get("z3 checks", 0) for r in runs if r["progress"])
    failed = sum(r["progress"][-1].get("z3 nogoods", 0) for r in runs if r["progress"])
    solved = sum(r["status"] == "plan" for r in runs)
    return (f"| {folder} | {solved}/{len(runs)} | {wall:.1f} | {share(ground)} | {share(solve - theory)} "
            f"| {share(theory)} | {share(validate)} | {share(other)} | {horizons} | {rejected} "
            f"| {' / '.join(map(str, refined))} | {checks} ({failed}) "
            f"| {max(r['rss'] for r in runs):.0f} |")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--limit", type=float, default=60.0, help="casplan's --time-limit per problem")
    parser.add_argument("--only", help="only the problems whose name matches this glob")
    args = parser.parse_args()
    compile_bytecode()
    print(HEADER)
    with tempfile.TemporaryDirectory() as logs:
        for folder in args.folders:
            runs = []
            for instance in instances([folder], args.only):
                runs.append(profile(instance.domain, instance.problem, args.limit, Path(logs)))
                print(f"{folder}/{instance.name}: {runs[-1]['status']} {runs[-1]['wall']:.1f} s",
                      file=sys.stderr)
            print(row(folder, runs), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
