"""The face's declaration and stages, without Drake: params the base class resolves, the
one fit test, the declared parameter space as the default, keyword-only results."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Annotated

import numpy as np
import pytest

from mosaic_spec import registry
from mosaic_spec.errors import PluginError
from mosaic_spec.sdk import (
    Connector,
    RobotDefault,
    SceneRef,
    SkillDeclaration,
    SkillParams,
    SkillResult,
    ThetaRange,
    from_task,
)
from mosaic_spec.skills.declarations import EdgePickParams, PushParams
from mosaic_spec.spec.free_space import side_edges
from mosaic_spec.spec.goal_objects import object_fit
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.skill_refs import object_choices, resolve_params
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState

# A robot standing beside the table's +y side (not in front of its near edge, as in the
# shipped scenarios), a tray and a can that the goal both puts in regions.
SCENE = """
mosaic: 1
name: beside
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.75, 0.75, 0.75], rpy_deg: [0, 0, -90]}
  fixtures:
    table:
      box: [0.8, 1.0, 0.05]
      pose: {xyz: [0.75, 0.0, 0.725]}
  objects:
    tray:
      box: [0.26, 0.2, 0.04]
      mass: 0.5
      pose: {xyz: [0.8, 0.1, 0.77]}
    can:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [0.6, -0.2, 0.81]}
  regions:
    corner: {center: [0.6, -0.35, 0.77], size: [0.1, 0.1, 0.06]}
    spot: {center: [1.0, 0.3, 0.81], size: [0.1, 0.1, 0.14]}
goal:
  all:
    - object_in_region: {object: tray, region: corner}
    - object_in_region: {object: can, region: spot}
skills:
  library: one
  skills:
    carry: {type: transport, roles: [connector]}
"""


@pytest.fixture(scope="module")
def geometry(tmp_path_factory):
    path = tmp_path_factory.mktemp("face") / "beside.yaml"
    path.write_text(SCENE)
    return TaskGeometry.from_task(load_task(path).task)


class BoxParams(SkillParams):
    object: Annotated[str, SceneRef("object", resolve="goal_object", shape="box")] = from_task()
    fixture: Annotated[str, SceneRef("fixture", resolve="support")] = from_task()
    opening_m: Annotated[float, RobotDefault("approach_opening_m")] = from_task(gt=0)


def test_the_shape_a_sceneref_asks_for_is_the_fit_test(geometry):
    # A skill that names only the SceneRef's shape acts on the boxes the goal places and
    # on nothing else: its object resolves to the tray, not one per call over both.
    assert object_fit(BoxParams(), geometry, "can") == "'can' is a cylinder; this skill needs a box"
    assert object_fit(BoxParams(), geometry, "tray") is None
    assert object_choices(BoxParams(), geometry) == {}
    resolved = resolve_params(BoxParams(), geometry, "slide")[0]
    assert (resolved.object, resolved.fixture) == ("tray", "table")
    assert resolved.opening_m is None  # the robot fills it in when the skill is built


def test_pick_and_push_edges_are_the_sides_beside_the_robot(geometry):
    assert side_edges(geometry, "table") == ["-x", "+x"]
    pick = EdgePickParams(object="can", fixture="table")
    assert pick.edges is None
    assert pick.with_scene_defaults(geometry).edges == ["-x", "+x"]
    assert EdgePickParams(object="can", fixture="table", edges=["+y"]).with_scene_defaults(
        geometry).edges == ["+y"]
    push = PushParams(object="can", fixture="table").with_scene_defaults(geometry)
    assert push.overhang_edges == ["-x", "+x"]


class _Nudge(Connector[BoxParams]):
    def motion(self, start, target, theta, rng):
        raise AssertionError("not called here")


NUDGE = SkillDeclaration(implementation=f"{__name__}:_Nudge", params=BoxParams,
                         roles=("connector",),
                         theta_space=lambda p: {"u": ThetaRange(0.0, 1.0),
                                                "leg": ThetaRange(0.0, 2.0, integer=True)})


def _fake_context(geometry):
    hand = SimpleNamespace(approach_opening_m=0.031)
    return SimpleNamespace(geometry=geometry, robot=SimpleNamespace(hand=hand))


def test_the_declared_space_is_the_default_and_the_robot_fills_its_defaults(geometry):
    with registry.SKILLS.registered("nudge", NUDGE, "tests (face)"):
        skill = _Nudge("nudge", _fake_context(geometry), BoxParams(), ("connector",))
        assert skill.p.opening_m == 0.031 and skill.p.object == "tray"
        assert skill.theta_space() == NUDGE.theta_space(skill.p)
        rng = np.random.default_rng(3)
        for _ in range(50):
            theta = skill.sample_theta(rng)
            assert 0.0 <= theta["u"] <= 1.0 and theta["leg"] in (0.0, 1.0, 2.0)
    # without its declaration registered, the space is nowhere: a located plug-in error
    skill = _Nudge("nudge", _fake_context(geometry), BoxParams(), ("connector",))
    with pytest.raises(PluginError, match="no registered skill type declares _Nudge"):
        skill.theta_space()


def test_the_registry_re_exports_the_face_declaration_and_refuses_anything_else():
    assert registry.SkillDeclaration is SkillDeclaration
    with pytest.raises(PluginError, match="not a SkillDeclaration"):
        registry.SKILLS.add("broken", BoxParams, "tests (face)")


def test_a_result_is_built_with_keywords_and_several_rollouts_join():
    start = WorldState(np.zeros(6), np.zeros(2), {})
    with pytest.raises(TypeError):
        SkillResult("nudge", True, None, "", start)  # type: ignore[misc]
    refused = SkillResult.from_rollouts(skill="nudge", start=start, theta={"u": 0.5},
                                        commands=[], rollouts=[], solve_time_s=0.0,
                                        reason=None)
    assert not refused.ok and refused.trajectory is None and refused.cost == math.inf
    with pytest.raises(ValueError, match="1 commands for 0 rollouts"):
        SkillResult.from_rollouts(skill="nudge", start=start, theta={}, commands=[None],
                                  rollouts=[], solve_time_s=0.0)  # type: ignore[list-item]
