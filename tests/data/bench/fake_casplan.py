"""A fake `casplan` for the bench tests: `fake_casplan.py plan DOMAIN PROBLEM [options]`.

generator-linear/p01: the valid plan of plans.py (JSON with --json); generator-linear/p02:
no plan within the bound (exit 1); generator-linear/p03: no plan, but the valid plan of
plans.py with --no-symmetry (the disagreement the bench must report); car-linear/p01:
runs past any time limit; anything else: an error (exit 2). It echoes its arguments
on stderr.
"""
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from plans import PLANS, key  # noqa: E402

if sys.argv[1:3] == ["plan", "--help"]:
    print("usage: casplan plan DOMAIN PROBLEM [--steps K | --max-steps K] [--time-limit S] [--no-symmetry] [--json]")
    sys.exit(0)
command, domain, problem, *options = sys.argv[1:]
print("fake casplan:", " ".join(options), file=sys.stderr)
instance = key(problem)
if instance == "generator-linear/p01" or (instance == "generator-linear/p03" and "--no-symmetry" in options):
    text = "".join(f"{float(t):.3f}: ({name})" + (f" [{float(d):.3f}]" if d else "") + "\n"
                   for t, name, d in PLANS[instance])
    print(json.dumps({"plan": text, "stats": {"horizon": 4}}) if "--json" in options else text, end="")
elif instance in ("generator-linear/p02", "generator-linear/p03"):
    print("no plan within 3 steps", file=sys.stderr)
    sys.exit(1)
elif instance == "car-linear/p01":
    time.sleep(600)
else:
    print(f"{problem}:1:1: error: fake casplan knows no such problem", file=sys.stderr)
    sys.exit(2)
