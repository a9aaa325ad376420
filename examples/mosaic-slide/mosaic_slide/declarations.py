"""The ``slide`` skill type, declared without importing Drake.

``mosaic skills list`` and ``mosaic validate --no-scene`` read this module only: the
params model (the library's ``params:`` block), the roles, a summary and the
parameter space. The class, in ``mosaic_slide.slide``, is imported when a task is
solved.
"""

from __future__ import annotations

from typing import Annotated

from mosaic_spec.sdk import (
    Field,
    RobotDefault,
    SceneRef,
    SkillDeclaration,
    SkillParams,
    ThetaRange,
    ThetaSpace,
    from_task,
)

__all__ = ["SLIDE", "SlideParams", "slide_theta_space"]


class SlideParams(SkillParams):
    """Parameters of ``slide``."""

    object: Annotated[str, SceneRef("object", resolve="goal_object", shape="box")] = from_task()
    """The flat box to slide; when omitted, the object the goal puts in a region."""
    fixture: Annotated[str, SceneRef("fixture", resolve="support")] = from_task()
    """The table it slides on; when omitted, the fixture it rests on at the start."""
    region: Annotated[str, SceneRef("region", resolve="goal_region")] = from_task()
    """Where targets are drawn when the target is a condition; when omitted, the region
    the goal puts the box in."""
    region_margin_m: float = Field(0.02, ge=0)
    """Targets keep this far inside the region's sides, metres, so that a slide ending
    up to ``tolerance_m`` short still lands inside."""
    tolerance_m: float = Field(0.015, gt=0)
    """Legs stop once the box centre is this close to its target, metres."""
    max_legs: int = Field(4, ge=1)
    """Most straight pushes per call: two for an L-shaped path, two more to correct the
    drift a push leaves when it turns the box a little."""
    speed_m_s: float = Field(0.06, gt=0)
    """Tool speed while pushing, m/s: slow enough that the box stops when the jaws stop
    (friction 0.4 brakes it at 4 m/s^2, well under a millimetre of coasting)."""
    tip_height_m: float = Field(0.012, gt=0)
    """Height of the fingertips above the table while pushing, metres: low on the box's
    side, so that the push does not tip it, and clear of the table."""
    approach_gap_m: float = Field(0.02, ge=0)
    """Gap between the fingers and the box face where a leg starts, metres."""
    clearance_m: float = Field(0.03, gt=0)
    """Height of the fingertips above the box's top when moving between legs, metres."""
    jaw_opening_m: Annotated[float, RobotDefault("approach_opening_m")] = from_task(gt=0)
    """Opening of each jaw while pushing, metres: the two fingers touch the face at two
    points, which keeps the box from turning; the robot model's ``approach_opening_m``
    when omitted."""
    backoff_m: float = Field(0.015, ge=0)
    """How far the fingers pull back from the face before lifting, metres."""


def slide_theta_space(p: SlideParams) -> ThetaSpace:
    """The target as fractions of the region (``u`` along x, ``v`` along y), and which of
    the box's axes the first leg pushes along (``x_first``: 1 for its x axis)."""
    return {"u": ThetaRange(0.0, 1.0), "v": ThetaRange(0.0, 1.0),
            "x_first": ThetaRange(0.0, 1.0, integer=True)}


SLIDE = SkillDeclaration(
    implementation="mosaic_slide.slide:Slide",
    params=SlideParams,
    roles=("connector",),
    summary="Slide a flat box across a table with the open jaws, in straight legs.",
    theta_space=slide_theta_space,
)
"""What ``mosaic skills list`` and ``mosaic validate`` read; the entry point names it."""
