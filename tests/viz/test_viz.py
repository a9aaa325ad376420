"""The replay and render pages open on the task: the camera looks down on its fixtures and
objects at an angle, from a distance that fits them, instead of Meshcat's default view."""

from __future__ import annotations

import base64
import re

import msgpack
import numpy as np

from mosaic_spec.scene.compiler import compile_scene
from mosaic_spec.spec.loader import load_task
from mosaic_spec.viz.meshcat import render_start_html

from ..conftest import TASKS


def _commands(html: str) -> list[dict]:
    found = []
    for blob in re.findall(r"base64,([A-Za-z0-9+/=]+)", html):
        try:
            found.append(msgpack.unpackb(base64.b64decode(blob)))
        except Exception:  # the page also embeds fonts and images
            continue
    return [c for c in found if isinstance(c, dict)]


def test_the_first_view_frames_the_task_from_above():
    loaded = load_task(TASKS / "plate_transport.yaml")
    commands = _commands(render_start_html(loaded))
    (target,) = [c["value"] for c in commands if c.get("type") == "set_target"]
    (camera,) = [c["value"] for c in commands if c.get("type") == "set_property"
                 and c.get("path") == "/Cameras/default/rotated/<object>"
                 and c.get("property") == "position"]
    # three.js is y-up: (x, y, z) of Drake's world is (x, z, -y) there.
    to_drake = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    target_W, camera_W = to_drake @ np.array(target), to_drake @ np.array(camera)
    geometry = compile_scene(loaded).geometry
    xy = np.array([[*f.lo, *f.hi] for f in geometry.top_faces.values()])
    lo, hi = xy[:, :2].min(axis=0), xy[:, 2:].max(axis=0)
    assert np.all(target_W[:2] > lo) and np.all(target_W[:2] < hi)  # among the fixtures
    view = camera_W - target_W
    elevation = np.degrees(np.arctan2(view[2], np.linalg.norm(view[:2])))
    assert 25 < elevation < 60, elevation  # from above, at an angle
    assert 1.0 <= np.linalg.norm(view) < 4.0
