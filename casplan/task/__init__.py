"""The ground hybrid task and how to get one from PDDL+ files."""
from __future__ import annotations

from ..errors import warn
from ..pddl.parser import parse_domain, parse_problem
from .analysis import classify_fluents, undefined_warnings
from .ground import ground
from .model import Task


def load_task(domain_file: str, problem_file: str) -> Task:
    """Read, parse, ground and analyse a domain/problem pair (CasplanError on bad
    input); warns about fluents that are read but never have a value."""
    domain = parse_domain(str(domain_file))
    problem = parse_problem(str(problem_file), domain)
    task = ground(domain, problem)
    classify_fluents(task)
    for message, location in undefined_warnings(task):
        warn(message, location)
    return task


__all__ = ["Task", "load_task"]
