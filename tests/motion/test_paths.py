"""MotionPlanner.plan: cheap joint paths first, checked for clearance along the way."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def motion(plate_task):
    from mosaic_spec.motion.planner import MotionPlanner
    from mosaic_spec.spec.task_geometry import TaskGeometry

    return MotionPlanner(plate_task, TaskGeometry.from_task(plate_task.task))


@pytest.fixture(scope="module")
def start(plate_scene):
    return plate_scene.start_state()


def _tool_over_plate(motion, start):
    from pydrake.math import RigidTransform, RotationMatrix

    p = start.position("plate") + np.array([0.0, 0.0, 0.25])
    return RigidTransform(RotationMatrix.MakeXRotation(np.pi), p)


def test_free_move_is_a_checked_straight_path_without_the_optimiser(motion, start):
    target = motion.ik(start, _tool_over_plate(motion, start), np.random.default_rng(0))
    assert target.ok, target.message
    no_kto = dataclasses.replace(motion.settings, kto_fallback=False)
    motion.settings = no_kto
    try:
        result = motion.plan(start, target.q_arm)
    finally:
        motion.settings = dataclasses.replace(no_kto, kto_fallback=True)
    assert result.ok, result.message
    traj = result.trajectory
    np.testing.assert_allclose(traj.q[0], start.q_arm)
    np.testing.assert_allclose(traj.q[-1], target.q_arm, atol=1e-9)
    ok, why = motion.check_path(start, traj)
    assert ok, why


def test_a_path_into_the_table_is_refused_with_the_pair_named(motion, start):
    from pydrake.math import RigidTransform, RotationMatrix

    # The tool 3 cm below the table top beside the plate: reachable, but inside the table.
    inside = start.position("plate") + np.array([0.0, 0.2, -0.04])
    answer = motion.ik(start, RigidTransform(RotationMatrix.MakeXRotation(np.pi), inside),
                       np.random.default_rng(0), min_distance_m=0.0)
    assert answer.ok, answer.message
    motion.settings = dataclasses.replace(motion.settings, kto_fallback=False)
    try:
        result = motion.plan(start, answer.q_arm)
    finally:
        motion.settings = dataclasses.replace(motion.settings, kto_fallback=True)
    assert not result.ok
    assert "table" in result.message and "straight path" in result.message


def test_checker_reports_the_closest_pair(motion, start):
    d, pair = motion.clearance(start, start.q_arm, max_distance=2.0)
    assert d > 0.0
    assert pair.startswith("robot") or pair.endswith("robot")


def test_cartesian_line_keeps_the_tool_on_the_line(motion, start):
    from pydrake.math import RigidTransform

    over = motion.ik(start, _tool_over_plate(motion, start), np.random.default_rng(0))
    assert over.ok, over.message
    X0 = motion.tool_pose(start, over.q_arm)
    X1 = RigidTransform(X0.rotation(), X0.translation() + np.array([0.05, 0.02, -0.1]))
    line = motion.cartesian(start, over.q_arm, X1, speed_m_s=0.1)
    assert line.ok, line.message
    traj = line.trajectory
    assert traj.duration == pytest.approx(np.linalg.norm([0.05, 0.02, -0.1]) / 0.1)
    for k, q in enumerate(traj.q):
        X = motion.tool_pose(start, q)
        s = k / (len(traj.q) - 1)
        expected = (1 - s) * X0.translation() + s * X1.translation()
        assert np.linalg.norm(X.translation() - expected) < 1e-3
        assert np.allclose(X.rotation().matrix(), X0.rotation().matrix(), atol=1e-2)


def test_a_target_beyond_reach_fails_before_any_optimisation(motion, start):
    from pydrake.math import RigidTransform

    far = RigidTransform(np.array([3.0, 0.0, 1.0]))
    answer = motion.ik(start, far, np.random.default_rng(0))
    assert not answer.ok
    assert "beyond the arm's reach" in answer.message
    assert answer.solve_time_s < 0.05


def test_one_planning_plant_serves_every_world_through_its_frame_parameters(motion, start):
    # Clearance of the same arm pose to the plate, with the plate where it starts and then
    # moved 30 cm; and back again: the cached plant follows the state every time.
    from pydrake.math import RigidTransform, RotationMatrix

    low = RigidTransform(RotationMatrix.MakeXRotation(np.pi),
                         start.position("plate") + np.array([0.0, 0.0, 0.03]))
    over = motion.ik(start, low, np.random.default_rng(0), min_distance_m=0.0)
    assert over.ok, over.message
    moved = start.with_objects(plate=start.X_WO["plate"] + np.array([0.3, 0, 0, 0, 0, 0, 0]))
    near, pair_near = motion.clearance(start, over.q_arm, max_distance=1.0)
    far, _ = motion.clearance(moved, over.q_arm, max_distance=1.0)
    again, _ = motion.clearance(start, over.q_arm, max_distance=1.0)
    assert "plate" in pair_near
    assert far > near + 0.01  # then the closest pair is another one, farther away
    assert again == pytest.approx(near, abs=1e-9)
