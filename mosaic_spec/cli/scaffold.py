"""``mosaic init``: scaffold a task-library repository."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from mosaic_spec.cli._common import fail, say
from mosaic_spec.errors import MosaicError

__all__ = ["init"]


def init(
    directory: Annotated[Path, typer.Argument(help="Folder of the new repository.")],
    name: Annotated[str | None, typer.Option(
        help="Distribution name (default: the folder's name).")] = None,
    hook_repo: Annotated[str | None, typer.Option(
        "--hook-repo", help="Git repository of the mosaic-validate pre-commit hook (default: "
        "the installed mosaic-spec's repository URL; without one, a local hook that runs "
        "the installed mosaic).")] = None,
) -> None:
    """Scaffold a task-library repository: pyproject, tasks, skills, pre-commit and CI."""
    from mosaic_spec.scaffold import scaffold_library

    try:
        written = scaffold_library(directory, name, hook_repo=hook_repo)
    except MosaicError as exc:
        raise fail(exc) from None
    for path in written:
        say(f"wrote {path}")
    say(f"next: cd {directory} && pip install -e . && mosaic validate .")
