"""Tolerances and budgets of motion queries."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["MotionSettings"]


@dataclass(frozen=True)
class MotionSettings:
    """Tolerances and budgets of motion queries.

    Attributes:
        min_distance_m: Clearance the optimiser keeps from obstacles (1 cm).
        check_distance_m: Clearance the dense check demands; below the optimiser's
            bound so that its own solutions pass, above zero so that grazing fails.
        collision_samples: Points along the path with a distance constraint. Measured:
            25 samples left 6 of 10 "solved" paths in collision, 50 left 1 of 10.
        check_samples: Points of the dense check after solving (300, six per constrained
            sample, to catch the paths that collide between the solver's samples).
        control_points: B-spline control points (10 measured at 0.15 s median).
        major_iterations: SNOPT's major iteration limit per solve, which bounds its wall time
            (measured: an infeasible pair took 6-21 s unbounded; SNOPT here ignores a time
            limit).
        ik_restarts: Random restarts of IK after the seeded attempt.
    """

    min_distance_m: float = 0.01
    check_distance_m: float = 0.003
    collision_samples: int = 50
    check_samples: int = 300
    control_points: int = 10
    major_iterations: int = 60
    ik_restarts: int = 8
