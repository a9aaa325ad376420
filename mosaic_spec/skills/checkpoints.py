"""The checkpoint files a task's skills load: found, inside the root, and loadable.

A skill declares the files it loads (``SkillDeclaration.checkpoints``) and a
function that reads one the way the skill will (``check_checkpoint``). This
module runs both for every enabled skill of a task, so that ``mosaic validate``
reports a bad checkpoint at the ``params`` key that names it, and ``solve``,
``bench`` and ``skills bench`` refuse it before the first skill call instead of
failing every call.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import importlib.metadata
from pathlib import Path

from pydantic import ValidationError

from mosaic_spec.errors import CheckpointError, Issue, MosaicError, SpecError
from mosaic_spec.registry import SKILLS
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.skill_refs import skill_key_path

__all__ = ["check_checkpoints", "checkpoint_issues"]


def _checker(reference: str) -> object:
    module, _, function = reference.partition(":")
    return getattr(importlib.import_module(module), function)


def _check_once(reference: str, path: Path) -> None:
    """Run a checkpoint's check, once per file content: a file that passed is remembered by
    its sha256 (with the checker and mosaic-spec's version) in the cache, so that the next
    ``mosaic validate`` neither imports the loader (torch: 2.4 s of a 5 s validate) nor
    reads the file again. A file that fails is checked again every time."""
    from mosaic_spec.cache import cache_dir, write_atomically

    try:
        version = importlib.metadata.version("mosaic-spec")
    except importlib.metadata.PackageNotFoundError:
        version = "source"
    digest = hashlib.sha256(f"{reference}\0{version}\0".encode())
    try:
        digest.update(path.read_bytes())
    except OSError:
        digest = None  # type: ignore[assignment]
    marker = cache_dir() / "checkpoints" / f"{digest.hexdigest()}.ok" if digest else None
    if marker is not None and marker.is_file():
        return
    _checker(reference)(path)  # type: ignore[operator]
    if marker is not None:
        write_atomically(marker, b"")


def checkpoint_issues(loaded: LoadedTask, *, load: bool = True) -> list[Issue]:
    """Every problem with the checkpoints of a task's enabled skills, located.

    Args:
        loaded: The task.
        load: Read each file as its skill will (this imports the skill's loader, e.g.
            torch); without it only existence and confinement are checked.

    Returns:
        One issue per bad file, located at the ``params`` key naming it. Skills whose type
        or params are invalid are skipped: ``validate_skills`` reports those.
    """
    issues: list[Issue] = []
    for name, spec in loaded.task.library().skills.items():
        if not spec.enabled:
            continue
        try:
            declared = SKILLS.declaration(spec.type)
            params = declared.params.model_validate(spec.params)
        except (MosaicError, ValidationError):
            continue
        if declared.checkpoints is None:
            continue
        for key, relative in declared.checkpoints(params).items():
            key_path = skill_key_path(name, "params", key)
            try:
                path = loaded.resolve(relative, key_path=key_path, what="checkpoint",
                                      must_exist=not (load and declared.check_checkpoint))
                if load and declared.check_checkpoint:
                    _check_once(declared.check_checkpoint, path)
            except SpecError as error:
                help_ = f"; {declared.checkpoint_help}" if declared.checkpoint_help else ""
                issues.extend(dataclasses.replace(i, message=i.message + help_)
                              for i in error.issues)
            except CheckpointError as error:
                issues.append(Issue(error.code, error.message, loaded.locate(key_path),
                                    key_path))
    return issues


def check_checkpoints(loaded: LoadedTask) -> None:
    """Raise for the first bad checkpoint of a task, before any skill runs.

    Raises:
        CheckpointError: One line: where it is named, the file, what is wrong, and how to
            make a good one.
    """
    issues = checkpoint_issues(loaded, load=True)
    if issues:
        first = issues[0]
        raise CheckpointError(first.message, code=first.code, location=first.location)
