"""Warnings for values whose unit is likely wrong: a size in centimetres, a mass in grams,
angles in radians under a ``*_deg`` key. They never fail a check (a 3 m object may be
meant); ``mosaic validate`` prints each at its line."""

from __future__ import annotations

import math
from typing import Any

from mosaic_spec.errors import Issue
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["MAX_OBJECT_MASS_KG", "MAX_OBJECT_SIZE_M", "plausibility_warnings"]

MAX_OBJECT_SIZE_M = 2.0
"""Largest extent of a tabletop object that passes without a word: a table is ~1 m."""
MAX_OBJECT_MASS_KG = 50.0
"""Heaviest tabletop object that passes without a word: the arms here carry a few kg."""


def _sizes(body: Any) -> list[tuple[str, float]]:
    """The extents of a body's primitive shape, by the key that gives each, metres."""
    if body.box is not None:
        return [("box", max(body.box))]
    out = []
    for shape in ("cylinder", "sphere", "capsule"):
        spec = getattr(body, shape, None)
        if spec is not None:
            out += [(f"{shape}.{key}", float(getattr(spec, key)))
                    for key in ("radius", "length") if hasattr(spec, key)]
    return out


def _radians_like(values: list[Any]) -> bool:
    numbers = [float(v) for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    return (len(numbers) == len(values) and bool(numbers)
            and all(abs(v) <= math.pi for v in numbers)
            and any(abs(v) > 0.01 and not float(v).is_integer() for v in numbers))


def _deg_lists(value: Any, path: tuple[Any, ...]) -> list[tuple[tuple[Any, ...], list[Any]]]:
    if isinstance(value, dict):
        out = []
        for key, item in value.items():
            if isinstance(key, str) and key.endswith("_deg") and isinstance(item, list | tuple):
                out.append(((*path, key), list(item)))
            else:
                out += _deg_lists(item, (*path, key))
        return out
    if isinstance(value, list | tuple):
        return [x for i, item in enumerate(value) for x in _deg_lists(item, (*path, i))]
    return []


def plausibility_warnings(loaded: LoadedTask) -> list[Issue]:
    """Every likely unit mistake of a task's scene, located.

    Returns:
        ``implausible_size``, ``implausible_mass`` and ``radians_in_deg`` warnings.
    """
    scene = loaded.task.scene
    warnings = []
    for name, obj in scene.objects.items():
        base = ("scene", "objects", name)
        for key, size in _sizes(obj):
            if size > MAX_OBJECT_SIZE_M:
                warnings.append(Issue(
                    "implausible_size", f"warning: scene.objects.{name}.{key} is {size:g} m, "
                    f"more than {MAX_OBJECT_SIZE_M:g} m for a tabletop object; sizes are "
                    "metres (centimetres given?)", loaded.locate((*base, *key.split("."))),
                    base))
        if obj.mass > MAX_OBJECT_MASS_KG:
            warnings.append(Issue(
                "implausible_mass", f"warning: scene.objects.{name}.mass is {obj.mass:g} kg, "
                f"more than {MAX_OBJECT_MASS_KG:g} kg for a tabletop object; masses are "
                "kilograms (grams given?)", loaded.locate((*base, "mass")), base))
    data = loaded.task.model_dump(exclude={"skills"})
    for path, values in _deg_lists(data, ()):
        if _radians_like(values) and loaded.source_map.values.get(path) is not None:
            warnings.append(Issue(
                "radians_in_deg", f"warning: {'.'.join(map(str, path))} is {values}, every "
                "value within ±π: a *_deg key takes degrees (radians given?)",
                loaded.locate(path), path))
    return warnings
