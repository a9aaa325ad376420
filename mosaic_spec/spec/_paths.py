"""Resolving the files a task names, confined to the library root."""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from pathlib import Path, PurePosixPath

from mosaic_spec.errors import Location, SpecError

ROOT_MARKERS = ("pyproject.toml", ".git", ".mosaic-root")
"""Files or directories whose presence makes a directory a library root."""

_MAX_LISTED = 8


def find_root(path: Path) -> Path:
    """The library root of a file: see :func:`mosaic_spec.spec.loader.find_root`."""
    start = path.absolute()
    directory = start if start.is_dir() else start.parent
    for candidate in (directory, *directory.parents):
        if any((candidate / marker).exists() for marker in ROOT_MARKERS):
            return candidate
    return directory


def _siblings_hint(target: Path, relative: str) -> str:
    """A did-you-mean over the names next to a missing file, or what is there instead."""
    directory = target.parent
    if not directory.is_dir():
        return f"; the directory {directory} does not exist"
    names = sorted(p.name for p in directory.iterdir() if not p.name.startswith("."))
    close = difflib.get_close_matches(target.name, names, n=1, cutoff=0.6)
    if close:
        suggestion = str(PurePosixPath(relative).with_name(close[0]))
        return f"; did you mean '{suggestion}'?"
    if not names:
        return f"; {directory} is empty"
    listed = ", ".join(names[:_MAX_LISTED]) + (", ..." if len(names) > _MAX_LISTED else "")
    return f"; files there: {listed}"


def resolve_named(
    relative: str,
    *,
    base_dir: Path,
    root: Path,
    allow_outside: bool,
    what: str,
    location: Location | None,
    key_path: Sequence[str | int] = (),
    must_exist: bool = True,
) -> Path:
    """Resolves a file name given in a spec, relative to the directory of the file naming it.

    Args:
        relative: The name as written.
        base_dir: Directory of the file that names it.
        root: The library root the result must lie in (unless ``allow_outside``).
        allow_outside: Skip the confinement check.
        what: What the file is, for messages (``skill library``).
        location: Where the name is written.
        key_path: Key path of the name.
        must_exist: Also require that the file exists.

    Returns:
        The resolved absolute path, symlinks followed.

    Raises:
        SpecError: ``path_outside_root`` or ``file_not_found``.
    """
    if not relative.strip():
        raise SpecError.single(
            "file_not_found",
            f"the {what} name is empty; name a file relative to {base_dir}",
            location,
            key_path,
        )
    named = Path(relative).expanduser() if relative.startswith("~") else Path(relative)
    target = (base_dir / named).resolve()
    root = root.resolve()
    if not allow_outside:
        if named.is_absolute():
            raise SpecError.single(
                "path_outside_root",
                f"{what} '{relative}' is an absolute path (it resolves to {target}); name it "
                f"relative to {base_dir}, inside the library root {root}, or pass "
                "--allow-outside",
                location,
                key_path,
            )
        if not target.is_relative_to(root):
            raise SpecError.single(
                "path_outside_root",
                f"{what} '{relative}' resolves to {target}, outside the library root {root}; "
                "name a file inside the root, or pass --allow-outside",
                location,
                key_path,
            )
    if must_exist and not target.is_file():
        if target.is_dir():
            problem = f"{what} '{relative}' is a directory ({target}); name a file"
        else:
            problem = (
                f"{what} '{relative}' not found (looked for {target})"
                f"{_siblings_hint(target, relative)}"
            )
        raise SpecError.single("file_not_found", problem, location, key_path)
    return target
