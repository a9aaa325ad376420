"""Ranges in a skill's params, checked where they are written; a drawn theta checked
against the skill's declared space."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

from mosaic_spec.errors import Issue

__all__ = ["range_issues", "theta_problem"]

_PAIR = tuple[float, float]


def range_issues(params: BaseModel, base: tuple[str | int, ...], where: str,
                  locate_value: Any) -> list[Issue]:
    """A pair of numbers in a skill's params (``tuple[float, float]``) is a range, low then
    high, as every shipped one is (``overhang_m: [0.05, 0.08]``): both finite, low <= high;
    said where it is written."""
    issues = []
    for name, info in type(params).model_fields.items():
        if info.annotation not in (_PAIR, _PAIR | None):
            continue
        value = getattr(params, name)
        if value is None:
            continue
        low, high = value
        problem = (f"{where}.{name} is a range [low, high] of finite numbers, not "
                   f"[{low}, {high}]" if not (math.isfinite(low) and math.isfinite(high))
                   else f"{where}.{name} is a range [low, high], and {low} is above {high}; "
                   f"write [{high}, {low}]" if low > high else None)
        if problem is not None:
            issues.append(Issue("inverted_range" if low > high else "not_finite", problem,
                                locate_value((name,)), (*base, name)))
    return issues


def theta_problem(theta: Mapping[str, float], space: Mapping[str, Any]) -> str | None:
    """What is wrong with a drawn theta against its declared space (each entry a range with
    ``low`` and ``high``), or None: an undeclared key, or a value outside its range or not
    finite. A skill that declares no space (an empty one) is not checked."""
    if not space:
        return None
    extra = sorted(set(theta) - set(space))
    if extra:
        return (f"{', '.join(repr(k) for k in extra)} not declared (declared: "
                f"{', '.join(space)})")
    for key, value in theta.items():
        low, high = space[key].low, space[key].high
        slack = 1e-9 * max(1.0, abs(low), abs(high))
        if not (math.isfinite(value) and low - slack <= value <= high + slack):
            return f"'{key}' = {value} is outside [{low}, {high}]"
    return None
