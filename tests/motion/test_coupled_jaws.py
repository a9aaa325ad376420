"""Jaws that the model couples (the Panda's mimic finger) in the planning plant.

A state read from the simulation keeps the Panda's fingers a few micrometres apart. The
planning plant has Drake's coupler constraint, so an IK that held the jaws exactly where
the state has them had no solution at all: every Panda transport failed its release IK.
"""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from ..conftest import TASKS

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def panda():
    """The Panda task's scene and its motion planner (the engines themselves: this tests
    the planning plant, not the skills' face)."""
    from types import SimpleNamespace

    from mosaic_spec.motion.planner import MotionPlanner
    from mosaic_spec.scene.compiler import compile_scene
    from mosaic_spec.spec.loader import load_task

    loaded = load_task(TASKS / "panda_plate_transport.yaml")
    scene = compile_scene(loaded)
    return SimpleNamespace(scene=scene, motion=MotionPlanner(loaded, scene.geometry))


def test_a_mimic_jaw_follows_its_driver_even_when_the_command_lists_it(panda):
    robot = panda.scene.robot
    q_command = np.concatenate([robot.home_q, [0.00742195, 0.00742461]])
    assert robot.coupled_positions(q_command) == {"panda_finger_joint2": pytest.approx(
        0.00742195)}


def test_ik_holds_measured_fingers_that_are_micrometres_apart(panda):
    start = panda.scene.start_state()
    measured = start.replace(q_gripper=np.array([0.00742195, 0.00742461]))
    X_WT = panda.motion.tool_pose(start)
    target = RigidTransform(RotationMatrix(X_WT.rotation()),
                            X_WT.translation() + np.array([0.0, -0.05, 0.05]))
    answer = panda.motion.ik(measured, target, np.random.default_rng(0), restarts=2)
    assert answer.ok, answer.message
