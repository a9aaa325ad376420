"""What a task's goal says about its objects, and which objects a skill fits.

The goal's leaves, read without compiling them: which objects it puts in regions and
where, which objects it names at all, and the fixture each object stands on at the
start. And each skill's fit test (``SkillParams.object_fits``: size, shape, ``movable``)
applied to the objects of a scene, for resolving params and for ``mosaic show``. Nothing
here imports Drake.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
from pydantic import BaseModel

from mosaic_spec.spec import conditions as c
from mosaic_spec.spec.scene_markers import scene_refs
from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["fit_table", "goal_objects", "goal_regions", "object_fit", "placed_objects",
           "support_of"]


def object_fit(params: BaseModel, geometry: TaskGeometry, obj: str) -> str | None:
    """Why a skill with these params cannot act on ``obj``, or None when it can: the one fit
    test, used to resolve an object the library leaves out, to leave out a skill that fits
    nothing, and by ``mosaic show``. It is what the params say, each once: the shape and
    ``movable`` that the ``SceneRef`` of the object field a call acts on asks for, then the
    model's own ``object_fits`` (size, flatness). Params with neither fit every object."""
    spec = geometry.task.scene.objects.get(obj)
    if spec is None:  # a body the directives add, not read yet
        return f"'{obj}' is not an object of the scene as written"
    for ref in scene_refs(type(params)).values():
        if ref.kind != "object" or ref.resolve != "goal_object":
            continue
        if ref.shape is not None and spec.shape_kind != ref.shape:
            return f"'{obj}' is a {spec.shape_kind}; this skill needs a {ref.shape}"
        if ref.movable and not spec.movable:
            return f"'{obj}' is movable: false"
    test = getattr(params, "object_fits", None)
    return None if test is None else test(geometry, obj)


def fit_table(params: BaseModel, geometry: TaskGeometry) -> dict[str, str | None]:
    """For every object of the scene, why the skill does not fit it, or None if it does."""
    return {name: object_fit(params, geometry, name) for name in geometry.task.scene.objects}


def _positive(cond: c.Condition, negated: bool = False) -> Iterator[tuple[Any, bool]]:
    """Every leaf condition of a goal, with whether it sits under an odd number of ``not``."""
    if isinstance(cond, c.All):
        for sub in cond.all:
            yield from _positive(sub, negated)
    elif isinstance(cond, c.Any_):
        for sub in cond.any:
            yield from _positive(sub, negated)
    elif isinstance(cond, c.Not):
        yield from _positive(cond.not_, not negated)
    else:
        yield cond, negated


def goal_regions(task: Any, obj: str) -> list[str]:
    """The regions the goal puts ``obj`` in (``object_in_region``, not negated), in order."""
    return [leaf.object_in_region.region for leaf, negated in _positive(task.goal)
            if not negated and isinstance(leaf, c.ObjectInRegion)
            and leaf.object_in_region.object == obj]


def goal_objects(task: Any) -> list[str]:
    """Every object the goal names (placed, held, kept still, ...), in order, once each."""
    names: list[str] = []
    for leaf, _ in _positive(task.goal):
        args = next(iter(leaf.model_dump(by_alias=True).values()))
        found = args.get("objects") or ([args["object"]] if "object" in args else [])
        names += [n for n in found if n not in names]
    return names


def support_of(geometry: TaskGeometry, obj: str) -> str | None:
    """The fixture under ``obj`` at the start: of the top faces below its centre's x-y,
    the one nearest in height to its lowest point (it need not rest there yet: ``mosaic
    validate`` reports a floating or sunken object on its own); None if there is none."""
    X = geometry.X_WO_start.get(obj)
    if X is None:
        return None
    bottom = geometry.lowest_z(obj, X)
    under = [(abs(face.z - bottom), name) for name, face in geometry.top_faces.items()
             if np.all(X[:2] >= face.lo) and np.all(X[:2] <= face.hi)]
    return min(under)[1] if under else None


def placed_objects(task: Any) -> list[str]:
    """The objects the goal puts in regions (``object_in_region``, not negated), once each."""
    placed = [leaf.object_in_region.object for leaf, negated in _positive(task.goal)
              if not negated and isinstance(leaf, c.ObjectInRegion)]
    return list(dict.fromkeys(placed))
