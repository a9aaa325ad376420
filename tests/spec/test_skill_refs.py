"""Skill params that name scene things: resolved from the goal, checked against the scene."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from mosaic_spec.errors import SpecError
from mosaic_spec.skills.declarations import (
    EdgePickParams,
    PushParams,
    RearrangeParams,
    TransportParams,
)
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.param_table import param_rows
from mosaic_spec.spec.skill_refs import (
    resolve_params,
    skill_param_issues,
    support_of,
)
from mosaic_spec.spec.task_geometry import TaskGeometry

# A scene none of the shipped tasks has: every name differs, the table is smaller and
# carries a rail, and the goal's region is a tub on the other side.
SCENE = """
name: renamed
scene:
  fixtures:
    desk: {box: [0.6, 0.8, 0.05], pose: {xyz: [0.7, 0.0, 0.725]}}
    rail: {box: [0.6, 0.03, 0.04], pose: {xyz: [0.7, 0.385, 0.77]}}
  objects:
    dish: {cylinder: {radius: 0.1, length: 0.02}, pose: {xyz: [0.7, 0.0, 0.76]}}
    block: {box: [0.05, 0.05, 0.1], pose: {xyz: [0.6, -0.3, 0.8]}, movable: false}
    jar: {cylinder: {radius: 0.04, length: 0.1}, pose: {xyz: [0.8, -0.3, 0.8]}}
  regions:
    tub: {center: [0.3, 0.8, 0.5], size: [0.3, 0.3, 0.2]}
goal:
  all:
    - object_in_region: {object: dish, region: tub}
    - object_not_moved: {objects: [block]}
skills:
  library: lib
  skills:
    pick: {type: edge_pick, roles: [generator], params: PARAMS}
"""


def _load(tmp_path: Path, params: str = "{}", goal: str | None = None):
    text = SCENE.replace("PARAMS", params)
    if goal is not None:
        text = text[:text.index("goal:")] + goal + text[text.index("skills:"):]
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(text))
    (tmp_path / ".mosaic-root").touch()
    loaded = load_task(path)
    return loaded, TaskGeometry.from_task(loaded.task)


def test_names_left_out_are_resolved_from_the_goal_and_the_scene(tmp_path):
    _, geometry = _load(tmp_path)
    pick, chosen = resolve_params(EdgePickParams(), geometry, "pick")
    assert (pick.object, pick.fixture) == ("dish", "desk")
    assert [c.field for c in chosen] == ["object", "fixture"]
    assert "the object the goal puts in a region" in str(chosen[0])
    transport, _ = resolve_params(TransportParams(), geometry, "transport")
    assert (transport.object, transport.region) == ("dish", "tub")
    rearrange, _ = resolve_params(RearrangeParams(), geometry, "rearrange")
    assert rearrange.exclude == ("dish", "block")
    push, _ = resolve_params(PushParams(fixture="desk"), geometry, "push")
    assert push.object == "dish" and push.fixture == "desk"
    assert support_of(geometry, "jar") == "desk"


def test_a_name_that_cannot_be_resolved_is_a_spec_error(tmp_path):
    _, geometry = _load(tmp_path, goal="goal: {grasped: {object: dish}}\n")
    with pytest.raises(SpecError) as caught:
        resolve_params(TransportParams(), geometry, "transport")
    assert caught.value.code == "unresolved_param"
    assert "the goal puts no object in a region" in caught.value.message


@pytest.mark.parametrize(("params", "code", "words"), [
    ("{object: dsh}", "unknown_object", "no object named 'dsh'; did you mean 'dish'?"),
    ("{object: desk}", "unknown_object", "'desk' is a fixture, not an object"),
    ("{fixture: dish}", "unknown_fixture", "'dish' is an object, not a fixture"),
    ("{object: block}", "wrong_shape", "'block' is a box; this skill needs a cylinder"),
    ("{overhang: [0.05, 0.08]}", "unknown_key", "did you mean 'overhang_m'?"),
    ("{overhang_m: wide}", "wrong_type", "skills.pick.params.overhang_m"),
])
def test_bad_params_are_located_with_a_did_you_mean(tmp_path, params, code, words):
    loaded, geometry = _load(tmp_path, params)
    raw = loaded.task.library().skills["pick"].params
    issues = skill_param_issues(loaded, geometry, "pick", EdgePickParams, raw)
    assert [i.code for i in issues] == [code], issues
    assert words in issues[0].message, issues[0].message
    location = issues[0].location
    assert location is not None and location.line == 20, location


def test_rearrange_may_only_name_movable_objects(tmp_path):
    loaded, geometry = _load(tmp_path)
    issues = skill_param_issues(loaded, geometry, "pick", RearrangeParams,
                                {"objects": ["jar", "block"], "parking_region": "tubb"})
    assert [i.code for i in issues] == ["not_movable", "unknown_region"]
    assert "objects[1]: 'block' is movable: false" in issues[0].message
    assert "did you mean 'tub'?" in issues[1].message


def test_the_parameter_table_has_units_defaults_and_meanings():
    rows = {r["name"]: r for r in param_rows(EdgePickParams)}
    assert rows["lift_m"]["unit"] == "m" and rows["lift_m"]["default"] == "0.12"
    assert rows["object"]["type"] == "object name"
    assert rows["object"]["default"].startswith("the object the goal puts in a region")
    assert all(r["meaning"] for r in rows.values())
    assert {r["name"] for r in param_rows(RearrangeParams)} >= {"exclude", "clearance_m"}
