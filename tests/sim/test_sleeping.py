"""Sleeping bodies (``mosaic_spec.sim.sleeping``) on a tiny scene of scenario (a)'s robot and
table: a plate the calls act on, a pillar standing under the tool, a can in the far corner
and a can let go in mid-air."""

from __future__ import annotations

import numpy as np
import pytest

from mosaic_spec.reasons import Reason
from mosaic_spec.sim.rollout import ContactRules, Simulation
from mosaic_spec.trajectory import JointTrajectory

from ..conftest import TASKS

OBJECTS = """\
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.6, -0.2, 0.76]}
      friction: 0.4
    pillar:                                   # under the tool, its top 26 cm below at home
      box: [0.08, 0.08, 0.3]
      mass: 0.4
      pose: {xyz: [0.78, 0.174, 0.9]}
    far_can:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [1.1, -0.45, 0.81]}
    floating_can:                             # 5 cm above the table: it falls
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [1.1, 0.45, 0.86]}
"""


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory):
    """The scene of a small task, compiled (as ``tiny.scene``: the simulation's tests reach
    the engine, not the skills' face)."""
    from types import SimpleNamespace

    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.spec.loader import load_task

    folder = tmp_path_factory.mktemp("sleeping")
    (folder / ".mosaic-root").touch()
    text = (TASKS / "plate_transport.yaml").read_text()
    start, end = text.index("  objects:\n"), text.index("  regions:\n")
    (folder / "task.yaml").write_text(text[:start] + OBJECTS + text[end:])
    return SimpleNamespace(scene=compile_scene(load_task(folder / "task.yaml")))


def _lower(start, dq: float, duration: float = 2.0) -> JointTrajectory:
    """From the start's joints, the shoulder lifted down by ``dq`` and back."""
    q0 = np.concatenate([start.q_arm, start.q_gripper])
    q1 = q0.copy()
    q1[1] += dq
    return JointTrajectory(np.array([0.0, duration / 2, duration]), np.vstack([q0, q1, q0]),
                           len(start.q_arm))


def test_who_sleeps(tiny):
    """Far and at rest: asleep. Acted on, on the swept path, or near what is awake: not."""
    sim = Simulation(tiny.scene)
    planner = sim.sleep_planner
    start = tiny.scene.start_state()
    planner.remember({"pillar": True, "far_can": True, "floating_can": True}, start)
    still = np.concatenate([start.q_arm, start.q_gripper])[None, :]
    assert planner.choose(start, ("plate",), [still]) == {"pillar", "far_can", "floating_can"}
    # The tool lowered onto the pillar: it is on the swept path.
    lowering = sim._samples(_lower(start, 0.4))
    assert planner.choose(start, ("plate",), [lowering]) == {"far_can", "floating_can"}
    # The far can acted on instead: the plate sleeps.
    planner.remember({"plate": True}, start)
    assert planner.choose(start, ("far_can",), [lowering]) == {"plate", "floating_can"}
    # Beside the awake plate, the can stays awake too.
    beside = start.with_objects(far_can=np.array([0.6, -0.2 + 0.12 + 0.05, 0.81, 1, 0, 0, 0]))
    planner.remember({"far_can": True}, beside)
    assert "far_can" not in planner.choose(beside, ("plate",), [still])
    # What the robot holds never sleeps.
    assert "far_can" not in planner.choose(start.replace(grasped="far_can"), (), [still])
    # Nothing sleeps when the simulation says so.
    assert Simulation(tiny.scene, sleeping=False)._asleep_for(
        start, ContactRules(robot_may_touch=("plate",)), None, [still]) == frozenset()


@pytest.mark.slow
def test_an_object_not_at_rest_stays_awake(tiny):
    sim = Simulation(tiny.scene)
    start = tiny.scene.start_state()
    still = np.concatenate([start.q_arm, start.q_gripper])[None, :]
    assert sim.sleep_planner.choose(start, ("plate",), [still]) == {"pillar", "far_can"}
    assert sim.sleep_planner.probes == 1
    sim.sleep_planner.choose(start, ("plate",), [still])
    assert sim.sleep_planner.probes == 1  # remembered per pose


@pytest.mark.slow
def test_sleeping_gives_the_free_verdict_and_end(tiny):
    sim = Simulation(tiny.scene)
    start = tiny.scene.start_state()
    rules = ContactRules(robot_may_touch=("plate",))
    free = sim.run(start, _lower(start, 0.05), rules=rules, sleeping=False)
    slept = sim.run(start, _lower(start, 0.05), rules=rules)
    assert free.asleep == () and slept.asleep == ("far_can", "pillar") and slept.woken == ()
    assert free.ok and slept.ok
    for name in ("plate", "pillar", "far_can"):
        assert np.linalg.norm(free.end.position(name) - slept.end.position(name)) < 1e-3
    # A sleeper keeps its pose to the bit; the falling can fell in both.
    assert slept.end.X_WO["far_can"].tobytes() == start.X_WO["far_can"].tobytes()
    assert abs(free.end.position("floating_can")[2] - slept.end.position("floating_can")[2]) \
        < 1e-3


@pytest.mark.slow
def test_a_sleeper_something_comes_near_is_woken_and_the_rollout_runs_again(tiny, monkeypatch):
    sim = Simulation(tiny.scene)
    start = tiny.scene.start_state()
    rules = ContactRules(robot_may_touch=("plate",))
    # Put the pillar under the tool to sleep all the same, as a default cannot foresee.
    monkeypatch.setattr(sim.sleep_planner, "choose",
                        lambda *a: frozenset({"pillar", "far_can"}))
    free = sim.run(start, _lower(start, 0.4), rules=rules, sleeping=False)
    slept = sim.run(start, _lower(start, 0.4), rules=rules)
    assert free.reason is Reason.COLLISION and "pillar" in free.message
    assert slept.woken == ("pillar",) and slept.asleep == ("far_can",)
    assert slept.resimulated_s > 0
    assert (slept.ok, slept.reason, slept.message) == (free.ok, free.reason, free.message)


@pytest.mark.slow
def test_a_closed_loop_sleeps_only_when_it_can_restart(tiny, monkeypatch):
    sim = Simulation(tiny.scene)
    start = tiny.scene.start_state()
    rules = ContactRules(robot_may_touch=("plate",))
    monkeypatch.setattr(sim.sleep_planner, "choose", lambda *a: frozenset({"pillar"}))
    restarts = []

    def restart():
        restarts.append(1)
        return lambda t, state: None

    without = sim.run_closed_loop(start, _lower(start, 0.4), lambda t, s: None, rules=rules)
    assert without.asleep == () and without.woken == ()
    with_restart = sim.run_closed_loop(start, _lower(start, 0.4), lambda t, s: None,
                                       rules=rules, restart=restart)
    assert restarts == [1] and with_restart.woken == ("pillar",)
    assert (with_restart.reason, with_restart.message) == (without.reason, without.message)


@pytest.mark.slow
def test_the_end_to_end_replay_and_the_rest_check_keep_every_body_free(tiny):
    from mosaic_spec.sim.replay import replay_chain

    sim = Simulation(tiny.scene)
    start = tiny.scene.start_state()
    replay = replay_chain(sim, start, [_lower(start, 0.05, 1.0)], settle_s=0.1)
    assert replay.asleep == ()
    assert sim.hold(start, 0.1).asleep == ()
