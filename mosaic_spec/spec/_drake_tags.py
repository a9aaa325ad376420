"""Drake's local YAML tags, which a task's ``scene.directives`` may carry (``!Rpy``).

Drake's directives spell the variants of a transform that way
(``rotation: !Rpy {deg: [0, 0, 90]}``, ``!AngleAxis``, ...). The task reader keeps
such a mapping as a :class:`TaggedMapping` below ``scene.directives`` only, and
the directives written out for Drake carry the tag again; nothing is ever
constructed from a tag.
"""

from __future__ import annotations

import copy
from typing import Any

__all__ = ["TaggedMapping", "drake_tag"]

_TAGS_ALLOWED_BELOW: tuple[str | int, ...] = ("scene", "directives")
"""Where a mapping may carry a local tag: Drake's own ``!Rpy``, ``!AngleAxis``, ..."""


class TaggedMapping(dict[str, Any]):
    """A mapping that the YAML gave a local tag (``!Rpy``), which it keeps for Drake.

    Attributes:
        tag: The tag as written, e.g. ``!Rpy``.
    """

    def __init__(self, tag: str, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.tag = tag

    def __deepcopy__(self, memo: dict[int, Any]) -> TaggedMapping:
        return TaggedMapping(self.tag, {k: copy.deepcopy(v, memo) for k, v in self.items()})

    def __reduce__(self) -> Any:
        return (TaggedMapping, (self.tag, dict(self)))


def drake_tag(tag: str, path: tuple[str | int, ...],
              below: tuple[str | int, ...] | None = _TAGS_ALLOWED_BELOW) -> bool:
    """Whether a mapping's tag is a local one (``!Rpy``) in a place Drake reads: below
    ``below`` (a task's ``scene.directives`` by default; None for nowhere)."""
    local = tag.startswith("!") and not tag.startswith("!!") and tag[1:].isidentifier()
    return local and below is not None and path[:len(below)] == below
