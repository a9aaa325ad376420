"""Pictures: Meshcat HTML pages of scenes and plans, and drawings of a skill graph.

* :mod:`~mosaic_spec.viz.meshcat`: standalone HTML of the start scene and of a plan;
* :mod:`~mosaic_spec.viz.graph`: a PNG of the graph a planner grew.

The names below are imported from their submodule on first use: the first needs
pydrake, the second matplotlib.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.viz.graph import draw_graph
    from mosaic_spec.viz.meshcat import animate_states_html, render_start_html

_HOME_OF = {"animate_states_html": "mosaic_spec.viz.meshcat",
            "render_start_html": "mosaic_spec.viz.meshcat",
            "draw_graph": "mosaic_spec.viz.graph"}

__all__ = ["animate_states_html", "draw_graph", "render_start_html"]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
