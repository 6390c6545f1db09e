"""casplan: PDDL+ planning via Constraint Answer Set Programming.

The Python API, imported on first use (so that ``import casplan`` stays as cheap
as the command line needs)::

    task = casplan.load_task("domain.pddl", "problem.pddl")
    result = casplan.plan(task, max_steps=20)       # a planner Result
    report = casplan.validate(task, result.plan)    # a validator Report

``casplan.plan`` and ``casplan.validate`` are modules too (``casplan.plan.Plan``,
``casplan.validate.read_plan``): each can be called as its main function.
"""
import types

__version__ = "0.1.0"


class CallableModule(types.ModuleType):
    """A module that, called, runs its ``__call__`` function: lets the modules
    ``casplan.plan`` and ``casplan.validate`` be the API's functions as well."""

    def __call__(self, *args, **kwargs):
        return self.__dict__["__call__"](*args, **kwargs)


def __getattr__(name: str):
    if name == "load_task":
        from .task import load_task
        return load_task
    if name in ("plan", "validate"):
        import importlib
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["load_task", "plan", "validate", "__version__"]
