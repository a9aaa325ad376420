"""The one exception hierarchy of mosaic-spec.

Mistakes raise; outcomes (an IK that has no solution, a dropped plate) are
returned as data in a ``SkillResult`` and never raised.

::

    MosaicError                 anything mosaic-spec raises on purpose
    ├── SpecError               a task, library or template is malformed (one or more Issues)
    ├── SceneError              a well-formed spec cannot be compiled into a Drake scene
    ├── PluginError             a skill or planner name does not resolve, or a plug-in is broken
    └── PlanFileError           a plan file cannot be read back

Every error carries the places it is about as ``file:line:col`` where known,
and says what would be valid.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

__all__ = [
    "Issue",
    "Location",
    "MosaicError",
    "PlanFileError",
    "PluginError",
    "SceneError",
    "SpecError",
]


@dataclass(frozen=True)
class Location:
    """A place in a source file; line and column are 1-based, as editors show them."""

    file: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Issue:
    """One problem found in a spec.

    Attributes:
        code: A stable machine-readable code, e.g. ``unknown_key`` or ``duplicate_key``.
        message: What is wrong and what would be valid, for humans.
        location: Where it is, if known.
        key_path: The path of keys from the document root, e.g. ``("scene", "objects", "plate")``.
    """

    code: str
    message: str
    location: Location | None = None
    key_path: tuple[str | int, ...] = field(default=())

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location is not None else ""
        return f"{where}{self.message}"

    def to_json(self) -> dict[str, object]:
        """A JSON-ready dict, as ``mosaic validate --format json`` prints it."""
        loc = self.location
        return {
            "code": self.code,
            "message": self.message,
            "file": loc.file if loc else None,
            "line": loc.line if loc else None,
            "column": loc.column if loc else None,
            "key_path": [str(k) for k in self.key_path],
        }


class MosaicError(Exception):
    """Something mosaic-spec was asked to do cannot be done as asked."""

    issues: tuple[Issue, ...]

    def __init__(self, message: str | None = None, issues: Iterable[Issue] = ()) -> None:
        self.issues = tuple(issues)
        if message is None:
            message = "\n".join(str(i) for i in self.issues) or self.__class__.__name__
        super().__init__(message)


class SpecError(MosaicError):
    """A task, skill library or template does not satisfy the task language."""

    @classmethod
    def single(
        cls,
        code: str,
        message: str,
        location: Location | None = None,
        key_path: Sequence[str | int] = (),
    ) -> SpecError:
        """Build an error that holds exactly one issue."""
        return cls(issues=[Issue(code, message, location, tuple(key_path))])


class SceneError(MosaicError):
    """A well-formed spec describes a scene that Drake cannot build or that fails a scene check."""


class PluginError(MosaicError):
    """A skill or planner type is not registered, or a plug-in failed to load."""


class PlanFileError(MosaicError):
    """A plan file is missing, malformed, or belongs to a task that cannot be loaded."""
