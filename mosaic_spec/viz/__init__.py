"""Pictures: Meshcat HTML pages of scenes and plans, and drawings of a skill graph.

* :mod:`~mosaic_spec.viz.meshcat`: standalone HTML of the start scene and of a plan;
* :mod:`~mosaic_spec.viz.graph`: a PNG of a solve's skill calls on a top view of the scene.

The names below are imported from their submodule on first use: the first needs
pydrake, the second matplotlib.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.viz.graph import draw_top_view
    from mosaic_spec.viz.meshcat import animate_states_html, render_start_html

_HOME_OF = {"animate_states_html": "mosaic_spec.viz.meshcat",
            "render_start_html": "mosaic_spec.viz.meshcat",
            "draw_top_view": "mosaic_spec.viz.graph"}

__all__ = ["animate_states_html", "draw_top_view", "render_start_html"]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
