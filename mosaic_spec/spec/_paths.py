"""Resolving the files a task names, confined to the library root or to a distribution.

A name is either a path relative to the file that writes it, which must stay
inside the library root, or a *package reference* ``pkg:NAME/path``: ``path``
inside the installed Python distribution ``NAME`` (as ``pip`` spells it, e.g.
``pkg:mosaic-spec/data/skills/tabletop.yaml``). A distribution's root is the folder
of its top-level import package (``site-packages/mosaic_spec`` for ``mosaic-spec``,
or the source folder of an editable install), and a reference must stay inside
it. Relative names written in a file that was reached through ``pkg:`` are
confined to that distribution in turn, so a packaged library can name its
checkpoint beside itself.
"""

from __future__ import annotations

import difflib
import functools
import importlib.metadata
import importlib.util
import re
from collections.abc import Iterable, Sequence
from pathlib import Path, PurePosixPath

from mosaic_spec.errors import Location, SpecError

__all__ = [
    "PACKAGE_DATA",
    "PKG_SCHEME",
    "ROOT_MARKERS",
    "distribution_root",
    "find_root",
    "is_pkg_reference",
    "resolve_named",
    "resolve_pkg_reference",
]

ROOT_MARKERS = ("pyproject.toml", ".git", ".mosaic-root")
"""Files or directories whose presence makes a directory a library root."""

PKG_SCHEME = "pkg:"
"""The prefix of a reference into an installed distribution: ``pkg:NAME/path``."""

PACKAGE_DATA = Path(__file__).resolve().parents[1] / "data"
"""mosaic-spec's own data folder (the shipped skill library, its checkpoint, the schemas);
``pkg:mosaic-spec/data/...`` names the same files."""

_MAX_LISTED = 8
# ``extpkg:skills/x.yaml`` is what people try first for a file of a package; it gets a pointer
# to pkg:. ``package://`` is left to the ``packages:`` map, and ``C:\\`` is a drive, not a scheme.
_FOREIGN_SCHEMES = re.compile(r"^([A-Za-z][\w.-]+:(?![\\/]))")


def find_root(path: Path) -> Path:
    """The library root of a file: see :func:`mosaic_spec.spec.loader.find_root`."""
    start = path.absolute()
    directory = start if start.is_dir() else start.parent
    for candidate in (directory, *directory.parents):
        if any((candidate / marker).exists() for marker in ROOT_MARKERS):
            return candidate
        if _installed_package(candidate):
            return candidate
    return directory


def _installed_package(directory: Path) -> bool:
    """Whether a folder is an installed package (an ``__init__.py`` in a folder that holds
    ``*.dist-info``, as site-packages does): an installed library is its own root, as its
    source tree's pyproject.toml made it, so its tasks may name ``../skills/...``."""
    return (directory / "__init__.py").is_file() and any(directory.parent.glob("*.dist-info"))


_KINDS = (".dmd.yaml", ".yaml.j2", ".yaml", ".sdf", ".urdf", ".xml", ".obj", ".stl", ".dae")
"""Name endings that say what a file is: a suggestion keeps the ending of the missing name."""


def _kind(name: str) -> str:
    name = name[:-4] + ".yaml" if name.endswith(".yml") else name  # one kind, two spellings
    return next((k for k in _KINDS if name.endswith(k)), PurePosixPath(name).suffix)


def _looks_like(path: Path, what: str) -> bool:
    """Whether a YAML file next to a missing library (or task) is one: a library has no
    ``goal:`` at its top level, a task has one. Other kinds are not read."""
    wants_library, wants_task = "library" in what, what == "task"
    if not (wants_library or wants_task) or _kind(path.name) != ".yaml":
        return True
    if not path.is_file():
        return False  # a pipe would block the read
    try:
        with path.open(encoding="utf-8", errors="replace") as file:
            head = file.read(4096)
    except OSError:
        return False
    has_goal = any(line.startswith("goal:") for line in head.splitlines())
    return has_goal if wants_task else not has_goal


def _siblings_hint(target: Path, relative: str, what: str = "") -> str:
    """A did-you-mean over the names of the same kind next to a missing file, or what is
    there instead."""
    directory = target.parent
    if not directory.is_dir():
        return f"; the directory {directory} does not exist"
    names = sorted(p.name for p in directory.iterdir() if not p.name.startswith("."))
    kind = _kind(target.name)
    alike = [n for n in names if _kind(n) == kind][:200]
    alike = [n for n in alike if _looks_like(directory / n, what)]
    # A name of the same kind first; then any (the typo may be in the ending itself).
    close = (difflib.get_close_matches(target.name, alike, n=1, cutoff=0.6)
             or difflib.get_close_matches(target.name, [n for n in names if _kind(n) != kind],
                                          n=1, cutoff=0.6))
    if close:
        suggestion = str(PurePosixPath(relative).with_name(close[0]))
        return f"; did you mean '{suggestion}'?"
    if not names:
        return f"; {directory} is empty"
    shown = alike or names
    listed = ", ".join(shown[:_MAX_LISTED]) + (", ..." if len(shown) > _MAX_LISTED else "")
    return f"; {'files of that kind' if alike else 'files'} there: {listed}"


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
    package_roots: Iterable[Path] = (),
) -> Path:
    """Resolves a file name given in a spec, relative to the directory of the file naming it.

    Args:
        relative: The name as written, or a ``pkg:NAME/path`` reference.
        base_dir: Directory of the file that names it.
        root: The library root the result must lie in (unless ``allow_outside``).
        allow_outside: Skip the confinement check.
        what: What the file is, for messages (``skill library``).
        location: Where the name is written.
        key_path: Key path of the name.
        must_exist: Also require that the file exists.
        package_roots: Roots of the distributions this load reached through ``pkg:``; a
            name written in a file inside one must stay inside that one.

    Returns:
        The resolved absolute path, symlinks followed.

    Raises:
        SpecError: ``path_outside_root``, ``file_not_found``, ``bad_reference`` or
            ``package_not_found``.
    """
    if is_pkg_reference(relative):
        return resolve_pkg_reference(relative, what=what, location=location,
                                     key_path=key_path, must_exist=must_exist)
    foreign = _FOREIGN_SCHEMES.match(relative)
    if foreign and not (base_dir / relative).exists():
        rest = f"{foreign.group(1)[:-1]}/{relative[foreign.end():].lstrip('/')}"
        raise SpecError.single(
            "bad_reference",
            f"{what} '{relative}' uses the scheme '{foreign.group(1)}', which mosaic-spec does "
            f"not know; a file inside an installed distribution is named pkg:NAME/path (did "
            f"you mean 'pkg:{rest}'?), any other file relative to this one", location, key_path)
    if not relative.strip():
        raise SpecError.single(
            "file_not_found",
            f"the {what} name is empty; name a file relative to {base_dir}",
            location,
            key_path,
        )
    named = Path(relative).expanduser() if relative.startswith("~") else Path(relative)
    target = (base_dir / named).resolve()
    root = _confining_root(base_dir, root.resolve(), package_roots)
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
        elif target.exists():
            problem = (f"{what} '{relative}' is not a regular file (a pipe or a device: "
                       f"{target}); name a file")
        else:
            problem = (
                f"{what} '{relative}' not found (looked for {target})"
                f"{_siblings_hint(target, relative, what)}"
            )
        raise SpecError.single("file_not_found", problem, location, key_path)
    return target


def is_pkg_reference(name: str) -> bool:
    """Whether a name is a ``pkg:NAME/path`` reference (rather than a file path)."""
    return name.startswith(PKG_SCHEME)


def _normalized(name: str) -> str:
    """A distribution name as PEP 503 compares them: ``Mosaic_Spec`` is ``mosaic-spec``."""
    return re.sub(r"[-_.]+", "-", name).lower()


def _top_level_packages(dist: importlib.metadata.Distribution) -> list[str]:
    """The import packages a distribution installs, from its metadata."""
    listed = (dist.read_text("top_level.txt") or "").split()
    if listed:
        return listed
    tops = {f.parts[0] for f in dist.files or () if len(f.parts) > 1
            and not f.parts[0].endswith((".dist-info", ".egg-info", ".data"))
            and f.parts[0] != "__pycache__"}
    return sorted(tops)


def _package_folder(top: str, dist: importlib.metadata.Distribution) -> Path | None:
    """Where Python imports ``top`` from (an editable install's source folder included)."""
    try:
        spec = importlib.util.find_spec(top)
    except (ImportError, ValueError):
        spec = None
    if spec is not None and spec.submodule_search_locations:
        return Path(next(iter(spec.submodule_search_locations))).resolve()
    located = Path(str(dist.locate_file(top)))
    return located.resolve() if located.is_dir() else None


@functools.lru_cache(maxsize=64)
def distribution_root(name: str) -> Path:
    """The data folder of an installed Python distribution: its top-level package's folder.

    Args:
        name: The distribution's name as ``pip`` spells it (``mosaic-spec``); case, ``-``,
            ``_`` and ``.`` are compared as PEP 503 does.

    Returns:
        The absolute folder, symlinks followed. With several top-level packages, the one
        named like the distribution.

    Raises:
        SpecError: ``package_not_found`` when no such distribution is installed (with a
            did-you-mean over the installed ones), or when it installs no package folder.
    """
    wanted = _normalized(name)
    try:
        dist = importlib.metadata.distribution(name)
    except importlib.metadata.PackageNotFoundError:
        installed = sorted({_normalized(d.metadata["Name"] or "")
                            for d in importlib.metadata.distributions()} - {""})
        close = difflib.get_close_matches(wanted, installed, n=1, cutoff=0.6)
        hint = f"; did you mean 'pkg:{close[0]}/...'?" if close else (
            f"; install it (pip install {name}) or check the spelling")
        raise SpecError.single(
            "package_not_found",
            f"no installed Python distribution is named '{name}'{hint}") from None
    folders = {top: _package_folder(top, dist) for top in _top_level_packages(dist)}
    found = {top: folder for top, folder in folders.items() if folder is not None}
    if not found:
        raise SpecError.single(
            "package_not_found",
            f"the distribution '{name}' installs no package folder that could hold data "
            "files; a library shared with pkg: keeps its YAML inside its import package")
    preferred = found.get(wanted.replace("-", "_"))
    return preferred if preferred is not None else found[sorted(found)[0]]


def resolve_pkg_reference(
    reference: str,
    *,
    what: str = "file",
    location: Location | None = None,
    key_path: Sequence[str | int] = (),
    must_exist: bool = True,
) -> Path:
    """Resolves ``pkg:NAME/path`` to a file inside the installed distribution ``NAME``.

    Args:
        reference: The reference as written, e.g. ``pkg:mosaic-spec/data/skills/tabletop.yaml``.
        what: What the file is, for messages (``skill library``).
        location: Where the reference is written.
        key_path: Key path of the reference.
        must_exist: Also require that the file exists.

    Returns:
        The absolute path, symlinks followed; it lies inside :func:`distribution_root`.

    Raises:
        SpecError: ``bad_reference`` (not ``pkg:NAME/path``), ``package_not_found``,
            ``path_outside_root`` (the path leaves the distribution) or ``file_not_found``.
    """
    body = reference[len(PKG_SCHEME):]
    name, slash, inner = body.partition("/")
    if not name or not slash or not inner.strip("/"):
        raise SpecError.single(
            "bad_reference",
            f"{what} '{reference}' is not pkg:NAME/path; write e.g. "
            "pkg:mosaic-spec/data/skills/tabletop.yaml", location, key_path)
    try:
        root = distribution_root(name)
    except SpecError as error:
        raise SpecError.single("package_not_found", f"{what} '{reference}': "
                               f"{error.issues[0].message}", location, key_path) from None
    target = (root / inner).resolve()
    if PurePosixPath(inner).is_absolute() or not target.is_relative_to(root):
        raise SpecError.single(
            "path_outside_root",
            f"{what} '{reference}' resolves to {target}, outside the distribution '{name}' "
            f"({root}); name a file inside it", location, key_path)
    if must_exist and not target.is_file():
        problem = (f"{what} '{reference}' is a directory ({target}); name a file"
                   if target.is_dir() else
                   f"{what} '{reference}' not found in the distribution '{name}' (looked for "
                   f"{target}){_siblings_hint(target, reference)}")
        raise SpecError.single("file_not_found", problem, location, key_path)
    return target


def _confining_root(base_dir: Path, root: Path, package_roots: Iterable[Path]) -> Path:
    """The root a name written in ``base_dir`` must stay in: its distribution's, or ``root``."""
    base = base_dir.resolve()
    inside = [r for r in package_roots if base.is_relative_to(r)]
    return max(inside, key=lambda r: len(r.parts)) if inside else root
