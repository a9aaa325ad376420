"""Why an attempt failed: one enum shared by rollouts, motion and skills.

Failures are data (see ``mosaic_spec.errors`` for mistakes, which raise).
"""

from __future__ import annotations

from enum import StrEnum

__all__ = ["Reason"]


class Reason(StrEnum):
    """The reason attached to a failed skill result, rollout or motion."""

    IK_FAILED = "ik_failed"
    """No joint configuration reaches the required tool pose without collision."""
    TRAJOPT_FAILED = "trajopt_failed"
    """Trajectory optimisation found no collision-free motion within its bounds."""
    COLLISION = "collision"
    """The simulated robot touched something it may not touch, beyond the threshold."""
    OBJECT_DROPPED = "object_dropped"
    """A held object slipped out of the gripper, or an object fell off its support."""
    DISTURBED = "disturbed"
    """An object marked ``movable: false`` moved beyond its tolerance (whatever the goal)."""
    TARGET_MISSED = "target_missed"
    """The motion ran but the world did not end in the target condition."""
    SIM_DIVERGED = "sim_diverged"
    """The simulation produced non-finite or runaway values."""
    TIMEOUT = "timeout"
    """A wall-time bound was exceeded."""
    NOT_APPLICABLE = "not_applicable"
    """The skill's precondition does not hold in the given state (e.g. nothing is held)."""
    INTERNAL = "internal"
    """A bug: an exception escaped a skill. Tests expect none of these."""
