"""PNG plots of a session: time per problem for each family, and a cactus plot.

matplotlib is imported here only, when a session draws, so that the rest of
casplan does not pay for it; without it the session still writes its CSV and
report and says that it drew nothing.
"""
from __future__ import annotations

from pathlib import Path

from .session import Session


def draw(session: Session, out: Path, brief: bool = False) -> list[tuple[str, str]]:
    """Draw into ``out``; (title, file name) of every plot drawn (the cactus plot only
    when ``brief``). Raises ImportError without matplotlib."""
    import matplotlib
    matplotlib.use("Agg")                     # files only, no display
    from matplotlib import pyplot
    drawn = [("solved problems against time", _cactus(session, out / "cactus.png", pyplot))]
    if not brief:
        for family, problems in session.families().items():
            path = out / f"time-{family}.png"
            drawn.append((f"{family}: time per problem", _family(session, family, problems, path, pyplot)))
    return drawn


def _family(session: Session, family: str, problems: list[str], path: Path, pyplot) -> str:
    """Wall time per problem on a log scale, one line per planner, validated plans only."""
    figure, axes = pyplot.subplots(figsize=(max(4.0, 0.5 * len(problems) + 2), 3.5))
    for planner in session.planners:
        times = {r.instance: r.wall for r in session.runs
                 if r.family == family and r.planner == planner.name and r.validated}
        axes.plot(range(len(problems)), [times.get(p, float("nan")) for p in problems], marker="o",
                  label=planner.name)
    axes.set_xticks(range(len(problems)), problems, rotation=45 if len(problems) > 12 else 0)
    axes.set_xlim(-0.5, len(problems) - 0.5)
    _finish(pyplot, figure, axes, session, path, title=f"{family} ({session.settings.mode})",
            xlabel="problem", ylabel="wall time (s)", log_y=True)
    return path.name


def _cactus(session: Session, path: Path, pyplot) -> str:
    """Problems with a validated plan within t seconds, against t."""
    figure, axes = pyplot.subplots(figsize=(6, 4))
    limit = session.settings.time_limit
    for planner in session.planners:
        times = sorted(r.wall for r in session.runs if r.planner == planner.name and r.validated)
        counts = list(range(1, len(times) + 1))
        if times:                             # flat from the last solution to the limit
            times, counts = times + [limit], counts + counts[-1:]
        axes.step(times, counts, where="post", label=planner.name)
    axes.yaxis.get_major_locator().set_params(integer=True)
    axes.set_xscale("log")
    axes.set_xlim(_shortest(session) / 2, limit * 1.5)
    axes.set_ylim(0, len(session.instances) + 0.5)
    _finish(pyplot, figure, axes, session, path, title=f"validated plans ({session.settings.mode}, "
            f"{len(session.instances)} problems)", xlabel="time limit (s)", ylabel="problems solved", log_y=False)
    return path.name


def _finish(pyplot, figure, axes, session: Session, path: Path, *, title: str, xlabel: str, ylabel: str,
            log_y: bool) -> None:
    limit = session.settings.time_limit
    if log_y:
        axes.set_yscale("log")
        axes.set_ylim(_shortest(session) / 2, limit * 1.5)
        axes.axhline(limit, color="grey", linestyle=":", linewidth=1)
    else:
        axes.axvline(limit, color="grey", linestyle=":", linewidth=1)
    axes.set_title(title)
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    axes.grid(True, which="major", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    pyplot.close(figure)


def _shortest(session: Session) -> float:
    """The bottom of a time axis: the fastest validated run, or 10 ms."""
    return min([r.wall for r in session.runs if r.validated] + [0.01])
