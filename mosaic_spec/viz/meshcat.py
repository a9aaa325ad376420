"""Meshcat: the start scene, or an animation of world states, in a live Meshcat (pydrake's
``StartMeshcat()``) or as a standalone HTML page."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
from pydrake.geometry import Meshcat

from mosaic_spec.scene.compiler import CompiledScene, compile_scene
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.state import WorldState

__all__ = ["MeshcatAnimator", "animate_states", "animate_states_html", "frame_the_task",
           "render_start_html", "show_start"]

_log = logging.getLogger(__name__)


def _meshcat() -> Meshcat:
    # Meshcat serves on a local port even when we only want its static HTML;
    # quieten its "listening" line, which is noise for a file export.
    logging.getLogger("drake").setLevel(logging.WARNING)
    return Meshcat()


# The first view looks down on the task at about 35 degrees from the +x/-y side, from far
# enough that the whole workspace fits: Meshcat's default camera sat low and far off.
_VIEW_DIRECTION = np.array([1.0, -1.0, 1.0])
_VIEW_DISTANCE_PER_EXTENT = 1.3
_MIN_VIEW_DISTANCE_M = 1.0


def frame_the_task(meshcat: Meshcat, scene: CompiledScene) -> None:
    """Point Meshcat's camera at the task's fixtures and objects, from above at an angle.

    The target is the centre of the box that holds every fixture's top face and every
    object's start position; the camera stands along ``_VIEW_DIRECTION`` from it, farther
    the larger that box is.
    """
    geometry = scene.geometry
    points = [np.array([*xy, face.z]) for face in geometry.top_faces.values()
              for xy in (face.lo, face.hi)]
    points += [np.asarray(X[:3]) for X in geometry.X_WO_start.values()]
    if not points:
        return
    lo, hi = np.min(points, axis=0), np.max(points, axis=0)
    target = 0.5 * (lo + hi)
    distance = max(_MIN_VIEW_DISTANCE_M, _VIEW_DISTANCE_PER_EXTENT * float(np.max(hi - lo)))
    direction = _VIEW_DIRECTION / np.linalg.norm(_VIEW_DIRECTION)
    meshcat.SetCameraPose(target + distance * direction, target)


def show_start(meshcat: Meshcat, loaded: LoadedTask) -> None:
    """Draw the task's start scene in ``meshcat``, the camera framing the task."""
    scene = compile_scene(loaded, meshcat=meshcat)
    frame_the_task(meshcat, scene)
    context = scene.create_context()
    scene.diagram.ForcedPublish(context)


def render_start_html(loaded: LoadedTask) -> str:
    """A self-contained HTML page showing the task's start scene."""
    meshcat = _meshcat()
    show_start(meshcat, loaded)
    return str(meshcat.StaticHtml())


class MeshcatAnimator:
    """Animations of a task's world states in one Meshcat, on one scene compiled for it: a
    solve shows each skill call's rollout in turn, and a call takes about a second, while
    compiling the scene again for each would take a few tenths of one."""

    def __init__(self, meshcat: Meshcat, loaded: LoadedTask) -> None:
        """Compile the task's scene with a visualizer on ``meshcat``, the camera framing it."""
        self.meshcat = meshcat
        self.scene = compile_scene(loaded, meshcat=meshcat)
        frame_the_task(meshcat, self.scene)
        self._context = self.scene.create_context()

    def play(self, times: Sequence[float] | np.ndarray, states: Sequence[WorldState]) -> None:
        """Replace Meshcat's animation with these states (times in seconds, increasing)."""
        visualizer = self.scene.visualizer
        assert visualizer is not None
        visualizer.DeleteRecording()
        visualizer.StartRecording(set_transforms_while_recording=False)
        for t, state in zip(times, states, strict=True):
            self._context.SetTime(float(t))
            self.scene.write_state(self._context, state)
            self.scene.diagram.ForcedPublish(self._context)
        visualizer.StopRecording()
        visualizer.PublishRecording()


def animate_states(meshcat: Meshcat, loaded: LoadedTask, times: Sequence[float] | np.ndarray,
                   states: Sequence[WorldState], frame_rate: float = 32.0) -> None:
    """Animate a sequence of world states in ``meshcat`` (its play controls replay it).

    Args:
        meshcat: A live Meshcat (pydrake's ``StartMeshcat()``, or one made for a page).
        loaded: The task the states belong to.
        times: Time of each state, seconds, increasing.
        states: The states to show.
        frame_rate: Frames per second of the recording.
    """
    MeshcatAnimator(meshcat, loaded).play(times, states)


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
    animate_states(meshcat, loaded, times, states, frame_rate)
    return str(meshcat.StaticHtml())
