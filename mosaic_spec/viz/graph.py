"""Where a solve's skill calls went, drawn on a top view of the scene.

Fixtures are their top faces as rectangles, regions dashed rectangles, objects their
start positions. Each traced call (:mod:`mosaic_spec.planners.trace`) is drawn where
its object was: a generator call as a marker at the object's position at its start
(an island is where its generator put the object), with an arrow to its end when it
moved the object across the table, and a connector call as an arrow from the object's
start to its end. The calls of the returned plan are in their skill's
colour; every other call is grey, so that the picture shows where each skill
succeeded and where the budget went.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display here or in CI
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle

from mosaic_spec.planners.trace import TracedCall
from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["draw_top_view"]

_OFF_PATH = "0.7"
# A generator that moves its object farther than this (metres; a push island, not the
# centimetre of a pick's lift) is drawn as an arrow as well as a marker.
_MOVED_M = 0.02


def _draw_scene(ax: Axes, geometry: TaskGeometry) -> None:
    for name, face in geometry.top_faces.items():
        size = face.hi - face.lo
        ax.add_patch(Rectangle((face.lo[0], face.lo[1]), size[0], size[1], facecolor="0.93",
                               edgecolor="0.45", linewidth=1.0, zorder=0))
        ax.annotate(name, (face.hi[0], face.hi[1]), fontsize=7, color="0.35",
                    ha="right", va="top", zorder=1)
    for name, box in geometry.regions.items():
        ax.add_patch(Rectangle((box.lo[0], box.lo[1]), box.hi[0] - box.lo[0],
                               box.hi[1] - box.lo[1], fill=False, edgecolor="goldenrod",
                               linestyle="--", linewidth=1.2, zorder=1))
        ax.annotate(name, (box.lo[0], box.lo[1]), fontsize=7, color="darkgoldenrod",
                    va="bottom", zorder=1)
    for name, X in geometry.X_WO_start.items():
        ax.add_patch(Circle((X[0], X[1]), 0.02, facecolor="black", zorder=2))
        ax.annotate(name, (X[0], X[1]), xytext=(4, 4), textcoords="offset points",
                    fontsize=7, zorder=2)


def _draw_call(ax: Axes, call: TracedCall, colour: object) -> None:
    if call.xy_start is None:
        return
    x, y = call.xy_start
    on = call.on_path
    zorder = 5 if on else 3
    moved = call.xy_end is not None and float(np.hypot(
        call.xy_end[0] - x, call.xy_end[1] - y)) > _MOVED_M
    if call.role == "connector" or moved:
        if call.xy_end is not None:
            ax.annotate("", xy=call.xy_end, xytext=call.xy_start, zorder=zorder,
                        arrowprops={"arrowstyle": "->", "color": colour,
                                    "lw": 2.2 if on else 0.8})
        elif call.role == "connector":
            ax.plot([x], [y], marker="x", color=colour, markersize=5, zorder=zorder)
        if call.role == "connector":
            return
    marker = "o" if call.ok else "x"
    if call.purpose == "revalidate":
        marker = "s" if call.ok else "x"
    ax.plot([x], [y], marker=marker, color=colour, markersize=8 if on else 5,
            markeredgecolor="black" if on else colour, zorder=zorder, linestyle="none")


def draw_top_view(geometry: TaskGeometry, calls: Sequence[TracedCall], path: Path,
                  title: str = "") -> None:
    """Write a PNG of the scene from above with every traced call where its object was.

    Args:
        geometry: The task's scene (fixtures, regions, objects' start poses).
        calls: The solve's trace.
        path: The PNG to write.
        title: A title; the counts of calls on and off the path are appended.
    """
    skills = list(dict.fromkeys(c.skill for c in calls))
    palette = plt.get_cmap("tab10")
    colour_of = {skill: palette(i % 10) for i, skill in enumerate(skills)}
    fig, ax = plt.subplots(figsize=(9, 8), dpi=110)
    _draw_scene(ax, geometry)
    for call in sorted(calls, key=lambda c: c.on_path):  # the path on top
        _draw_call(ax, call, colour_of[call.skill] if call.on_path else _OFF_PATH)
    handles = [Line2D([], [], color=colour_of[s], marker="o", linestyle="-", label=s)
               for s in skills]
    handles += [Line2D([], [], color=_OFF_PATH, marker="o", linestyle="-",
                       label="off the path"),
                Line2D([], [], color="0.3", marker="o", linestyle="none", label="island"),
                Line2D([], [], color="0.3", marker="s", linestyle="none",
                       label="re-validation"),
                Line2D([], [], color="0.3", marker="x", linestyle="none", label="failed")]
    ax.legend(handles=handles, loc="best", fontsize=7)
    on_path = sum(c.on_path for c in calls)
    counts = f"{len(calls)} calls, {on_path} on the path"
    ax.set_title(f"{title}: {counts}" if title else counts, fontsize=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.05)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
