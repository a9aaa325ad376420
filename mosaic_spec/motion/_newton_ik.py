"""Newton steps on the tool pose: IK for a point next to one already solved.

Along a straight tool line every point is a few millimetres from the last, so a
few damped least-squares steps with the tool Jacobian reach it: about 0.2 ms per
point, where a fresh SNOPT program took 5-10 ms. The caller falls back to the
full IK when the steps do not converge (a singularity, a joint limit).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import JacobianWrtVariable

from mosaic_spec.geometry import FloatArray
from mosaic_spec.motion._planning_plant import PlanningPlant

__all__ = ["newton_pose_ik"]


def _rotation_error(R_target: np.ndarray, R_now: np.ndarray) -> FloatArray:
    """Axis times angle of the rotation from ``R_now`` to ``R_target``, world frame."""
    R_err = R_target @ R_now.T
    cos_angle = np.clip(0.5 * (np.trace(R_err) - 1.0), -1.0, 1.0)
    angle = float(np.arccos(cos_angle))
    axis = np.array([R_err[2, 1] - R_err[1, 2], R_err[0, 2] - R_err[2, 0],
                     R_err[1, 0] - R_err[0, 1]])
    if angle < 1e-9:
        return 0.5 * axis
    return axis * (angle / (2.0 * np.sin(angle))) if angle < np.pi - 1e-6 else axis


def newton_pose_ik(planning: PlanningPlant, q_seed: FloatArray, q_gripper: FloatArray,
                   X_WT: RigidTransform, *, position_tol_m: float = 3e-4,
                   angle_tol_rad: float = 5e-3, iterations: int = 12,
                   damping: float = 1e-4) -> FloatArray | None:
    """Arm joints that put the tool frame at ``X_WT``, by Newton steps from ``q_seed``.

    Args:
        planning: The planning plant of the world.
        q_seed: Arm joints to start from (a solved neighbour), radians.
        q_gripper: The gripper joints, held fixed.
        X_WT: Target pose of the tool frame.
        position_tol_m: Accepted position error.
        angle_tol_rad: Accepted orientation error.
        iterations: Most steps before giving up.
        damping: Levenberg-Marquardt damping of the least-squares step.

    Returns:
        The arm joints within the joint limits, or None if the steps did not converge.
    """
    plant, context = planning.plant, planning.plant_context
    parts = planning.parts
    frame = plant.GetFrameByName(parts.robot.tcp_frame, parts.robot_instance)
    arm = planning.arm_indices()
    lo, hi = plant.GetPositionLowerLimits()[arm], plant.GetPositionUpperLimits()[arm]
    q_full = planning.q_full(np.asarray(q_seed, dtype=float), q_gripper)
    p_target = X_WT.translation()
    R_target = X_WT.rotation().matrix()
    for _ in range(iterations + 1):
        plant.SetPositions(context, q_full)
        X_now = frame.CalcPoseInWorld(context)
        error = np.concatenate([_rotation_error(R_target, X_now.rotation().matrix()),
                                p_target - X_now.translation()])
        if (np.linalg.norm(error[3:]) <= position_tol_m
                and np.linalg.norm(error[:3]) <= angle_tol_rad):
            return np.asarray(q_full[arm], dtype=float)
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kQDot, frame,
                                              np.zeros(3), plant.world_frame(),
                                              plant.world_frame())[:, arm]
        step = J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), error)
        q_arm = np.clip(q_full[arm] + step, lo, hi)
        q_full[arm] = q_arm
    return None
