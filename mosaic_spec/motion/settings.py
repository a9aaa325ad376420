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
        velocity_fraction: Share of each joint's velocity limit that timed paths use (PD
            tracking lags on fast moves; the optimiser used the same half).
        acceleration_rad_s2: Joint acceleration limit of timed paths, rad/s^2, for models
            that declare none. 3 rad/s^2 reaches half the UR10e's shoulder speed in 0.35 s;
            the PD-tracked arm follows it within a few millimetres.
        path_step_rad: Largest joint step between the clearance checks of a straight
            joint-space segment. At the UR10e's 1.3 m reach, 0.02 rad moves the tool 2.6 cm
            at most, and a sample that clears by 1 cm has the neighbouring ones clear of
            contact for any link closer to the shoulder.
        end_zone_rad: Near a path's own ends the check asks only ``check_distance_m``: a
            motion starts beside what the last one touched.
        kto_fallback: Run KinematicTrajectoryOptimization when no straight or lifted
            joint path is clear (slow: up to ``major_iterations`` SNOPT iterations).
    """

    min_distance_m: float = 0.01
    check_distance_m: float = 0.003
    collision_samples: int = 50
    check_samples: int = 300
    control_points: int = 10
    major_iterations: int = 60
    ik_restarts: int = 8
    velocity_fraction: float = 0.5
    acceleration_rad_s2: float = 3.0
    path_step_rad: float = 0.02
    end_zone_rad: float = 0.1
    kto_fallback: bool = True
