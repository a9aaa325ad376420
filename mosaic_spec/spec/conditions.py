"""Boundary conditions (the paper's Xi): YAML predicates over a world state.

Each condition is a mapping with exactly one key, e.g.
``{object_in_region: {object: plate, region: bin_interior}}``. ``compile_condition``
turns one into a :class:`CompiledCondition` with ``holds(state) -> bool`` and
``distance(state) -> float``; the distance is >= 0 and is 0 exactly where
``holds`` is true, so that it can drive nearest-neighbour pairing.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

__all__ = [
    "CONDITION_KEYS",
    "All",
    "Any_",
    "Condition",
    "Grasped",
    "GraspedArgs",
    "Not",
    "ObjectInRegion",
    "ObjectInRegionArgs",
    "ObjectNearPose",
    "ObjectNearPoseArgs",
    "ObjectNotMoved",
    "ObjectNotMovedArgs",
    "ObjectOverhangs",
    "ObjectOverhangsArgs",
    "RestingOn",
    "RestingOnArgs",
    "RobotNear",
    "RobotNearArgs",
]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


class PoseArg(_Spec):
    """A target pose for `object_near_pose`, in the world frame."""

    xyz: tuple[float, float, float]
    """Position in metres."""
    rpy_deg: tuple[float, float, float] | None = None
    """Orientation as roll, pitch, yaw in degrees; orientation is ignored when omitted."""


class ObjectInRegionArgs(_Spec):
    """The object's origin lies inside a named region."""

    object: str
    """Name of a free object."""
    region: str
    """Name of a region in `scene.regions`."""


class ObjectNearPoseArgs(_Spec):
    """The object is within tolerance of a pose."""

    object: str
    """Name of a free object."""
    pose: PoseArg
    """Target pose in the world."""
    position_tol: Annotated[float, Field(gt=0)] = 0.02
    """Allowed position error, metres."""
    angle_tol_deg: Annotated[float, Field(gt=0)] = 10.0
    """Allowed orientation error, degrees (ignored if the pose has no rotation)."""


class ObjectNotMovedArgs(_Spec):
    """The objects are still where they were at the start."""

    objects: list[str] = Field(min_length=1)
    """Names of free objects."""
    position_tol: Annotated[float, Field(gt=0)] = 0.02
    """Allowed displacement, metres."""
    angle_tol_deg: Annotated[float, Field(gt=0)] = 10.0
    """Allowed rotation, degrees."""


class ObjectOverhangsArgs(_Spec):
    """Part of the object sticks out beyond an edge of a fixture's top face."""

    object: str
    """Name of a free object."""
    fixture: str
    """Name of a box fixture (the table)."""
    min_overhang_m: Annotated[float, Field(gt=0)] = 0.04
    """How far the object must reach beyond the edge, metres."""


class RobotNearArgs(_Spec):
    """The arm is near a joint configuration."""

    q_deg: tuple[float, ...]
    """Arm joint positions, degrees."""
    tol_deg: Annotated[float, Field(gt=0)] = 5.0
    """Allowed error of every joint, degrees."""


class GraspedArgs(_Spec):
    """The gripper holds the object."""

    object: str
    """Name of a free object."""


class RestingOnArgs(_Spec):
    """The object rests on a fixture's top face (its footprint centre over it, low, level)."""

    object: str
    """Name of a free object."""
    fixture: str
    """Name of a box or open-box fixture."""
    height_tol: Annotated[float, Field(gt=0)] = 0.01
    """Allowed gap between the object's bottom and the top face, metres."""


class ObjectInRegion(_Spec):
    """`object_in_region`: the object's origin lies inside a named region."""

    object_in_region: ObjectInRegionArgs
    """Arguments."""


class ObjectNearPose(_Spec):
    """`object_near_pose`: the object is within tolerance of a pose."""

    object_near_pose: ObjectNearPoseArgs
    """Arguments."""


class ObjectNotMoved(_Spec):
    """`object_not_moved`: the objects are where they were at the start."""

    object_not_moved: ObjectNotMovedArgs
    """Arguments."""


class ObjectOverhangs(_Spec):
    """`object_overhangs`: the object sticks out beyond an edge of a fixture."""

    object_overhangs: ObjectOverhangsArgs
    """Arguments."""


class RobotNear(_Spec):
    """`robot_near`: the arm is near a joint configuration."""

    robot_near: RobotNearArgs
    """Arguments."""


class Grasped(_Spec):
    """`grasped`: the gripper holds the object."""

    grasped: GraspedArgs
    """Arguments."""


class RestingOn(_Spec):
    """`resting_on`: the object rests on a fixture."""

    resting_on: RestingOnArgs
    """Arguments."""


class All(_Spec):
    """`all`: every listed condition holds."""

    all: list[Condition] = Field(min_length=1)
    """Conditions that must all hold."""


class Any_(_Spec):
    """`any`: at least one listed condition holds."""

    any: list[Condition] = Field(min_length=1)
    """Conditions of which one must hold."""


class Not(_Spec):
    """`not`: the condition does not hold."""

    not_: Condition = Field(alias="not")
    """The negated condition."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, use_attribute_docstrings=True, populate_by_name=True
    )


_BY_KEY: dict[str, type[_Spec]] = {
    "object_in_region": ObjectInRegion,
    "object_near_pose": ObjectNearPose,
    "object_not_moved": ObjectNotMoved,
    "object_overhangs": ObjectOverhangs,
    "robot_near": RobotNear,
    "grasped": Grasped,
    "resting_on": RestingOn,
    "all": All,
    "any": Any_,
    "not": Not,
}

CONDITION_KEYS: tuple[str, ...] = tuple(_BY_KEY)
"""Every condition key the task language knows."""


def condition_key(value: Any) -> str | None:
    """The tag of a condition: its single key, or None when it has none or several."""
    if isinstance(value, dict):
        return next(iter(value)) if len(value) == 1 else None
    for key, cls in _BY_KEY.items():
        if isinstance(value, cls):
            return key
    return None


Condition = Annotated[
    Annotated[ObjectInRegion, Tag("object_in_region")]
    | Annotated[ObjectNearPose, Tag("object_near_pose")]
    | Annotated[ObjectNotMoved, Tag("object_not_moved")]
    | Annotated[ObjectOverhangs, Tag("object_overhangs")]
    | Annotated[RobotNear, Tag("robot_near")]
    | Annotated[Grasped, Tag("grasped")]
    | Annotated[RestingOn, Tag("resting_on")]
    | Annotated[All, Tag("all")]
    | Annotated[Any_, Tag("any")]
    | Annotated[Not, Tag("not")],
    Discriminator(
        condition_key,
        custom_error_type="unknown_condition",
        custom_error_message="a condition is a mapping with exactly one key, one of "
        + ", ".join(_BY_KEY),
    ),
]
"""A boundary condition: a mapping with exactly one condition key."""

All.model_rebuild()
Any_.model_rebuild()
Not.model_rebuild()
