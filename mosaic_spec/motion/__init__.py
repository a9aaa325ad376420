"""Motion queries in the world of a state: IK with random restarts, straight tool
paths, and collision-free trajectories by KinematicTrajectoryOptimization with a
dense collision check.

* :mod:`~mosaic_spec.motion.planner`: :class:`MotionPlanner` and its results;
* :mod:`~mosaic_spec.motion.settings`: tolerances and budgets, each measured.

The names below are imported from their submodule on first use, since the
planner needs pydrake.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.motion.planner import (
        IkResult,
        MotionPlanner,
        MotionResult,
        straight_line_poses,
    )
    from mosaic_spec.motion.settings import MotionSettings

_HOME_OF = {
    "IkResult": "mosaic_spec.motion.planner",
    "MotionPlanner": "mosaic_spec.motion.planner",
    "MotionResult": "mosaic_spec.motion.planner",
    "straight_line_poses": "mosaic_spec.motion.planner",
    "MotionSettings": "mosaic_spec.motion.settings",
}

__all__ = [
    "IkResult",
    "MotionPlanner",
    "MotionResult",
    "MotionSettings",
    "straight_line_poses",
]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
