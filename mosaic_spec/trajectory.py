"""``JointTrajectory``: a timed sequence of robot command vectors, plain numpy.

The command vector is ``[arm joints..., gripper joints...]`` (radians, metres).
Skills return one; rollouts interpolate it (shape-preserving cubic, which does
not overshoot during holds) and track it with the plant's joint PD control. A
closed-loop rollout commands its segments as straight lines between knots instead, and
the trajectory it records says so (``linear``), so that a replay commands what it did.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mosaic_spec.geometry import FloatArray

__all__ = ["JointTrajectory", "concatenate", "linear_runs"]


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """Knots of a commanded joint trajectory.

    Attributes:
        t: Knot times in seconds from the trajectory's start, strictly increasing, shape (N,).
        q: Command vectors at the knots, shape (N, n_cmd).
        n_arm: How many leading entries of a command vector are arm joints.
        linear: Which of the N-1 intervals between knots are commanded as straight lines
            (first-order hold) rather than by the shape-preserving cubic: True for all,
            False for none, or one flag per interval (:attr:`linear_mask`). A closed-loop
            rollout's record is linear: the two interpolations track differently (measured
            on a record of three quick arm sweeps: replayed as lines, the arm follows the
            rollout to 1e-5 rad; as a cubic, 0.01 rad off at the median sample).
    """

    t: FloatArray
    q: FloatArray
    n_arm: int
    linear: bool | Sequence[bool] | np.ndarray = False

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=float)
        q = np.array(self.q, dtype=float)
        if t.ndim != 1 or q.ndim != 2 or q.shape[0] != t.shape[0] or t.shape[0] < 2:
            raise ValueError(f"need N>=2 knots with t (N,) and q (N, n); got {t.shape}, {q.shape}")
        if np.any(np.diff(t) <= 0):
            raise ValueError("knot times must increase strictly")
        flags = np.asarray(self.linear, dtype=bool)
        if flags.ndim == 0:
            flags = np.full(len(t) - 1, bool(flags))
        if flags.shape != (len(t) - 1,):
            raise ValueError(f"need one linear flag per interval ({len(t) - 1}); "
                             f"got {flags.shape}")
        for array in (t, q, flags):
            array.setflags(write=False)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "linear", flags)

    @property
    def linear_mask(self) -> np.ndarray:
        """One flag per interval between knots: commanded as a straight line."""
        return np.asarray(self.linear, dtype=bool)

    @property
    def duration(self) -> float:
        """Length in seconds."""
        return float(self.t[-1] - self.t[0])

    @property
    def start(self) -> FloatArray:
        """First command vector."""
        return self.q[0]

    @property
    def end(self) -> FloatArray:
        """Last command vector."""
        return self.q[-1]

    def arm(self) -> FloatArray:
        """Arm part of every knot, shape (N, n_arm)."""
        return self.q[:, : self.n_arm]

    def shifted(self, dt: float) -> JointTrajectory:
        """The same knots, ``dt`` seconds later."""
        return JointTrajectory(self.t + dt, self.q, self.n_arm, self.linear_mask)

    @classmethod
    def through(cls, waypoints: Sequence[FloatArray], durations: Sequence[float],
                n_arm: int) -> JointTrajectory:
        """Knots at the given waypoints, each reached ``durations[i]`` after the one before."""
        if len(durations) != len(waypoints) - 1:
            raise ValueError("need one duration per segment")
        t = np.concatenate([[0.0], np.cumsum(durations)])
        return cls(t, np.vstack(waypoints), n_arm)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict, at full precision: a plan replayed from knots rounded to 1e-6
        diverged from its in-process verification (a held plate slipped out)."""
        data: dict[str, Any] = {"t": self.t.tolist(), "q": self.q.tolist(),
                                "n_arm": self.n_arm}
        runs = linear_runs(self.linear_mask)
        if runs:
            data["linear"] = runs
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> JointTrajectory:
        """Inverse of :meth:`to_json` (without ``linear``, every interval is a cubic's)."""
        t = np.asarray(data["t"])
        flags = np.zeros(max(len(t) - 1, 0), dtype=bool)
        for first, end in data.get("linear") or []:
            flags[int(first):int(end)] = True
        return cls(t, np.asarray(data["q"]), int(data["n_arm"]), flags)


def linear_runs(mask: np.ndarray) -> list[list[int]]:
    """The runs of True in an interval mask, as ``[first, end)`` index pairs."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return [[int(a), int(b)] for a, b in zip(np.flatnonzero(edges == 1),
                                             np.flatnonzero(edges == -1), strict=True)]


def concatenate(parts: Iterable[JointTrajectory], pause_s: float = 0.0) -> JointTrajectory:
    """Join trajectories end to start; knots that repeat the previous end are merged.

    Args:
        parts: Trajectories, each starting where the previous one ended.
        pause_s: Hold added between consecutive parts, seconds.
    """
    times: list[FloatArray] = []
    knots: list[FloatArray] = []
    flags: list[np.ndarray] = []
    offset = 0.0
    n_arm = None
    for part in parts:
        n_arm = part.n_arm if n_arm is None else n_arm
        t = part.t - part.t[0] + offset
        q = part.q
        if times:
            t = t + pause_s
            if pause_s == 0.0:
                # The previous end stands for this first knot: the intervals stay as many.
                t, q = t[1:], q[1:]
            else:
                flags.append(np.zeros(1, dtype=bool))  # the pause, a hold
        times.append(t)
        knots.append(q)
        flags.append(part.linear_mask)
        offset = float(t[-1]) if len(t) else offset
    if n_arm is None:
        raise ValueError("nothing to concatenate")
    return JointTrajectory(np.concatenate(times), np.vstack(knots), n_arm,
                           np.concatenate(flags))
