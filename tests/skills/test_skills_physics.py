"""Pick, Transport and Rearrange on the real Drake physics of the shipped scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.reasons import Reason
from mosaic_spec.skills.pick import EdgePick, EdgePickParams
from mosaic_spec.skills.rearrange import Rearrange, RearrangeParams
from mosaic_spec.skills.transport import Transport, TransportParams
from mosaic_spec.spec.compile_conditions import compile_condition

pytestmark = pytest.mark.slow

ISLAND = {"edge": 0.0, "along_m": 0.8, "overhang_m": 0.07}  # the -y edge, beside the bin


@pytest.fixture(scope="module")
def pick(skill_context):
    return EdgePick("pick", skill_context, EdgePickParams(), ("generator",))


@pytest.fixture(scope="module")
def transport(skill_context):
    return Transport("transport", skill_context, TransportParams(), ("connector",))


@pytest.fixture(scope="module")
def held(pick):
    result = pick.generate(None, ISLAND, np.random.default_rng(0))
    assert result.ok, result.message
    return result


def test_pick_with_overhang_holds_the_plate(held, plate_scene):
    top = plate_scene.geometry.top_faces["table"].z
    assert held.end.grasped == "plate"
    assert plate_scene.geometry.lowest_z("plate", held.end.X_WO["plate"]) > top + 0.06
    assert held.simulated_s > 2.0 and held.trajectory is not None


def test_pick_in_the_middle_of_the_table_fails_with_a_reason(pick, plate_scene):
    result = pick.generate(plate_scene.start_state(), pick.sample_theta(np.random.default_rng(1)),
                           np.random.default_rng(1))
    assert not result.ok
    assert result.reason is Reason.NOT_APPLICABLE
    assert "overhangs" in result.message and "cm" in result.message


def test_transport_from_the_held_state_ends_in_the_bin(held, transport, plate_task, plate_scene):
    goal = compile_condition(plate_task.task.goal, plate_scene.geometry)
    rng = np.random.default_rng(2)
    outcomes = [transport.connect(held.end, goal, transport.sample_theta(rng), rng)
                for _ in range(2)]
    done = [r for r in outcomes if r.ok]
    assert done, [r.message for r in outcomes]
    assert plate_scene.geometry.regions["bin_interior"].contains(done[0].end.position("plate"))
    assert done[0].end.grasped is None


def test_pick_then_transport_replayed_open_loop_reaches_the_goal(held, transport, plate_task):
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.sim.replay import replay_chain
    from mosaic_spec.sim.rollout import Simulation

    fresh = compile_scene(plate_task)
    goal = compile_condition(plate_task.task.goal, fresh.geometry)
    rng = np.random.default_rng(2)
    leg = next(r for r in (transport.connect(held.end, goal, transport.sample_theta(rng), rng)
                           for _ in range(3)) if r.ok)
    assert held.trajectory is not None and leg.trajectory is not None
    rollout = replay_chain(Simulation(fresh), held.start, [held.trajectory, leg.trajectory])
    assert rollout.ok, rollout.message
    assert goal.holds(rollout.end), rollout.end


def test_rearrange_moves_the_can_and_leaves_the_plate():
    from mosaic_spec.motion.planner import MotionPlanner
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.sdk import SkillContext
    from mosaic_spec.sim.rollout import Simulation
    from mosaic_spec.spec.loader import load_task

    from ..conftest import TASKS

    loaded = load_task(TASKS / "plate_transport_movable.yaml")
    scene = compile_scene(loaded)
    context = SkillContext(scene, Simulation(scene), MotionPlanner(loaded, scene.geometry))
    skill = Rearrange("rearrange", context, RearrangeParams(), ("connector",))
    start = scene.start_state()
    X_can = start.X_WO["can"].copy()
    X_can[:2] += [-0.25, 0.6]
    rng = np.random.default_rng(0)
    result = skill.connect(start, start.with_objects(can=X_can), skill.sample_theta(rng), rng)
    assert result.ok, result.message
    assert np.linalg.norm(result.end.position("can") - X_can[:3]) < 0.03
    assert np.linalg.norm(result.end.position("plate") - start.position("plate")) < 0.005
