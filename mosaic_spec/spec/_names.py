"""How messages list the names that would have been valid."""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["listing"]


def listing(names: Iterable[str]) -> str:
    """The names sorted and comma-separated, or ``(none)`` when there are none."""
    listed = sorted(names)
    return ", ".join(listed) if listed else "(none)"
