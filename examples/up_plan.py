"""Plan through unified-planning: python examples/up_plan.py DOMAIN PROBLEM"""
import sys

import casplan.up  # noqa: F401  (adds the "casplan" engine to unified-planning)
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.shortcuts import OneshotPlanner

problem = PDDLReader().parse_problem(sys.argv[1], sys.argv[2])
with OneshotPlanner(name="casplan") as planner:
    result = planner.solve(problem, timeout=120)
print(PDDLWriter(problem).get_plan(result.plan), end="")
