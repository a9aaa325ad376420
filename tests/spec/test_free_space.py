"""Free space on a table face: footprints, clear disks and paths, and free spots."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from mosaic_spec.spec import free_space as fs
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.task_geometry import TaskGeometry, TopFace

TASK = """
name: free_space
goal: {grasped: {object: cup}}
skills: {library: none, skills: {pick: {type: edge_pick, roles: [generator]}}}
scene:
  objects:
    cup: {cylinder: {radius: 0.04, length: 0.1}, pose: {xyz: [0.6, 0.1, 0.8]}}
    brick: {box: [0.1, 0.05, 0.05], pose: {xyz: [1.0, 0.0, 0.775], rpy_deg: [0, 0, 45]},
            movable: false}
  fixtures:
    stand: {box: [0.2, 0.2, 0.75], pose: {xyz: [0.0, 0.0, 0.375]}}
    table: {box: [1.0, 0.6, 0.05], pose: {xyz: [0.8, 0.0, 0.725]}}
    rail: {box: [1.0, 0.03, 0.04], pose: {xyz: [0.8, -0.285, 0.77]}}
    bin: {open_box: {size: [0.3, 0.3, 0.2], wall: 0.01}, pose: {xyz: [0.8, 0.6, 0.4]}}
"""


def _geometry(tmp_path: Path) -> TaskGeometry:
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(TASK))
    (tmp_path / ".mosaic-root").touch()
    return TaskGeometry.from_task(load_task(path).task)


def test_only_what_rises_above_the_face_is_a_footprint(tmp_path):
    geometry = _geometry(tmp_path)
    found = {f.name: f for f in fs.footprints_on(geometry, "table", geometry.X_WO_start)}
    # The stand is flush with the table top and the bin lies below it: neither is in the way.
    assert set(found) == {"rail", "cup", "brick"}
    assert found["rail"].is_fixture and not found["rail"].movable
    assert found["cup"].movable and not found["brick"].movable
    assert abs(found["cup"].distance(np.array([0.7, 0.1])) - 0.06) < 2e-3
    assert found["cup"].distance(np.array([0.6, 0.1])) == 0.0
    assert abs(fs.plan_radius(geometry, "cup") - 0.04) < 1e-9


def test_disks_and_paths_name_what_is_in_the_way(tmp_path):
    geometry = _geometry(tmp_path)
    feet = fs.footprints_on(geometry, "table", geometry.X_WO_start)
    hit = fs.blocking(feet, np.array([0.8, -0.22]), 0.06)
    assert hit is not None and hit.name == "rail"
    assert fs.blocking(feet, np.array([0.8, 0.1]), 0.1) is None
    crossing = fs.path_blocker(feet, np.array([0.4, 0.1]), np.array([0.8, 0.1]), 0.01)
    assert crossing is not None and crossing.name == "cup"
    assert fs.path_blocker(feet, np.array([0.4, 0.2]), np.array([0.8, 0.2]), 0.01) is None


def test_segment_distance_of_a_square():
    square = fs.Footprint("sq", np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float),
                       True, False)
    assert square.segment_distance(np.array([-1.0, 0.5]), np.array([2.0, 0.5])) == 0.0
    assert abs(square.segment_distance(np.array([-1.0, 2.0]), np.array([2.0, 2.0])) - 1) < 1e-9
    assert abs(square.segment_distance(np.array([2.0, -1.0]), np.array([2.0, 3.0])) - 1) < 1e-9


def test_a_free_spot_avoids_everything_and_depends_only_on_its_start(tmp_path):
    geometry = _geometry(tmp_path)
    face = geometry.top_faces["table"]
    feet = fs.footprints_on(geometry, "table", geometry.X_WO_start)
    spots = [fs.free_spot(face, feet, 0.1, np.array([u, 0.5])) for u in np.linspace(0, 1, 7)]
    assert all(s is not None and fs.blocking(feet, s, 0.1) is None for s in spots)
    again = fs.free_spot(face, feet, 0.1, np.array([0.0, 0.5]))
    assert again is not None and np.allclose(again, spots[0])
    tiny = TopFace(np.array([0.0, 0.0]), np.array([0.1, 0.1]), 0.75)
    assert fs.free_spot(tiny, feet, 0.1, np.array([0.5, 0.5])) is None
