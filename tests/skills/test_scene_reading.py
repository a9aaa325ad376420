"""Skills that read the scene, on scenes none of the shipped tasks has.

Renamed objects and fixtures, a rail welded along one edge, the goal's region on the
other side, an immovable block and a movable jar: Pick samples only where it can
reach and the rail is not, prefers the goal's side, and keeps an edge blocked by the
jar (moving the jar clear in the island); Push refuses what no push can reach;
Rearrange's generator clears; and no rollout may move a ``movable: false`` object.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.reasons import Reason
from mosaic_spec.results import SkillId
from mosaic_spec.spec.free_space import blocking, footprints_on

from ..conftest import TASKS

pytestmark = pytest.mark.slow

SCENE = """
mosaic: 1
name: desk_with_rail
scene:
  robot:
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.75], pose: {xyz: [0.0, 0.0, 0.375]}}
    desk: {box: [0.7, 0.9, 0.05], pose: {xyz: [0.7, 0.0, 0.725]}, friction: 0.4}
    rail: {box: [0.7, 0.03, 0.04], pose: {xyz: [0.7, -0.435, 0.77]}}
    tub_stand: {box: [0.4, 0.4, 0.4], pose: {xyz: [0.3, 0.75, 0.2]}}
  objects:
    dish: {cylinder: {radius: 0.11, length: 0.02}, mass: 0.3, friction: 0.4,
           pose: {xyz: [0.7, 0.0, 0.76]}}
    block: {box: [0.06, 0.06, 0.1], pose: {xyz: [0.9, 0.28, 0.8]}, movable: false}
    JAR
  regions:
    tub: {center: [0.3, 0.75, 0.5], size: [0.38, 0.38, 0.2]}
goal:
  all:
    - object_in_region: {object: dish, region: tub}
    - not: {grasped: {object: dish}}
skills:
  library: desk
  skills:
    pick: {type: edge_pick, roles: [generator]}
    push: {type: push, roles: [generator, connector], params: {policy: scripted}}
    transport: {type: transport, roles: [connector]}
    rearrange: {type: rearrange, roles: [generator, connector]}
"""
JAR = ("jar: {cylinder: {radius: 0.035, length: 0.1}, mass: 0.2, "
       "pose: {xyz: [0.55, 0.4, 0.8]}}")


def _skills(tmp_path: Path, jar: bool = True, extra: str = "", rail: bool = True):
    from mosaic_spec.runtime.task import build_skills
    from mosaic_spec.sdk import SkillContext
    from mosaic_spec.spec.loader import load_task

    text = textwrap.dedent(SCENE).replace("JAR", JAR if jar else "") + extra
    if not rail:
        text = "\n".join(line for line in text.splitlines() if "rail:" not in line)
    path = tmp_path / "task.yaml"
    path.write_text(text)
    (tmp_path / ".mosaic-root").touch()
    loaded = load_task(path)
    context = SkillContext.for_task(loaded)
    return context, build_skills(loaded, context)


@pytest.fixture(scope="module")
def desk(tmp_path_factory):
    return _skills(tmp_path_factory.mktemp("desk"))


def test_pick_samples_the_goal_side_clear_of_the_rail_and_the_block(desk):
    context, skills = desk
    pick = skills[SkillId("pick")]
    assert (pick.obj, pick.fixture) == ("dish", "desk")
    blocked = {c.why for c in pick.islands.cells() if c.weight == 0}
    assert "'rail' is in the way" in blocked and "'block' is in the way" in blocked
    rng = np.random.default_rng(0)
    geometry = context.geometry
    statics = [f for f in footprints_on(geometry, "desk", geometry.X_WO_start) if not f.movable]
    for _ in range(40):
        theta = pick.sample_theta(rng)
        assert pick.p.edges[int(theta["edge"])] == "+y"  # the rail closes -y; the tub is +y
        island = pick.island(theta, rng)
        assert not isinstance(island, str), island
        assert blocking(statics, island.position("dish")[:2], pick.radius) is None


def test_without_the_rail_pick_still_prefers_the_side_of_the_goal(tmp_path):
    # The tub is beside the +y edge, as the bin of scenario (a) is beside -y: mirrored.
    _, skills = _skills(tmp_path, rail=False)
    pick = skills[SkillId("pick")]
    rng = np.random.default_rng(1)
    edges = [pick.p.edges[int(pick.sample_theta(rng)["edge"])] for _ in range(200)]
    assert edges.count("+y") > 2 * edges.count("-y"), edges.count("+y")
    assert edges.count("-y") > 0  # the far side is still explored


def test_a_movable_jar_in_the_way_is_moved_clear_in_the_island(desk):
    _, skills = desk
    pick = skills[SkillId("pick")]
    theta = {"edge": 1.0, "along_m": 0.55, "overhang_m": 0.06}  # +y, right at the jar
    island = pick.island(theta, np.random.default_rng(0))
    assert not isinstance(island, str), island
    moved = np.linalg.norm(island.position("jar")[:2] - np.array([0.55, 0.4]))
    assert moved > 0.1
    gap = np.linalg.norm(island.position("jar")[:2] - island.position("dish")[:2])
    assert gap > 0.11 + 0.035 + pick.p.clearance_m


def test_push_refuses_what_no_push_reaches_and_names_what_is_in_the_way(desk):
    context, skills = desk
    push = skills[SkillId("push")]
    start = context.start_state()
    from mosaic_spec.spec.compile_conditions import compile_condition

    goal = compile_condition(context.task.task.goal, context.geometry)
    refused = push.precheck(start, goal)
    assert refused is not None and refused[0] is Reason.NOT_APPLICABLE
    assert "no pose of 'dish' on 'desk'" in refused[1]
    assert push.precheck(start, goal) == refused  # cached: the same answer, no re-sampling
    behind_jar = start.with_objects(dish=np.array([0.55, 0.3, 0.76, 1, 0, 0, 0]))
    refused = push.precheck(start, behind_jar)
    assert refused is not None and "'jar'" in refused[1], refused


def test_rearrange_is_left_out_without_anything_it_may_move(tmp_path):
    # The dish is too wide for its jaws and the block is movable: false: it has nothing to
    # do in this task, so it is never built (and never called).
    _, skills = _skills(tmp_path, jar=False)
    assert SkillId("rearrange") not in skills and SkillId("pick") in skills


def test_a_rollout_that_moves_an_immovable_object_is_disturbed(tmp_path):
    # The block starts 3 cm above the desk: it drops, and whatever the goal says the
    # rollout fails as disturbed.
    context, _ = _skills(tmp_path, extra="")
    start = context.start_state()
    X = np.array(start.X_WO["block"])
    X[2] += 0.03
    rollout = context.sim.hold(start.with_objects(block=X), 0.5)
    assert not rollout.ok and rollout.reason is Reason.DISTURBED, rollout.message
    assert "'block' is movable: false" in rollout.message


def test_rearrange_clears_the_can_of_scenario_d_from_the_start():
    from mosaic_spec.runtime.task import TaskRef, open_task

    task = open_task(TaskRef.of(TASKS / "plate_transport_blocked.yaml"))
    rearrange = task.skills[SkillId("rearrange")]
    assert rearrange.is_generator
    rng = np.random.default_rng(3)
    results = [rearrange.generate(None, rearrange.sample_theta(rng), rng) for _ in range(2)]
    done = [r for r in results if r.ok]
    assert done, [r.message for r in results]
    result = done[0]
    assert result.start is not None and result.end is not None
    # It starts at the task's start, so its island joins the start with no connector.
    assert np.allclose(result.start.X_WO["can"], task.start.X_WO["can"])
    assert np.linalg.norm(result.end.position("can") - task.start.position("can")) > 0.1
    assert np.linalg.norm(result.end.position("plate") - task.start.position("plate")) < 0.01


def test_a_plate_already_at_the_edge_has_its_blocker_moved_clear(tmp_path):
    # The dish starts overhanging the +y edge by 6 cm, 0.5 cm from the jar.
    context, skills = _skills(tmp_path)
    start = context.start_state()
    X = np.array(start.X_WO["dish"])
    X[:2] = [0.70, 0.40]
    island = skills[SkillId("pick")]._cleared_island(X, "+y", 0.70, 0.06, np.random.default_rng(0))
    assert not isinstance(island, str), island
    assert np.allclose(island.position("dish"), X[:3])
    assert np.linalg.norm(island.position("jar")[:2] - np.array([0.55, 0.4])) > 0.1
