"""The one exception hierarchy of mosaic-spec.

Mistakes raise; outcomes (an IK that has no solution, a dropped plate) are
returned as data in a ``SkillResult`` and never raised.

::

    class                       what happened                                 code
    MosaicError                 anything mosaic-spec raises on purpose        mosaic_error
    ├── SpecError               a task, library or template is malformed      invalid_spec
    │                           (one or more Issues, each with its own code)
    ├── SceneError              a well-formed spec cannot be compiled into    scene_error
    │                           a Drake scene
    ├── ConfigError             a skill or planner is set up for a scene or   config_error
    │                           library it cannot work with
    ├── PluginError             a skill or planner name does not resolve, or  plugin_error
    │   │                       a plug-in is broken
    │   └── CheckpointError     a checkpoint file is not one the skill can    bad_checkpoint
    │                           load
    ├── PlanFileError           a plan file cannot be read back               plan_file_error
    └── SolveStopped            a skill raised, so a solve ends at once with  solve_stopped
                                what it found (its StopReport says why)

Every error has a stable machine-readable ``code`` (the class's, above, unless
the raise site names a more specific one; a ``SpecError`` of exactly one issue
takes that issue's code) and, where there is one, a ``location``: the place it
is about as ``file:line:col``. The message says what would be valid. The
specific codes: ``SceneError`` ``robot_model_rejected``, ``directives_rejected``,
``mesh_needs_source``, ``unsupported_mesh``, ``name_clash``, and per issue
``unknown_joint``, ``unknown_frame``, ``unknown_link``, ``unsupported_joint`` (a robot
description names what its model lacks); ``SpecError`` issues ``unknown_package``,
``remote_package`` (``drake_models``, which Drake would download), ``package_not_found``,
``unknown_robot_model``; ``ConfigError`` ``needs_cylinder``,
``fixture_unreachable``, ``no_generator``; ``CheckpointError``
``unknown_checkpoint_format``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "CheckpointError",
    "ConfigError",
    "Issue",
    "Location",
    "MosaicError",
    "PlanFileError",
    "PluginError",
    "SceneError",
    "SolveStopped",
    "SpecError",
    "StopReport",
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
    """Something mosaic-spec was asked to do cannot be done as asked.

    Args:
        message: What is wrong and what would be valid. When omitted, the issues one per
            line. When a ``location`` is given too, the message is shown after it.
        issues: The problems found, for errors that collect several (``SpecError``).
        code: A stable machine-readable code for this kind of mistake; the class's
            ``code`` when omitted, or the code of the only issue.
        location: Where the mistake is, if known; the first located issue's otherwise.

    Attributes:
        code: The stable code, e.g. ``robot_model_rejected``.
        message: The message without the location in front.
        location: Where it happened, or None when nothing places it.
        issues: Every problem found (empty for errors that are about one thing).
    """

    code: str = "mosaic_error"
    message: str
    issues: tuple[Issue, ...]
    location: Location | None

    def __init__(
        self,
        message: str | None = None,
        issues: Iterable[Issue] = (),
        *,
        code: str | None = None,
        location: Location | None = None,
    ) -> None:
        self.issues = tuple(issues)
        if code is None and len(self.issues) == 1:
            code = self.issues[0].code
        self.code = code or type(self).code
        if message is None:
            message = "\n".join(str(i) for i in self.issues) or self.__class__.__name__
            shown = message
        else:
            shown = message if location is None else f"{location}: {message}"
        if location is None:
            location = next((i.location for i in self.issues if i.location is not None), None)
        self.message = message
        self.location = location
        super().__init__(shown)


class SpecError(MosaicError):
    """A task, skill library or template does not satisfy the task language."""

    code = "invalid_spec"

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

    code = "scene_error"


class ConfigError(MosaicError):
    """A skill or planner is configured for a scene or skill library it cannot work with."""

    code = "config_error"


class PluginError(MosaicError):
    """A skill or planner type is not registered, or a plug-in failed to load."""

    code = "plugin_error"


class CheckpointError(PluginError):
    """A checkpoint file is not one that the skill naming it can load."""

    code = "bad_checkpoint"


class PlanFileError(MosaicError):
    """A plan file is missing, malformed, or belongs to a task that cannot be loaded."""

    code = "plan_file_error"


@dataclass(frozen=True)
class StopReport:
    """Why a skill stopped a solve: the plan file's ``error``.

    Attributes:
        skill: The skill as the planner knows it (``transport[can]``).
        params: Its library params.
        exception: The exception's type and message (``KeyError: 'the_plate'``).
        where: Where it was raised (``file:line``), or the skill's place in its library.
        repeats: How many calls raised it (1 for a mistake, or a raise outside a call).
        traceback: The whole formatted traceback; empty when nothing was raised.
    """

    skill: str
    params: Mapping[str, Any]
    exception: str
    where: str
    repeats: int = 1
    traceback: str = ""

    def to_json(self) -> dict[str, Any]:
        """The plan file's ``error`` record."""
        return {"skill": self.skill, "params": dict(self.params), "exception": self.exception,
                "where": self.where, "repeats": self.repeats, "traceback": self.traceback}


class SolveStopped(MosaicError):
    """A skill raised, so the solve ends at once: going on would only repeat a failure that
    no search gets around (a skill that keeps raising the same exception, or one that is
    misconfigured). Every planner catches it and returns what it has found so far, with
    the report as ``PlanResult.error``.

    Args:
        message: One line naming the skill, its params and what it raised.
        report: The same as data, for the plan file.
        code: A more specific code than the class's, if any.
        location: Where the skill is declared, if known.
    """

    code = "solve_stopped"

    def __init__(self, message: str, report: StopReport | None = None, *,
                 code: str | None = None, location: Location | None = None) -> None:
        super().__init__(message, code=code, location=location)
        self.report = report
