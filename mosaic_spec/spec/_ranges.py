"""Ranges in a skill's params, checked where they are written."""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel

from mosaic_spec.errors import Issue

__all__ = ["range_issues"]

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
