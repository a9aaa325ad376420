"""Conditions compiled against a task's geometry: each type's holds/distance, and the issues."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.errors import SpecError
from mosaic_spec.spec._yaml import parse_yaml
from mosaic_spec.spec.compile_conditions import compile_condition
from mosaic_spec.spec.conditions import Condition
from mosaic_spec.spec.models import Task
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState

TASK = """\
name: conditions
scene:
  robot:  # validated without the loader, which would read the home from the robot's file
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    table:
      box: [1.0, 1.0, 0.1]
      pose: {xyz: [0.5, 0.0, 0.7]}
  objects:
    plate:
      cylinder: {radius: 0.1, length: 0.02}
      pose: {xyz: [0.5, 0.0, 0.76]}
  regions:
    table_top: {on: table}
    far: {center: [3.0, 0.0, 1.0], size: [0.2, 0.2, 0.2]}
goal:
  object_in_region: {object: plate, region: table_top}
skills:
  library: inline
  skills:
    pick: {type: edge_pick, roles: [generator]}
"""


def from_yaml(text: str) -> dict:
    """YAML as the loader reads it (YAML 1.2 core schema: ``on`` is a string)."""
    data = parse_yaml(text, "inline.yaml")[0]
    assert isinstance(data, dict)
    return data


@pytest.fixture(scope="module")
def geometry() -> TaskGeometry:
    return TaskGeometry.from_task(Task.model_validate(from_yaml(TASK)))


def start(geometry: TaskGeometry) -> WorldState:
    return WorldState(q_arm=geometry.q_arm_start, q_gripper=np.zeros(2),
                      X_WO=dict(geometry.X_WO_start), grasped=None)


def condition(text: str) -> Condition:
    task = from_yaml(TASK)
    task["goal"] = from_yaml(text)
    return Task.model_validate(task).goal


@pytest.mark.parametrize(
    ("text", "holds", "label"),
    [
        ("object_in_region: {object: plate, region: table_top}", True, "plate in table_top"),
        ("object_in_region: {object: plate, region: far}", False, "plate in far"),
        ("resting_on: {object: plate, fixture: table}", True, "plate resting on table"),
        ("object_overhangs: {object: plate, fixture: table, min_overhang_m: 0.05}", False,
         "plate overhangs table by 0.05 m"),
        ("object_not_moved: {objects: [plate]}", True, "plate not moved"),
        ("object_near_pose: {object: plate, pose: {xyz: [0.5, 0.0, 0.76]}}", True,
         "plate near [0.5, 0.0, 0.76]"),
        ("robot_near: {q_deg: [0, -90, 90, -90, -90, 0]}", True, "robot near configuration"),
        ("grasped: {object: plate}", False, "plate grasped"),
        ("all: [{grasped: {object: plate}}, {object_not_moved: {objects: [plate]}}]", False,
         "(plate grasped) and (plate not moved)"),
        ("any: [{grasped: {object: plate}}, {object_not_moved: {objects: [plate]}}]", True,
         "(plate grasped) or (plate not moved)"),
        ("not: {grasped: {object: plate}}", True, "not (plate grasped)"),
    ],
)
def test_each_condition_type_holds_exactly_where_its_distance_is_zero(
        geometry: TaskGeometry, text: str, holds: bool, label: str) -> None:
    compiled = compile_condition(condition(text), geometry)
    state = start(geometry)
    assert compiled.holds(state) is holds
    assert (compiled.distance(state) == 0.0) is holds
    assert compiled.distance(state) >= 0.0
    assert compiled.text == label


def test_a_moved_object_is_as_far_as_it_went_beyond_the_tolerance(
        geometry: TaskGeometry) -> None:
    compiled = compile_condition(condition("object_not_moved: {objects: [plate]}"), geometry)
    X = geometry.X_WO_start["plate"].copy()
    X[0] += 0.1
    moved = start(geometry).with_objects(plate=X)
    assert compiled.distance(moved) == pytest.approx(0.1 - 0.02)  # the default tolerance
    assert not compiled.holds(moved)


def test_every_unknown_name_is_one_issue_at_its_key_path(geometry: TaskGeometry) -> None:
    text = """\
all:
  - object_in_region: {object: cup, region: shelf}
  - resting_on: {object: plate, fixture: floor}
  - robot_near: {q_deg: [0, 0]}
"""
    with pytest.raises(SpecError) as caught:
        compile_condition(condition(text), geometry)
    issues = [(i.code, i.key_path) for i in caught.value.issues]
    assert issues == [
        ("unknown_object", ("goal", "all", 0, "object_in_region", "object")),
        ("unknown_region", ("goal", "all", 0, "object_in_region", "region")),
        ("unknown_fixture", ("goal", "all", 1, "resting_on", "fixture")),
        ("wrong_length", ("goal", "all", 2, "robot_near", "q_deg")),
    ]
    assert "regions are: far, table_top" in caught.value.issues[1].message
