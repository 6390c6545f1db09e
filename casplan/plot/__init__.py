"""Pictures of a plan: the numeric fluents over time above a Gantt chart of the
actions, process intervals and events (``timeline`` computes what is drawn,
without matplotlib; ``figure`` draws it, with matplotlib, the ``plot`` extra)."""
from .timeline import Timeline, timeline

__all__ = ["Timeline", "timeline"]
