"""Types shared by the push skill, its demonstrations and its evaluation.

A *controller* (the scripted expert or the diffusion policy) sees the table plane
only: each control tick it gets the last two observations and names pusher
positions; ``executor.PushExecutor`` turns those into arm commands.

Observation, shape (10,), world frame, metres: plate x, y, cos yaw, sin yaw; target
x, y, cos yaw, sin yaw; pusher (fingertip centre) x, y.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from pydrake.math import RotationMatrix

from mosaic_spec.geometry import FloatArray, yaw_of
from mosaic_spec.reasons import Reason
from mosaic_spec.sim.rollout import Rollout
from mosaic_spec.spec.task_geometry import TopFace
from mosaic_spec.state import WorldState

__all__ = ["OBS_DIM", "PushController", "PushOutcome", "PushSettings", "face_yaw",
           "observation", "target_box", "tool_down", "unit"]

OBS_DIM = 10


class PushController(Protocol):
    """Names pusher positions from the recent observations (the expert or the policy)."""

    def reset(self, rng: np.random.Generator) -> None:
        """Start a new push; ``rng`` is the controller's only source of randomness."""

    def act(self, history: FloatArray) -> FloatArray:
        """Pusher positions for the next ticks, world x-y metres, shape (k, 2), k >= 1.

        Args:
            history: The last two observations, oldest first, shape (2, OBS_DIM).
        """
        ...


@dataclass(frozen=True)
class PushSettings:
    """How pushes are executed; the same for demonstrations, evaluation and the skill.

    Attributes:
        control_period_s: One tick; pusher positions are 10 Hz.
        tip_height_m: Fingertips above the table top: below the 2 cm plate's rim top.
        max_step_m: Longest in-plane move per tick (0.15 m/s); longer moves are clipped.
        jump_m: A point farther than this from the last one is reached by re-approach.
        lift_m: Height of a re-approach above the pushing height (the plate is 2 cm).
        transit_speed_m_s: Speed of re-approach moves in the air.
        approach_gap_m: Gap between pusher and rim at the first contact point.
        stop_tolerance_m: The push stops once the plate centre is this close to the target.
        max_ticks: Step budget, ticks.
        backoff_m: Pull back from the plate before lifting at the end.
        retreat_lift_m: Final lift.
    """

    control_period_s: float = 0.1
    tip_height_m: float = 0.01
    max_step_m: float = 0.015
    jump_m: float = 0.04
    lift_m: float = 0.05
    transit_speed_m_s: float = 0.3
    approach_gap_m: float = 0.015
    stop_tolerance_m: float = 0.01
    max_ticks: int = 150
    backoff_m: float = 0.01
    retreat_lift_m: float = 0.1


@dataclass
class PushOutcome:
    """One executed push and the data it produced.

    Attributes:
        start: The world the rollout started from.
        target: Target plate pose in the plane ``[x, y, yaw]``.
        rollout: The simulated rollout (None when planning failed before it).
        reason: Why the push could not be executed, if so (not whether it reached the target).
        message: Detail with numbers.
        observations: Observation at every tick, shape (T, OBS_DIM).
        actions: Pusher position named at every tick, shape (T, 2).
        reapproaches: Number of lift-move-descend re-approaches.
        inference_s: Wall time of each controller call.
        solve_time_s: Wall time in IK and trajectory optimisation.
    """

    start: WorldState
    target: FloatArray
    rollout: Rollout | None
    reason: Reason | None = None
    message: str = ""
    observations: FloatArray = field(default_factory=lambda: np.zeros((0, OBS_DIM)))
    actions: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    reapproaches: int = 0
    inference_s: list[float] = field(default_factory=list)
    solve_time_s: float = 0.0

    @property
    def end(self) -> WorldState:
        """The last simulated state (the start when nothing was simulated)."""
        return self.rollout.end if self.rollout is not None else self.start


def observation(plate: FloatArray, target: FloatArray, pusher_xy: FloatArray) -> FloatArray:
    """The observation vector from a plate pose (7,), a target ``[x, y, yaw]`` and the pusher."""
    yaw = yaw_of(plate[3:])
    return np.array([plate[0], plate[1], math.cos(yaw), math.sin(yaw), target[0], target[1],
                     math.cos(target[2]), math.sin(target[2]), pusher_xy[0], pusher_xy[1]])


def target_box(face: TopFace, radius: float, overhang_edges: Sequence[str],
               max_overhang_m: float) -> tuple[FloatArray, FloatArray]:
    """Corners (x, y) of where a plate centre may be pushed to on a table face.

    The plate lies fully on the face except across ``overhang_edges`` (``"-y"``,
    ``"+x"``, ...), which it may overhang by up to ``max_overhang_m``.
    """
    lo, hi = face.lo + radius, face.hi - radius
    for axis, name in ((0, "x"), (1, "y")):
        if f"-{name}" in overhang_edges:
            lo[axis] -= max_overhang_m
        if f"+{name}" in overhang_edges:
            hi[axis] += max_overhang_m
    return lo, hi


def unit(v: FloatArray) -> FloatArray:
    """``v`` scaled to length 1 (+x for a zero vector)."""
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.array([1.0, 0.0])


def tool_down(yaw: float) -> RotationMatrix:
    """Tool z along world -z, tool x at ``yaw`` in the table plane."""
    c, s = math.cos(yaw), math.sin(yaw)
    return RotationMatrix(np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]]))


def face_yaw(pusher_xy: FloatArray, plate_xy: FloatArray, near: float) -> float:
    """Tool yaw that turns a face of the square fingers towards the plate centre.

    The closed jaws are a 3 x 3 cm square prism, so yaws are equivalent modulo 90
    degrees; of those, the one nearest ``near`` is returned, so the wrist never turns
    more than 45 degrees per call.
    """
    d = plate_xy - pusher_xy
    base = math.atan2(d[1], d[0])
    quarter = math.pi / 2
    return base + quarter * round((near - base) / quarter)
