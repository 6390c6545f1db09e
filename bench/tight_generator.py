"""Tight generator-linear instances for N tanks: the growth study of issue 15.

    .venv/bin/python bench/tight_generator.py OUT [--sizes 10,15,...] [--seed S]

Writes OUT/domain.pddl (the benchmark's generator-linear domain) and one
OUT/pNN.pddl per N, in the shape of ../shared/scaled-tight/generator-linear:
the generator runs 1000 s and burns 1 unit/s, each tank refuels 10 s at +2/s
(20 units), the initial fuel leaves 0-3 spare tanks plus a remainder below one
tank, and the capacity is the initial fuel plus 30..120, so at most a few
refuels fit before the generator has burnt some fuel and the refuels must be
spread over the run. Every instance is solvable: one refuel at a time while the
generator runs adds a net 10 units per refuel, and the capacity leaves room for
at least one. The output is deterministic for a seed, so the instances need not
be committed; bench/tight_growth.py plans them and plots time against N.
"""
from __future__ import annotations

import argparse
import random
import shutil
import sys
from pathlib import Path

DOMAIN = Path(__file__).resolve().parents[2] / "shared" / "benchmarks" / "generator-linear" / "domain.pddl"
RUN = 1000          # fuel the generator burns
PER_TANK = 20       # fuel one refuel adds


def instance(tanks: int, rng: random.Random) -> tuple[str, dict[str, int]]:
    """The problem text for ``tanks`` tanks and its parameters."""
    spare = rng.randint(0, min(3, tanks - 1))
    fuel = max(0, RUN - PER_TANK * (tanks - spare)) + rng.randint(0, PER_TANK - 1)
    capacity = fuel + rng.randint(30, 120)
    needed = -(-(RUN - fuel) // PER_TANK)
    params = {"tanks": tanks, "fuel": fuel, "capacity": capacity, "tanks_needed": needed}
    names = " ".join(f"tank{i}" for i in range(1, tanks + 1))
    available = "\n".join(f"\t\t(available tank{i})" for i in range(1, tanks + 1))
    header = " ".join(f"{k}={v}" for k, v in params.items())
    text = (f";; generator-linear tight: {header}; written by bench/tight_generator.py\n"
            f"(define (problem run-generator-tight-{tanks})\n"
            f"    (:domain generator_linear)\n"
            f"    (:objects gen - generator {names} - tank)\n"
            f"    (:init (= (fuelLevel gen) {fuel})\n"
            f"\t\t(= (capacity gen) {capacity})\n{available})\n"
            f"    (:goal (generator-ran)))\n")
    return text, params


def write(out: Path, sizes: list[int], seed: int) -> list[dict[str, int]]:
    """OUT/domain.pddl and OUT/pNN.pddl for each size; their parameters, in order.
    The draws follow the sizes in order: the same sizes and seed, the same files."""
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(DOMAIN, out / "domain.pddl")
    rng = random.Random(seed)
    written = []
    for tanks in sizes:
        text, params = instance(tanks, rng)
        (out / f"p{tanks:02d}.pddl").write_text(text)
        written.append(params)
    return written


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--sizes", default="10,12,15,18,20,22,25,28,30,32,35,38,40",
                        help="tank counts, comma-separated (default: 10 to 40)")
    parser.add_argument("--seed", type=int, default=15)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    if any(n < 1 for n in sizes):
        parser.error("--sizes: every tank count must be at least 1")
    for params in write(args.out, sizes, args.seed):
        print(f"p{params['tanks']:02d}: " + " ".join(f"{k}={v}" for k, v in params.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
