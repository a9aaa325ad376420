"""Where a held object is put down inside a region: on the face under it, or dropped in.

A region is a box in the world (``bin_interior``, a tray area marked on the table).
What the object comes to rest on there is the highest fixture top face under the
region's centre whose height lies within the region's height (the table under a tray
area; the floor of a bin, not the stand under it). On a plain face the object is set
down upright at a free spot; into a container (an ``open_box``), whose walls the jaws
cannot reach past, it is released above the rim at a spot inside the region and drops
(it may tip over: ``object_in_region`` asks for its origin inside the box, not for an
upright object).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.spec.free_space import footprints_on, free_spot, plan_radius
from mosaic_spec.spec.task_geometry import TaskGeometry, body_points
from mosaic_spec.state import WorldState

__all__ = ["Placement", "in_container", "region_placement", "surface_under"]

# Below the region's floor a face still counts as under it by this much, metres: a region
# `{on: table}` starts at the face itself, a hand-written one a few millimetres above it.
_FACE_BELOW_M = 0.02


@dataclass(frozen=True)
class Placement:
    """Where an object goes in a region.

    Attributes:
        X_WO: The object's pose at the release, ``[x, y, z, qw, qx, qy, qz]``.
        fixture: The fixture whose face it ends on.
        drop: Whether it is released above a container's rim (and falls), rather than set
            down on the face.
    """

    X_WO: FloatArray
    fixture: str
    drop: bool


def surface_under(geometry: TaskGeometry, region: str) -> str | None:
    """The fixture whose top face an object put into ``region`` rests on, or None."""
    box = geometry.regions[region]
    centre = box.center[:2]
    under = [(face.z, name) for name, face in geometry.top_faces.items()
             if np.all(centre >= face.lo) and np.all(centre <= face.hi)
             and box.lo[2] - _FACE_BELOW_M <= face.z <= box.hi[2]]
    return max(under)[1] if under else None


def _rim_z(geometry: TaskGeometry, fixture: str) -> float:
    """The highest point of a fixture (a bin's rim), metres."""
    X = geometry.X_WF[fixture]
    return float((body_points(geometry.task.scene.fixtures[fixture]) + X[:3])[:, 2].max())


def region_placement(geometry: TaskGeometry, state: WorldState, obj: str, region: str,
                     uv: FloatArray, *, clearance_m: float, drop_clearance_m: float
                     ) -> Placement | str:
    """Where ``obj`` goes in ``region``: at fractions ``uv`` (2,) of the region's area shrunk
    by the object's radius, the first free spot from there on a plain face; or why not.

    Args:
        geometry: The task's geometry.
        state: The world now (the object upright, as it stands before it is picked).
        obj: The object.
        region: The region.
        uv: Where in the region the search starts, fractions in [0, 1].
        clearance_m: Least gap to anything standing on a plain face, metres.
        drop_clearance_m: Gap between the object's lowest point and a container's rim at
            the release, metres.
    """
    fixture = surface_under(geometry, region)
    if fixture is None:
        return f"no fixture face under region '{region}' for '{obj}' to rest on"
    box, face = geometry.regions[region], geometry.top_faces[fixture]
    X = np.array(state.X_WO[obj], dtype=float)
    above_bottom = X[2] - geometry.lowest_z(obj, X)
    reach = plan_radius(geometry, obj)
    lo, hi = box.lo[:2] + reach, box.hi[:2] - reach
    if np.any(hi < lo):
        return f"region '{region}' is narrower than '{obj}'"
    drop = geometry.task.scene.fixtures[fixture].open_box is not None
    if drop:
        X[:2] = lo + np.clip(np.asarray(uv, dtype=float), 0.0, 1.0) * (hi - lo)
        X[2] = _rim_z(geometry, fixture) + drop_clearance_m + above_bottom
        return Placement(X, fixture, True)
    others = footprints_on(geometry, fixture, state.X_WO, exclude=(obj,))
    # Snug: a region the goal fills with several objects keeps room for the later ones.
    spot = free_spot(face, others, reach + clearance_m, np.asarray(uv), lo=lo, hi=hi,
                     snug=True)
    if spot is None:
        return f"no free spot in region '{region}' for '{obj}'"
    X[:2] = spot
    X[2] = face.z + above_bottom
    return Placement(X, fixture, False)


def in_container(geometry: TaskGeometry, fixture: str, state: WorldState, obj: str) -> bool:
    """Whether ``obj`` lies in a container: over its floor, below its rim."""
    face = geometry.top_faces[fixture]
    p = state.position(obj)
    return bool(np.all(p[:2] >= face.lo) and np.all(p[:2] <= face.hi)
                and face.z - _FACE_BELOW_M <= p[2] <= _rim_z(geometry, fixture))
