"""``load_task`` and ``Task``: a task file with its template variables, read on first use.

A :class:`Task` is cheap to make: :func:`load_task` reads nothing but its params file.
The spec is read and validated when something asks for it (:attr:`Task.spec`), the
Drake scene is compiled when the full check or a solve needs it, and both are done
once per process (the runtime's cache, keyed by the file and its variables). A task
whose file changed since this process compiled it is compiled again.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mosaic_spec.errors import Issue, MosaicError, SpecError
from mosaic_spec.runtime.task import CompiledTask, TaskRef, check_task, forget_compiled_tasks
from mosaic_spec.runtime.task import open_task as _open_task
from mosaic_spec.spec.loader import LoadedTask

if TYPE_CHECKING:
    from mosaic_spec.spec.models import Task as TaskModel

__all__ = ["Task", "as_task", "load_task"]

# The spec each task was compiled from in this process, by reference, as a digest of its
# validated model: a notebook rewrites a task file between two solves, and the runtime's
# per-process cache would otherwise hand back the scene of the old text.
_compiled_from: dict[TaskRef, str] = {}


def _yaml_text(value: Any) -> str:
    """A template variable as the YAML text ``--set`` gives: strings as written, anything
    else as JSON (which YAML reads back as the same list, mapping or number)."""
    return value if isinstance(value, str) else json.dumps(value)


def load_task(path: str | Path, *, set: Mapping[str, Any] | None = None,
              params: str | Path | None = None, allow_outside: bool = False) -> Task:
    """A task file (``.yaml``, or a ``.yaml.j2`` family with its variables), read lazily.

    Args:
        path: The task file, or ``pkg:NAME/path`` for a file of an installed distribution.
        set: Template variables of a ``.yaml.j2`` family, as ``--set`` gives them: a string
            is YAML text (``"[0.1, 0.2]"`` is a list); any other value is used as it is
            (``{"n_obstacles": 4}``).
        params: A YAML file of template variables (``--params``); ``set`` overrides it.
        allow_outside: Let the task name files outside its library root.

    Returns:
        The task. Nothing is validated yet: read :attr:`Task.issues` for every problem as
        data, or call :meth:`Task.check` to raise them.

    Raises:
        SpecError: If the params file cannot be read, or a variable name is not one a
            template can use.
    """
    text = str(path)
    if text.startswith("pkg:"):
        from mosaic_spec.spec._paths import resolve_pkg_reference

        path = resolve_pkg_reference(text, what="task or library", must_exist=False)
    values: dict[str, str] = {}
    if params is not None:
        from mosaic_spec.spec.loader import load_params_file

        values.update(load_params_file(Path(params)))
    items = [f"{name}={_yaml_text(value)}" for name, value in (set or {}).items()]
    from mosaic_spec.spec.loader import parse_set_options

    values.update(parse_set_options(items))
    return Task(Path(path), values, allow_outside)


def as_task(task: Task | str | Path) -> Task:
    """A :class:`Task` as it is, or the task file named."""
    return task if isinstance(task, Task) else load_task(task)


@dataclass(frozen=True, eq=False)
class Task:
    """A task file and its template variables, read, validated and compiled on first use.

    The spec is read the first time it is asked for, and that reading is kept: to see an
    edit of the file, call :func:`load_task` again.

    Attributes:
        path: The task file.
        variables: Its template variables, each as YAML text.
        allow_outside: Whether it may name files outside its library root.
    """

    path: Path
    variables: Mapping[str, str] = field(default_factory=dict)
    allow_outside: bool = False

    @property
    def ref(self) -> TaskRef:
        """The picklable name of the task, which the runtime and the workers key it by."""
        return TaskRef.of(self.path, dict(self.variables), self.allow_outside)

    @cached_property
    def loaded(self) -> LoadedTask:
        """The task as read and validated against the task language, with the position of
        everything in it (no Drake).

        Raises:
            SpecError: Every schema problem, each located at ``file:line:col``.
        """
        return self.ref.load()

    @property
    def spec(self) -> TaskModel:
        """The task as its pydantic model (``spec.scene.objects``, ``spec.planner``...).

        Raises:
            SpecError: As :attr:`loaded`.
        """
        return self.loaded.task

    @property
    def name(self) -> str:
        """The task's ``name``.

        Raises:
            SpecError: As :attr:`loaded`.
        """
        return self.loaded.task.name

    @property
    def issues(self) -> tuple[Issue, ...]:
        """Every problem ``mosaic validate`` reports of the task, as data; never raises for a
        bad task. The schema comes first; a task that passes it is compiled into its Drake
        scene and checked against it (the names skills' params give, the planner, the
        checkpoints, the start at rest). Empty when the task is good."""
        try:
            _ = self.loaded
        except SpecError as exc:
            return _issues_of(exc)
        try:
            self._sync()
            check_task(self.ref)
        except SpecError as exc:
            return _issues_of(exc)
        except MosaicError:
            # The scene does not compile: validate's own report says that, and what needs
            # no scene, in one list.
            from mosaic_spec.validation import validate_file

            report = validate_file(self.path, variables=dict(self.variables),
                                   allow_outside=self.allow_outside)
            return tuple(report.issues)
        return ()

    @property
    def ok(self) -> bool:
        """Whether :attr:`issues` is empty."""
        return not self.issues

    def check(self) -> Task:
        """Raise every issue of :attr:`issues` at once, or return the task itself.

        Raises:
            SpecError: Holding every issue (``error.issues``), each located.
        """
        issues = self.issues
        if issues:
            raise SpecError(issues=issues)
        return self

    def compiled(self) -> CompiledTask:
        """The task compiled in this process: its Drake scene, skills and goal (what a
        planner sees). Unchecked; :meth:`check` first where the task is new.

        Raises:
            MosaicError: If it does not load or compile.
        """
        self._sync()
        return _open_task(self.ref)

    def show(self, meshcat: Any) -> None:
        """Draw the task's start scene in a live Meshcat (pydrake's ``StartMeshcat()``).

        Raises:
            MosaicError: If the task does not load or compile.
        """
        from mosaic_spec.viz.meshcat import show_start

        show_start(meshcat, self.loaded)

    def _sync(self) -> None:
        """Forget what this process compiled of the task if its spec has changed since."""
        digest = hashlib.sha256(self.loaded.task.model_dump_json().encode()).hexdigest()
        ref = self.ref
        if _compiled_from.get(ref, digest) != digest:
            forget_compiled_tasks()
            _compiled_from.clear()
        _compiled_from[ref] = digest

    def __repr__(self) -> str:
        variables = "".join(f", {k}={v}" for k, v in sorted(self.variables.items()))
        return f"Task({str(self.path)!r}{variables})"


def _issues_of(error: MosaicError) -> tuple[Issue, ...]:
    """An error's issues, or the error itself as one issue."""
    return tuple(error.issues) or (Issue(error.code, error.message, error.location),)
