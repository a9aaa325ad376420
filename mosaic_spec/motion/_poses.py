"""Pose helpers of the motion queries: whole-turn unwrapping and straight tool lines."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from mosaic_spec.geometry import FloatArray

__all__ = ["nearest_equivalent", "straight_line_poses"]


def nearest_equivalent(q: FloatArray, ref: FloatArray, lo: FloatArray, hi: FloatArray
                        ) -> FloatArray:
    """Each revolute angle shifted by whole turns to lie closest to ``ref``, within limits.

    UR joints turn +-2 pi, so IK may return a wrist 2 pi away from where it is;
    the optimiser then has to unwind a full turn, and mostly fails (measured: a
    transport failed at 2 s, and solved in 0.29 s once unwrapped).
    """
    out = np.array(q, dtype=float)
    for i in range(len(out)):
        turns = np.round((ref[i] - out[i]) / (2 * np.pi))
        candidate = out[i] + 2 * np.pi * turns
        if lo[i] <= candidate <= hi[i]:
            out[i] = candidate
    return out


def straight_line_poses(X_start: RigidTransform, X_end: RigidTransform,
                        steps: int) -> list[RigidTransform]:
    """Tool poses along the straight line from ``X_start`` to ``X_end`` (orientation slerped)."""
    q0 = X_start.rotation().ToQuaternion()
    q1 = X_end.rotation().ToQuaternion()
    poses = []
    for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
        p = (1 - s) * X_start.translation() + s * X_end.translation()
        poses.append(RigidTransform(RotationMatrix(q0.slerp(s, q1)), p))
    return poses
