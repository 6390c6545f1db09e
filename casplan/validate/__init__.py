"""casplan's plan validator: PDDL+ semantics as VAL implements them."""
from .planfile import read_plan, read_plan_file
from .report import Report
from .simulate import validate

__all__ = ["read_plan", "read_plan_file", "validate", "Report"]
