"""Goals over several objects: each object's part of a goal, and which skill fits which
object (a scene of its own: a tray marked on a desk, a tub, two jars and a dish)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.skills.declarations import (
    EdgePickParams,
    PushParams,
    RearrangeParams,
    TransportParams,
)
from mosaic_spec.spec.compile_conditions import compile_condition
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.skill_refs import (
    fit_table,
    library_fits,
    object_choices,
    resolve_params,
    skill_param_issues,
)
from mosaic_spec.spec.skill_use import skill_use
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState

SCENE = """
name: jars_and_dish
scene:
  fixtures:
    desk: {box: [0.6, 0.8, 0.05], pose: {xyz: [0.7, 0.0, 0.725]}}
  objects:
    dish: {cylinder: {radius: 0.1, length: 0.02}, pose: {xyz: [0.7, 0.0, 0.76]}}
    jar_a: {cylinder: {radius: 0.04, length: 0.1}, pose: {xyz: [0.8, -0.3, 0.8]}}
    jar_b: {box: [0.06, 0.06, 0.1], pose: {xyz: [0.6, -0.3, 0.8]}}
    post: {cylinder: {radius: 0.03, length: 0.1}, pose: {xyz: [0.6, 0.3, 0.8]},
           movable: false}
  regions:
    tub: {center: [0.3, 0.8, 0.5], size: [0.3, 0.3, 0.2]}
    tray: {center: [0.55, 0.25, 0.8], size: [0.2, 0.2, 0.1]}
goal:
  all:
    - object_in_region: {object: dish, region: tub}
    - object_in_region: {object: jar_a, region: tray}
    - object_in_region: {object: jar_b, region: tray}
    - not: {grasped: {object: dish}}
    - object_not_moved: {objects: [post]}
skills:
  library: lib
  skills:
    pick: {type: edge_pick, roles: [generator]}
    carry: {type: transport, roles: [connector]}
    tidy: {type: rearrange, roles: [generator, connector]}
"""


@pytest.fixture()
def task(tmp_path: Path):
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(SCENE))
    (tmp_path / ".mosaic-root").touch()
    loaded = load_task(path)
    return loaded, TaskGeometry.from_task(loaded.task)


def _state(geometry: TaskGeometry, **xyz: list[float]) -> WorldState:
    poses = {n: np.array(X, dtype=float) for n, X in geometry.X_WO_start.items()}
    for name, p in xyz.items():
        poses[name][:3] = p
    return WorldState(geometry.q_arm_start, np.zeros(2), poses)


def test_each_object_has_its_part_of_the_goal(task) -> None:
    _, geometry = task
    goal = compile_condition(geometry.task.goal, geometry)
    assert goal.places == {"dish", "jar_a", "jar_b"}
    assert len(goal.parts) == 5
    dish = goal.about("dish")
    assert dish.text == "(dish in tub) and (not (dish grasped)) and (post not moved)"
    # Only the jar's own placement is left of the other objects' parts.
    assert goal.about("jar_a").text == "(jar_a in tray) and (post not moved)"
    placed = _state(geometry, jar_a=[0.55, 0.25, 0.8])
    assert goal.about("jar_a").holds(placed) and not goal.holds(placed)
    assert goal.distance(placed) < goal.distance(_state(geometry))
    assert goal.part_holds(placed) == (False, True, False, True, True)


def test_a_goal_over_one_object_is_its_own_part(task) -> None:
    _, geometry = task
    goal = compile_condition(geometry.task.goal.all[0], geometry)
    assert goal.about("dish") is goal and goal.about("jar_a") is goal
    assert goal.part_holds(_state(geometry)) == (False,)


def test_each_skill_fits_the_objects_its_test_admits(task) -> None:
    _, geometry = task
    assert fit_table(EdgePickParams(), geometry)["dish"] is None
    assert "not flat" in str(fit_table(PushParams(), geometry)["jar_a"])
    assert "movable: false" in str(fit_table(TransportParams(), geometry)["post"])
    rearrange = fit_table(RearrangeParams(), geometry)
    assert rearrange["jar_a"] is None and rearrange["jar_b"] is None
    assert "20.0 cm across" in str(rearrange["dish"])
    assert fit_table(RearrangeParams(max_width_m=0.3), geometry)["dish"] is None


def test_an_object_left_out_is_chosen_per_call_among_those_that_fit(task) -> None:
    loaded, geometry = task
    # Transport carries any of the three; each call chooses (one instance per object).
    assert object_choices(TransportParams(), geometry) == {"object": ("dish", "jar_a", "jar_b")}
    # Edge pick fits only the dish: resolved to it, as before goals over several objects.
    assert object_choices(EdgePickParams(), geometry) == {}
    params, chosen = resolve_params(EdgePickParams(), geometry, "pick")
    assert params.object == "dish" and params.fixture == "desk"
    assert "only object" in chosen[0].why
    # Named per object, the rest resolves for that object.
    bound, _ = resolve_params(TransportParams(object="jar_b"), geometry, "carry")
    assert bound.region == "tray"
    # Rearrange leaves out only what it cannot move: the dish and the post.
    tidy, _ = resolve_params(RearrangeParams(), geometry, "tidy")
    assert tidy.exclude == ("dish", "post")
    # mosaic validate has nothing to say; mosaic show lists the fits.
    for name, model in (("pick", EdgePickParams), ("carry", TransportParams),
                        ("tidy", RearrangeParams)):
        assert skill_param_issues(loaded, geometry, name, model, {}) == []
    fits = library_fits(loaded, geometry)
    assert [o for o, why in fits["carry"].items() if why is None] == ["dish", "jar_a", "jar_b"]


def test_an_open_object_cannot_be_resolved_to_one_skill(task) -> None:
    _, geometry = task
    with pytest.raises(Exception, match="each call chooses it among dish, jar_a, jar_b"):
        resolve_params(TransportParams(), geometry, "carry")


def test_a_skill_that_fits_no_placed_object_is_left_out_not_refused(tmp_path: Path) -> None:
    text = SCENE.replace("object: dish, region: tub", "object: jar_b, region: tub")
    path = tmp_path / "task.yaml"
    path.write_text(textwrap.dedent(text))
    (tmp_path / ".mosaic-root").touch()
    other = load_task(path)
    geometry = TaskGeometry.from_task(other.task)
    # The rim pinch has nothing to do among jars: left out of the task, not an error.
    assert skill_param_issues(other, geometry, "pick", EdgePickParams, {}) == []
    use = skill_use("pick", EdgePickParams(), geometry)
    assert use.objects == ()
    assert use.left_out is not None and "fits none" in use.left_out and "jar_a" in use.left_out
