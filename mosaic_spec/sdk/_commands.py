"""Helpers shared by the built-in skills: assembling commanded trajectories."""

from __future__ import annotations

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["CommandBuilder"]


class CommandBuilder:
    """Builds a robot command trajectory (arm + gripper) from arm motions and jaw moves.

    Args:
        q_arm: Arm joints at the start, radians.
        q_gripper: Gripper joints at the start, metres.
    """

    def __init__(self, q_arm: FloatArray, q_gripper: FloatArray) -> None:
        self._n_arm = len(q_arm)
        self._t = [0.0]
        self._q = [np.concatenate([q_arm, q_gripper])]

    @property
    def q_arm(self) -> FloatArray:
        """Arm joints at the end so far."""
        return self._q[-1][: self._n_arm]

    @property
    def q_gripper(self) -> FloatArray:
        """Gripper joints at the end so far."""
        return self._q[-1][self._n_arm:]

    @property
    def duration(self) -> float:
        """Length so far, seconds."""
        return self._t[-1]

    def move(self, arm: JointTrajectory) -> CommandBuilder:
        """Append an arm motion (its first knot is taken to be the current arm); jaws stay."""
        t0 = self._t[-1] - float(arm.t[0])
        grip = self.q_gripper
        for t, q in zip(arm.t[1:], arm.q[1:], strict=True):
            self._t.append(float(t) + t0)
            self._q.append(np.concatenate([q, grip]))
        return self

    def grip(self, opening: float, duration: float) -> CommandBuilder:
        """Move every jaw to ``opening`` (metres from the centre) over ``duration``; arm stays."""
        q = self._q[-1].copy()
        q[self._n_arm:] = opening
        self._t.append(self._t[-1] + duration)
        self._q.append(q)
        return self

    def hold(self, duration: float) -> CommandBuilder:
        """Keep the last command for ``duration`` seconds."""
        self._t.append(self._t[-1] + duration)
        self._q.append(self._q[-1].copy())
        return self

    def build(self) -> JointTrajectory:
        """The command trajectory so far."""
        return JointTrajectory(np.array(self._t), np.array(self._q), self._n_arm)
