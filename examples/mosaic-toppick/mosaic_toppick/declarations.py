"""The ``top_pick`` skill type, declared without importing Drake.

``mosaic skills list`` and ``mosaic validate --no-scene`` read this module only: the
params model (the library's ``params:`` block) with its fit test, the roles, a summary,
the parameter space and the checkpoint file the skill loads. The class, in
``mosaic_toppick.top_pick``, is imported when a task is solved.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated

from mosaic_spec.sdk import (
    Field,
    RobotDefault,
    SceneRef,
    SkillDeclaration,
    SkillParams,
    TaskGeometry,
    ThetaRange,
    ThetaSpace,
    from_task,
)

__all__ = ["TOP_PICK", "TopPickParams", "grip_width", "top_pick_theta_space"]


class TopPickParams(SkillParams):
    """Parameters of ``top_pick``."""

    object: Annotated[str, SceneRef("object", resolve="goal_object",
                                    movable=True)] = from_task()
    """The object to pick; when omitted, each object the goal puts in a region that the
    skill fits (one instance per object)."""
    fixture: Annotated[str, SceneRef("fixture", resolve="support")] = from_task()
    """The table the object stands on; when omitted, the fixture under it at the start."""
    grasps: str = "grasps.json"
    """The grasp table, relative to the library file: per shape kind, how deep the
    fingertips go below the object's top and how long the jaws take to close."""
    max_width_m: float = Field(0.07, gt=0)
    """Widest object the jaws take across, metres: the shipped jaws open 8 cm at the
    release opening, which leaves 5 mm on each side for the way down."""
    min_height_m: float = Field(0.04, gt=0)
    """Lowest object the fingertips can close on above the table, metres: they reach
    1.4 cm below the tool point and must stay clear of the table."""
    jaw_open_m: Annotated[float, RobotDefault("release_opening_m")] = from_task(gt=0)
    """Opening of each jaw on the way down, metres; the robot model's
    ``release_opening_m`` (the jaws wide open) when omitted."""
    approach_m: float = Field(0.08, gt=0)
    """Height above the grasp where the straight descent starts, metres."""
    lift_m: float = Field(0.1, gt=0)
    """Height of the lift, metres."""
    clearance_m: float = Field(0.01, ge=0)
    """Least gap between the open jaws and anything else standing on the table, metres;
    an island moves a movable neighbour this far clear of them."""

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """A top grasp takes a box or an upright cylinder that stands at least
        ``min_height_m`` tall and is at most ``max_width_m`` across its narrow side."""
        body = geometry.object_body(obj)
        if body.box is None and body.cylinder is None:
            return f"'{obj}' is a {body.shape_kind}; a top grasp takes boxes and cylinders"
        X = geometry.X_WO_start[obj]
        qx, qy = X[4], X[5]  # the quaternion is (qw, qx, qy, qz)
        if 1.0 - 2.0 * (qx * qx + qy * qy) < 0.98:  # the body's z axis over 11 deg off vertical
            return f"'{obj}' is not upright"
        width, height = grip_width(geometry, obj)
        if width > self.max_width_m:
            return (f"'{obj}' is {width * 100:.0f} cm across; the open jaws take "
                    f"{self.max_width_m * 100:.0f} cm")
        if height < self.min_height_m:
            return (f"'{obj}' is {height * 100:.0f} cm tall; the fingertips need "
                    f"{self.min_height_m * 100:.0f} cm")
        return None


def grip_width(geometry: TaskGeometry, obj: str) -> tuple[float, float]:
    """An upright object's width across its narrow side and its height, metres."""
    body = geometry.object_body(obj)
    if body.box is not None:
        return float(min(body.box[:2])), float(body.box[2])
    assert body.cylinder is not None
    return 2.0 * body.cylinder.radius, float(body.cylinder.length)


def top_pick_theta_space(p: TopPickParams) -> ThetaSpace:
    """Which pair of faces the jaws close on (``side``: 1 for the other pair, when both
    fit) and where an island puts a movable neighbour that stands in the jaws' way (``u``
    and ``v``, fractions of the table)."""
    return {"side": ThetaRange(0.0, 1.0, integer=True), "u": ThetaRange(0.0, 1.0),
            "v": ThetaRange(0.0, 1.0)}


def top_pick_checkpoints(p: TopPickParams) -> Mapping[str, str]:
    """The file the skill loads, by the params key naming it."""
    return {"grasps": p.grasps}


TOP_PICK = SkillDeclaration(
    implementation="mosaic_toppick.top_pick:TopPick",
    params=TopPickParams,
    roles=("generator",),
    summary="Pick a small box or an upright can from above and lift it.",
    theta_space=top_pick_theta_space,
    checkpoints=top_pick_checkpoints,
    check_checkpoint="mosaic_toppick.grasps:check_grasp_table",
    checkpoint_help="the table of the shipped gripper is pkg:mosaic-toppick/skills/grasps.json",
)
"""What ``mosaic skills list`` and ``mosaic validate`` read; the entry point names it."""
