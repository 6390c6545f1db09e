"""casplan: PDDL+ planning via Constraint Answer Set Programming.

The Python API::

    task = casplan.load_task("domain.pddl", "problem.pddl")
    result = casplan.plan_task(task, max_steps=20)       # a planner Result
    report = casplan.validate_plan(task, result.plan)    # a validator Report

The modules ``casplan.plan`` (timed plans: ``Plan``, ``PlanStep``) and
``casplan.validate`` (``read_plan``, ``validate``) hold the rest. Each function
here imports its stage when called: the ``casplan`` command imports this
package first, and most of its sub-commands need none of them.
"""
__version__ = "0.1.0"


def load_task(domain, problem):
    """The grounded task of a PDDL+ domain and problem file (``casplan.task.load_task``)."""
    from .task import load_task as load
    return load(domain, problem)


def plan_task(task, options=None, on_progress=None, **fields):
    """Plan for ``task``: ``casplan.planner.plan`` with ``options``, or with
    PlannerOptions made of ``fields`` (``max_steps=20``, ``time_limit=60``, ...)."""
    from .planner import PlannerOptions, plan
    if options is None:
        options = PlannerOptions(**fields)
    elif fields:
        raise TypeError("give either options or PlannerOptions fields, not both")
    return plan(task, options, on_progress)


def validate_plan(task, plan, tolerance: float = 0.01, **keywords):
    """The validator's Report on ``plan`` for ``task`` (``casplan.validate.validate``)."""
    from .validate import validate
    return validate(task, plan, tolerance, **keywords)


__all__ = ["load_task", "plan_task", "validate_plan", "__version__"]
