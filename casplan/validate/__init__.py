"""casplan's plan validator: PDDL+ semantics as VAL implements them.
Called, this module validates: ``casplan.validate(task, plan, tolerance)``."""
import sys

from .. import CallableModule
from .planfile import read_plan, read_plan_file
from .report import Report
from .simulate import refused_initial_event, validate

__all__ = ["read_plan", "read_plan_file", "refused_initial_event", "validate", "Report"]
__call__ = validate
sys.modules[__name__].__class__ = CallableModule
