"""``WorldState``: the point of the paper's state space X = Q_R x Q_O1 x ... x Q_Ok.

It is plain data (numpy, no Drake) so that conditions, planners and plan files
can use it without a compiled scene. ``mosaic_spec.scene`` reads it from and
writes it to a Drake context.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mosaic_spec.geometry import FloatArray, quat_angle

__all__ = ["StateDistanceWeights", "WorldState", "state_distance"]


@dataclass(frozen=True, eq=False)
class WorldState:
    """An immutable snapshot of the robot and every free object.

    Attributes:
        q_arm: Arm joint positions, radians, shape (n_arm,).
        q_gripper: Gripper joint positions (metres for prismatic jaws), shape (n_gripper,).
        X_WO: Pose of each free object in the world, as ``[x, y, z, qw, qx, qy, qz]``.
        grasped: Name of the object held by the gripper, or None.
    """

    q_arm: FloatArray
    q_gripper: FloatArray
    X_WO: Mapping[str, FloatArray] = field(default_factory=dict)
    grasped: str | None = None

    def __post_init__(self) -> None:
        # Arrays are copied and frozen so that a state shared between graph nodes cannot change.
        arm = np.array(self.q_arm, dtype=float)
        grip = np.array(self.q_gripper, dtype=float)
        arm.setflags(write=False)
        grip.setflags(write=False)
        poses: dict[str, FloatArray] = {}
        for name, X in self.X_WO.items():
            pose = np.array(X, dtype=float)
            if pose.shape != (7,):
                raise ValueError(f"pose of {name!r} must have 7 entries, got shape {pose.shape}")
            pose.setflags(write=False)
            poses[name] = pose
        object.__setattr__(self, "q_arm", arm)
        object.__setattr__(self, "q_gripper", grip)
        object.__setattr__(self, "X_WO", poses)

    def position(self, name: str) -> FloatArray:
        """World position of an object, metres."""
        return self.X_WO[name][:3]

    def quaternion(self, name: str) -> FloatArray:
        """World orientation of an object, ``[w, x, y, z]``."""
        return self.X_WO[name][3:]

    def with_objects(self, **X_WO: FloatArray) -> WorldState:
        """A copy with some object poses replaced."""
        poses = dict(self.X_WO)
        poses.update(X_WO)
        return WorldState(self.q_arm, self.q_gripper, poses, self.grasped)

    def replace(self, **changes: Any) -> WorldState:
        """A copy with some fields replaced."""
        values: dict[str, Any] = {
            "q_arm": self.q_arm,
            "q_gripper": self.q_gripper,
            "X_WO": self.X_WO,
            "grasped": self.grasped,
        }
        values.update(changes)
        return WorldState(**values)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (lists of floats)."""
        return {
            "q_arm": [float(v) for v in self.q_arm],
            "q_gripper": [float(v) for v in self.q_gripper],
            "X_WO": {k: [float(v) for v in X] for k, X in self.X_WO.items()},
            "grasped": self.grasped,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> WorldState:
        """Inverse of :meth:`to_json`."""
        return cls(
            q_arm=np.asarray(data["q_arm"], dtype=float),
            q_gripper=np.asarray(data["q_gripper"], dtype=float),
            X_WO={k: np.asarray(v, dtype=float) for k, v in data["X_WO"].items()},
            grasped=data.get("grasped"),
        )

    def __repr__(self) -> str:
        objs = ", ".join(f"{k}@{np.round(v[:3], 3).tolist()}" for k, v in self.X_WO.items())
        q = np.round(self.q_arm, 3).tolist()
        return f"WorldState(q_arm={q}, {objs}, grasped={self.grasped})"


@dataclass(frozen=True)
class StateDistanceWeights:
    """Weights of :func:`state_distance`.

    Attributes:
        position: Per metre of object position error. 1.0 makes 1 cm count 0.01.
        angle: Per radian of object orientation error. 0.05 makes 10 degrees count
            about like 1 cm, since the skills are far less sensitive to yaw than to position.
        joints: Per radian of arm joint error. Small, because every skill bridges the
            arm configuration with its own approach motion (see docs/architecture.md).
        grasp_mismatch: Added when one state holds an object and the other does not.
    """

    position: float = 1.0
    angle: float = 0.05
    joints: float = 0.01
    grasp_mismatch: float = 1.0


def state_distance(
    a: WorldState, b: WorldState, weights: StateDistanceWeights = StateDistanceWeights()
) -> float:
    """A weighted distance between two world states, zero iff they agree.

    Objects present in only one of the states are ignored.
    """
    total = 0.0
    for name, X_a in a.X_WO.items():
        X_b = b.X_WO.get(name)
        if X_b is None:
            continue
        total += weights.position * float(np.linalg.norm(X_a[:3] - X_b[:3]))
        total += weights.angle * quat_angle(X_a[3:], X_b[3:])
    if a.q_arm.shape == b.q_arm.shape:
        total += weights.joints * float(np.linalg.norm(a.q_arm - b.q_arm))
    if a.grasped != b.grasped:
        total += weights.grasp_mismatch
    return total
