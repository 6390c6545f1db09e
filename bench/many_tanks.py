"""Write a generator-linear problem with N tanks to stdout, for the limits of
issue 19: `casplan check` must stay fast and `plan --time-limit` must hold
however many objects a problem has (the mutex facts once grew as N squared).

    python bench/many_tanks.py 1000 > /tmp/tanks1000.pddl
    casplan check ../shared/benchmarks/generator-linear/domain.pddl /tmp/tanks1000.pddl

The fuel starts at 980 of 1000, so one refuel of the N tanks is needed.
"""
from __future__ import annotations

import argparse


def problem(tanks: int, fuel: int = 980) -> str:
    """The problem text: generator ``gen``, tanks ``tank1`` .. ``tankN``."""
    names = " ".join(f"tank{i}" for i in range(1, tanks + 1))
    available = "\n".join(f"    (available tank{i})" for i in range(1, tanks + 1))
    return (f"(define (problem run-generator-{tanks})\n  (:domain generator_linear)\n"
            f"  (:objects gen - generator {names} - tank)\n"
            f"  (:init (= (fuelLevel gen) {fuel}) (= (capacity gen) 1000)\n{available})\n"
            f"  (:goal (generator-ran)))\n")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tanks", type=int, help="number of tanks")
    parser.add_argument("--fuel", type=int, default=980, help="initial fuel (default 980)")
    args = parser.parse_args()
    print(problem(args.tanks, args.fuel), end="")
