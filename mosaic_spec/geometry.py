"""Rigid-transform helpers in plain numpy.

``spec`` must not import pydrake (validation and schema export stay fast), yet
conditions and regions need a little SE(3) arithmetic. These helpers follow
Drake's conventions: roll-pitch-yaw is extrinsic X-Y-Z (``R = Rz @ Ry @ Rx``)
and quaternions are ``[w, x, y, z]``.

A pose is a 7-vector ``[x, y, z, qw, qx, qy, qz]`` (metres, unit quaternion).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "FloatArray",
    "compose",
    "identity_pose",
    "pose_from_rotation",
    "quat_angle",
    "quat_from_rotation",
    "quat_from_rpy",
    "quat_multiply",
    "rotation_from_quat",
    "rotation_from_rpy",
    "rpy_from_quat",
    "transform_point",
    "yaw_of",
]

FloatArray = NDArray[np.float64]


def identity_pose() -> FloatArray:
    """The pose of a frame coincident with its parent."""
    return np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


def rotation_from_rpy(rpy: FloatArray | list[float] | tuple[float, ...]) -> FloatArray:
    """Rotation matrix from roll, pitch, yaw in radians (extrinsic X-Y-Z, as Drake)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rotation_from_quat(q_wxyz: FloatArray) -> FloatArray:
    """Rotation matrix of a quaternion ``[w, x, y, z]``; it is normalised first."""
    w, x, y, z = np.asarray(q_wxyz, dtype=float) / np.linalg.norm(q_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_rotation(R: FloatArray) -> FloatArray:
    """Unit quaternion ``[w, x, y, z]`` with ``w >= 0`` of a rotation matrix."""
    m = np.asarray(R, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s,
                      (m[1, 0] - m[0, 1]) / s])
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = np.array([(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s,
                      (m[0, 2] + m[2, 0]) / s])
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = np.array([(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s,
                      (m[1, 2] + m[2, 1]) / s])
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = np.array([(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s,
                      (m[1, 2] + m[2, 1]) / s, 0.25 * s])
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def quat_from_rpy(rpy: FloatArray | list[float] | tuple[float, ...]) -> FloatArray:
    """Quaternion ``[w, x, y, z]`` of roll, pitch, yaw in radians."""
    return quat_from_rotation(rotation_from_rpy(rpy))


def rpy_from_quat(q_wxyz: FloatArray) -> FloatArray:
    """Roll, pitch, yaw in radians of a quaternion (pitch in [-pi/2, pi/2])."""
    R = rotation_from_quat(q_wxyz)
    pitch = -np.arcsin(np.clip(R[2, 0], -1.0, 1.0))
    roll = np.arctan2(R[2, 1], R[2, 2])
    yaw = np.arctan2(R[1, 0], R[0, 0])
    return np.array([roll, pitch, yaw])


def quat_multiply(a: FloatArray, b: FloatArray) -> FloatArray:
    """Hamilton product ``a * b`` of two ``[w, x, y, z]`` quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_angle(a: FloatArray, b: FloatArray) -> float:
    """The angle in radians of the rotation between two orientations, in [0, pi]."""
    dot = abs(float(np.dot(a, b)) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(2.0 * np.arccos(np.clip(dot, 0.0, 1.0)))


def pose_from_rotation(p: FloatArray, R: FloatArray) -> FloatArray:
    """Pose 7-vector from a position and a rotation matrix."""
    return np.concatenate([np.asarray(p, dtype=float), quat_from_rotation(R)])


def compose(X_AB: FloatArray, X_BC: FloatArray) -> FloatArray:
    """``X_AC = X_AB * X_BC`` for pose 7-vectors."""
    R_AB = rotation_from_quat(X_AB[3:])
    p = X_AB[:3] + R_AB @ X_BC[:3]
    q = quat_multiply(X_AB[3:], X_BC[3:])
    q /= np.linalg.norm(q)
    return np.concatenate([p, q if q[0] >= 0 else -q])


def transform_point(X_AB: FloatArray, p_B: FloatArray) -> FloatArray:
    """A point measured in B, expressed in A."""
    return X_AB[:3] + rotation_from_quat(X_AB[3:]) @ np.asarray(p_B, dtype=float)


def yaw_of(q_wxyz: FloatArray) -> float:
    """Heading of the body x-axis projected onto the world x-y plane, in radians."""
    R = rotation_from_quat(q_wxyz)
    return float(np.arctan2(R[1, 0], R[0, 0]))
