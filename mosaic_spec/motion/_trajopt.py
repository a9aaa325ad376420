"""Collision-free arm trajectories by KinematicTrajectoryOptimization (SNOPT)."""

from __future__ import annotations

import numpy as np
from pydrake.math import BsplineBasis
from pydrake.multibody.inverse_kinematics import MinimumDistanceLowerBoundConstraint
from pydrake.planning import KinematicTrajectoryOptimization
from pydrake.solvers import SnoptSolver, SolverOptions
from pydrake.trajectories import BsplineTrajectory

from mosaic_spec import deadline
from mosaic_spec.geometry import FloatArray
from mosaic_spec.motion._planning_plant import PlanningPlant
from mosaic_spec.motion.settings import MotionSettings
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["solve_kto"]


def solve_kto(planning: PlanningPlant, settings: MotionSettings, q_gripper: FloatArray,
              q0: FloatArray, q1: FloatArray, via: list[FloatArray], max_duration_s: float
              ) -> tuple[JointTrajectory | None, str]:
    """A KinematicTrajectoryOptimization of the arm from ``q0`` through ``via`` to ``q1``.

    Duration and path-length costs, position and velocity limits, and a minimum
    distance at ``settings.collision_samples`` points along the path; the gripper
    stays at ``q_gripper``. The initial guess is the piecewise-linear path through
    the waypoints.

    Returns:
        The arm-only trajectory, or None and why the solver failed.
    """
    plant = planning.plant
    arm_idx = planning.arm_indices()
    n = plant.num_positions()
    q_full0 = planning.q_full(q0, q_gripper)
    q_full1 = planning.q_full(q1, q_gripper)
    kto = KinematicTrajectoryOptimization(n, settings.control_points, 4, 2.0)
    prog = kto.get_mutable_prog()
    kto.AddDurationCost(1.0)
    kto.AddPathLengthCost(1.0)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    fixed = np.setdiff1d(np.arange(n), arm_idx)
    lo, hi = lo.copy(), hi.copy()
    lo[fixed] = hi[fixed] = q_full0[fixed]
    kto.AddPositionBounds(lo, hi)
    v_hi = plant.GetVelocityUpperLimits().copy()
    # Keep well inside the limits: PD tracking lags on fast moves.
    v_hi = 0.5 * np.where(np.isfinite(v_hi), v_hi, 1.0)
    kto.AddVelocityBounds(-v_hi, v_hi)
    kto.AddDurationConstraint(0.3, max_duration_s)
    kto.AddPathPositionConstraint(q_full0, q_full0, 0.0)
    kto.AddPathPositionConstraint(q_full1, q_full1, 1.0)
    zeros = np.zeros(n)
    kto.AddPathVelocityConstraint(zeros, zeros, 0.0)
    kto.AddPathVelocityConstraint(zeros, zeros, 1.0)
    constraint = MinimumDistanceLowerBoundConstraint(
        plant, settings.min_distance_m, planning.plant_context, None, 0.01)
    for s in np.linspace(0.0, 1.0, settings.collision_samples)[1:-1]:
        kto.AddPathPositionConstraint(constraint, float(s))
    knots = [q_full0, *[planning.q_full(v, q_gripper) for v in via], q_full1]
    kto.SetInitialGuess(_guess_spline(kto, np.array(knots), 2.0))
    options = SolverOptions()
    solver = SnoptSolver()
    # This SNOPT ignores "Time limit" (measured: 7 s against a 2 s limit), so the wall
    # time is bounded through the iteration count, at ~35 ms per major iteration; and it
    # cannot be stopped midway, so close to the call's deadline it gets what fits.
    options.SetOption(solver.solver_id(), "Major iterations limit",
                      _iterations_that_fit(settings.major_iterations))
    result = solver.Solve(prog, None, options)
    if not result.is_success():
        return None, (f"KinematicTrajectoryOptimization failed "
                      f"({result.get_solution_result().name})")
    spline = kto.ReconstructTrajectory(result)
    T = spline.end_time()
    times = np.linspace(0.0, T, max(8, int(T / 0.05)))
    q_arm = np.array([spline.value(t).ravel()[arm_idx] for t in times])
    return JointTrajectory(times, q_arm, len(arm_idx)), ""


_MAJOR_ITERATION_S = 0.035
"""Wall time of one SNOPT major iteration of these programs, measured on an idle machine
(a loaded one is slower, and a cut run then ends somewhat past the deadline)."""


def _iterations_that_fit(limit: int) -> int:
    """``limit``, or fewer when the running call's deadline comes sooner (at least one)."""
    left = deadline.remaining_s()
    if left is None:
        return limit
    return max(1, min(limit, int(left / _MAJOR_ITERATION_S)))


def _guess_spline(kto: KinematicTrajectoryOptimization, knots: FloatArray,
                  duration: float) -> BsplineTrajectory:
    """A B-spline through ``knots`` (rows), piecewise-linearly resampled to the control points."""
    n_cp = kto.num_control_points()
    s_knots = np.linspace(0.0, 1.0, len(knots))
    s_cp = np.linspace(0.0, 1.0, n_cp)
    control = np.column_stack([np.interp(s_cp, s_knots, knots[:, j])
                               for j in range(knots.shape[1])]).T
    basis = BsplineBasis(kto.basis().order(),
                         [duration * k for k in kto.basis().knots()])
    return BsplineTrajectory(basis, control)
