"""Standalone Meshcat HTML pages: the start scene, or an animation of world states."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
from pydrake.geometry import Meshcat

from mosaic_spec.scene.compiler import compile_scene
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.state import WorldState

__all__ = ["animate_states_html", "render_start_html"]

_log = logging.getLogger(__name__)


def _meshcat() -> Meshcat:
    # Meshcat serves on a local port even when we only want its static HTML;
    # quieten its "listening" line, which is noise for a file export.
    logging.getLogger("drake").setLevel(logging.WARNING)
    return Meshcat()


def render_start_html(loaded: LoadedTask) -> str:
    """A self-contained HTML page showing the task's start scene."""
    meshcat = _meshcat()
    scene = compile_scene(loaded, meshcat=meshcat)
    context = scene.create_context()
    scene.diagram.ForcedPublish(context)
    return str(meshcat.StaticHtml())


def animate_states_html(loaded: LoadedTask, times: Sequence[float] | np.ndarray,
                        states: Sequence[WorldState], frame_rate: float = 32.0) -> str:
    """A self-contained HTML page that animates a sequence of world states.

    Args:
        loaded: The task the states belong to.
        times: Time of each state, seconds, increasing.
        states: The states to show.
        frame_rate: Frames per second of the recording.
    """
    meshcat = _meshcat()
    scene = compile_scene(loaded, meshcat=meshcat)
    context = scene.create_context()
    visualizer = scene.visualizer
    assert visualizer is not None
    visualizer.StartRecording(set_transforms_while_recording=False)
    for t, state in zip(times, states, strict=True):
        context.SetTime(float(t))
        scene.write_state(context, state)
        scene.diagram.ForcedPublish(context)
    visualizer.StopRecording()
    visualizer.PublishRecording()
    return str(meshcat.StaticHtml())
