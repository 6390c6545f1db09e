"""Drawing a Timeline with matplotlib (the ``plot`` extra): one panel per fluent,
sharing the time axis with a Gantt chart below, the happenings as dotted lines
across all panels. The file's extension (.png or .svg) gives its format."""
from __future__ import annotations

import os

from ..errors import CasplanError
from .timeline import Timeline

FORMATS = (".png", ".svg")
ACTION, DURATIVE, PROCESS, EVENT, HAPPENING = "#4c72b0", "#4c72b0", "#dd8452", "#c44e52", "#999999"


def check_format(path: str) -> None:
    """CasplanError unless ``path`` names a format casplan draws and matplotlib is
    installed: said before the planning, not after it."""
    import importlib.util
    if os.path.splitext(path)[1].lower() not in FORMATS:
        raise CasplanError("expected a picture file ending in .png or .svg", path)
    if importlib.util.find_spec("matplotlib") is None:
        raise CasplanError("drawing a plan needs matplotlib: pip install 'casplan[plot]'")


def draw(line: Timeline, fluents: list, path: str, title: str) -> None:
    check_format(path)
    import matplotlib
    matplotlib.use("Agg")                     # files only, no display
    from matplotlib import pyplot

    rows = _rows(line)
    heights = [1.6] * len(fluents) + [0.8 + 0.32 * max(1, len(rows))]
    figure, axes = pyplot.subplots(len(fluents) + 1, 1, sharex=True, squeeze=False,
                                   figsize=(10, sum(heights) + 0.8),
                                   gridspec_kw={"height_ratios": heights})
    axes = [a[0] for a in axes]
    for ax, fluent in zip(axes, fluents):
        ax.plot(line.times, line.values[fluent], color="#222222", linewidth=1.2)
        ax.set_ylabel(str(fluent), rotation=0, ha="right", va="center", fontsize=9)
        ax.grid(True, linewidth=0.3, alpha=0.5)
    for ax in axes:
        for t, _ in line.happenings:
            ax.axvline(t, color=HAPPENING, linestyle=":", linewidth=0.8)
    _gantt(axes[-1], line, rows)
    axes[-1].set_xlabel("time")
    axes[-1].set_xlim(0, max(line.end, 1e-9) * 1.02)
    verdict = ("valid" if line.report.valid else
               f"INVALID at {float(line.report.time or 0):.4g}: {line.report.category}")
    axes[0].set_title(f"{title}: {verdict}", fontsize=10)
    figure.tight_layout()
    try:
        figure.savefig(path, dpi=110)
    except OSError as error:
        raise CasplanError(f"cannot write the picture: {error.strerror or error}", path) from None
    finally:
        pyplot.close(figure)


def _rows(line: Timeline) -> list[tuple[str, str, list]]:
    """Gantt rows from the top: each action (by name and arguments), then each
    process, then each event; with what is drawn on the row."""
    rows: dict[tuple[str, str], list] = {}
    for step in line.steps:
        kind = "action" if step.duration is None else "durative"
        rows.setdefault((kind, f"({step.name})"), []).append(
            (float(step.time), None if step.duration is None else float(step.duration)))
    for name, intervals in sorted(line.processes.items()):
        rows[("process", name)] = [(a, b - a) for a, b in intervals]
    fired: dict[str, list] = {}
    for t, names in line.events:
        for name in names:
            fired.setdefault(name, []).append((t, None))
    rows.update({("event", name): marks for name, marks in sorted(fired.items())})
    return [(kind, name, marks) for (kind, name), marks in rows.items()]


def _gantt(ax, line: Timeline, rows) -> None:
    colours = {"action": ACTION, "durative": DURATIVE, "process": PROCESS, "event": EVENT}
    for y, (kind, name, marks) in enumerate(rows):
        bars = [(t, d) for t, d in marks if d is not None]
        points = [t for t, d in marks if d is None]
        if bars:
            ax.broken_barh(bars, (y - 0.35, 0.7), facecolors=colours[kind], alpha=0.75,
                           edgecolor="black", linewidth=0.4)
        if points:
            ax.plot(points, [y] * len(points), linestyle="none", color=colours[kind],
                    marker="v" if kind == "event" else "D", markersize=6)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([f"{'' if kind in ('action', 'durative') else kind + ' '}{name}"
                        for kind, name, _ in rows], fontsize=8)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.grid(True, axis="x", linewidth=0.3, alpha=0.5)
