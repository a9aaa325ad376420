"""Types shared by the push skill, its demonstrations and its evaluation.

A *controller* (the scripted expert or the diffusion policy) sees the table plane
only: each control tick it gets the last two observations and names pusher
positions; ``executor.PushExecutor`` turns those into arm commands.

Observation, shape (10,), world frame, metres: plate x, y, cos yaw, sin yaw; target
x, y, cos yaw, sin yaw; pusher (fingertip centre) x, y.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from mosaic_spec.geometry import FloatArray, yaw_of
from mosaic_spec.reasons import Reason
from mosaic_spec.sdk import tool_down
from mosaic_spec.spec.free_space import Footprint, blocking, footprints_on, path_blocker
from mosaic_spec.spec.task_geometry import TaskGeometry, TopFace
from mosaic_spec.state import WorldState

if TYPE_CHECKING:
    from mosaic_spec.sim.rollout import Rollout

__all__ = ["OBS_DIM", "PushController", "PushOutcome", "PushSettings", "PushSpace", "face_yaw",
           "jaw_faces", "observation", "target_box", "tool_down", "unit"]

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


def face_yaw(pusher_xy: FloatArray, plate_xy: FloatArray, near: float, *,
             period_rad: float = math.pi / 2, offset_rad: float = 0.0) -> float:
    """Tool yaw that turns the pushing face of the closed jaws towards the plate centre.

    The closed jaws are a prism whose cross-section repeats every ``period_rad`` of tool
    yaw: a quarter turn for square jaws (the shipped ur10e gripper's are 3 x 3 cm), a half
    turn otherwise (:func:`jaw_faces` reads both numbers from the jaws). Of the equivalent
    yaws, the one nearest ``near`` is returned, so the wrist never turns more than half a
    period per call.

    Args:
        pusher_xy: The fingertips' centre, world x-y, metres.
        plate_xy: The plate's centre, world x-y, metres.
        near: The yaw to stay close to, radians.
        period_rad: How often the jaws' cross-section repeats in yaw, radians.
        offset_rad: The yaw, from the tool's x axis, of the direction the pushing face
            looks along, radians.
    """
    d = plate_xy - pusher_xy
    base = math.atan2(d[1], d[0]) + offset_rad
    return base + period_rad * round((near - base) / period_rad)


def jaw_faces(half_width_m: float, half_thickness_m: float) -> tuple[float, float]:
    """The ``period_rad`` and ``offset_rad`` of :func:`face_yaw` for closed jaws of these
    half extents (across the jaws along the tool's x, along the closing axis y): square
    jaws repeat every quarter turn; otherwise every half turn, and the axis of the larger
    extent points at the plate, so that the contact distance (the plate's radius plus the
    larger half extent) is the pusher's along the push."""
    if math.isclose(half_width_m, half_thickness_m, abs_tol=1e-6):
        return math.pi / 2, 0.0
    return math.pi, (math.pi / 2 if half_thickness_m > half_width_m else 0.0)


@dataclass
class PushSpace:
    """Whether a straight push is free: the plate's target and path, and the pusher's.

    The expert and the policy push the plate roughly along the straight line from where it
    lies to its target, with the pusher behind it; a push whose line passes through a
    fixture or another object fails in the simulation (in scenario (b), 12 of 40 pushes
    before this check ended in a collision or a disturbed mug). Answers are cached by the
    poses involved, rounded to 1 mm: the planner asks the same pairs again and again.

    Attributes:
        geometry: The task's geometry.
        obj: The plate.
        fixture: The table.
        radius: The plate's radius, metres.
        contact_distance: Plate centre to pusher centre at contact, metres.
        approach_gap: Gap between pusher and rim at the first contact point, metres.
        clearance_m: Least gap between the plate (or the pusher's wrist) and anything else.
        wrist_radius_m: Radius around the pusher that must pass free, metres: the robot
            model's ``hand_radius_m`` (the hand's radius about the tool axis with the
            planner's clearance).
    """

    geometry: TaskGeometry
    obj: str
    fixture: str
    radius: float
    contact_distance: float
    approach_gap: float
    clearance_m: float
    wrist_radius_m: float
    _cache: dict[tuple[object, ...], str | None] = field(default_factory=dict)

    def _others(self, X_WO: Mapping[str, FloatArray]) -> list[Footprint]:
        return footprints_on(self.geometry, self.fixture, X_WO, exclude=(self.obj,))

    def blocked(self, state: WorldState, target_xy: FloatArray) -> str | None:
        """Why a straight push of the plate from where it lies in ``state`` to
        ``target_xy`` cannot be free, naming what is in the way; None if it can."""
        plate = np.asarray(state.X_WO[self.obj][:2], dtype=float)
        target = np.asarray(target_xy, dtype=float)
        key = (tuple(np.round(target, 3)),
               tuple((n, tuple(np.round(X[:2], 3))) for n, X in sorted(state.X_WO.items())))
        if key not in self._cache:
            if len(self._cache) > 20000:
                self._cache.clear()
            self._cache[key] = self._blocked(state.X_WO, plate, target)
        return self._cache[key]

    def _blocked(self, X_WO: Mapping[str, FloatArray], plate: FloatArray,
                 target: FloatArray) -> str | None:
        others = self._others(X_WO)
        where = np.round(target, 3).tolist()
        hit = blocking(others, target, self.radius + self.clearance_m)
        if hit is not None:
            return f"the target {where} puts '{self.obj}' where '{hit.name}' stands"
        hit = path_blocker(others, plate, target, self.radius + self.clearance_m)
        if hit is not None:
            return f"'{hit.name}' stands in the straight push of '{self.obj}' to {where}"
        u = unit(target - plate)
        behind = self.contact_distance + self.approach_gap
        hit = path_blocker(others, plate - behind * u, target - self.contact_distance * u,
                           self.wrist_radius_m)
        if hit is not None:
            return f"'{hit.name}' stands in the pusher's way for a push to {where}"
        return None
