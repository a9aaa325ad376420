"""The ``packages:`` map of a task, a library or a robot description, and ``package://`` names.

ROS-style model files name their meshes ``package://NAME/path``; a spec names
files the same way once ``packages:`` says where ``NAME`` is::

    packages:
      my_models: models              # a folder relative to this file, inside the library root
      example-robot-data:            # a folder of an installed Python distribution
        distribution: example-robot-data
        path: cmeel.prefix/share/example-robot-data   # optional; see PythonPackage

A ``package://`` name must stay inside its package's folder (``..`` cannot
leave it), so a package map is the one way a spec reaches files outside the
library root besides ``pkg:`` and ``--allow-outside``.

Two names need no declaration, because Drake's own package map knows them:
``drake`` is the ``share/drake`` folder of the installed Drake (its example
tables and objects), found through pydrake when a name first uses it, so that
loading a spec that does not name it imports no Drake. ``drake_models`` is a
package Drake downloads on first use; mosaic-spec never triggers that download
(it hangs or fails without a network) and says how to declare a local copy.
A declared package of either name wins.
"""

from __future__ import annotations

import difflib
import functools
import importlib.metadata
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec._names import listing
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec.robot_description import PackageSpec, PythonPackage

__all__ = ["DRAKE_PACKAGE", "PACKAGE_SCHEME", "PackageMap", "drake_share_folder",
           "is_package_uri", "package_folders", "resolve_in_model"]

PACKAGE_SCHEME = "package://"
"""The prefix of a name resolved through a ``packages:`` map."""
DRAKE_PACKAGE = "drake"
"""The package Drake's own map resolves to the installed wheel's ``share/drake``."""
_REMOTE_DRAKE_PACKAGE = "drake_models"

KeyPath = tuple[str | int, ...]


def is_package_uri(name: str) -> bool:
    """Whether a name is ``package://NAME/path``."""
    return name.startswith(PACKAGE_SCHEME)


def _normalized(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


@functools.lru_cache(maxsize=32)
def _distribution_folder(distribution: str, path: str | None, package: str) -> Path:
    """The folder of ``package`` inside an installed distribution (see :class:`PythonPackage`)."""
    try:
        dist = importlib.metadata.distribution(distribution)
    except importlib.metadata.PackageNotFoundError:
        installed = sorted({_normalized(d.metadata["Name"] or "")
                            for d in importlib.metadata.distributions()} - {""})
        close = difflib.get_close_matches(_normalized(distribution), installed, n=1, cutoff=0.6)
        hint = f"did you mean '{close[0]}'?" if close else f"install it: pip install {distribution}"
        raise ValueError(f"no installed Python distribution is named '{distribution}'; "
                         f"{hint}") from None
    base = Path(str(dist.locate_file(""))).resolve()
    if path is not None:
        folder = (base / path).resolve()
        if PurePosixPath(path).is_absolute() or not folder.is_relative_to(base):
            raise ValueError(f"path '{path}' leaves the distribution '{distribution}' ({base})")
        if not folder.is_dir():
            raise ValueError(f"the distribution '{distribution}' has no folder '{path}' "
                             f"(looked for {folder})")
        return folder
    # The folder named like the package that holds most of the distribution's files:
    # example-robot-data keeps its models in cmeel.prefix/share/example-robot-data/ (and a
    # few headers in cmeel.prefix/include/example-robot-data/).
    counts: dict[PurePosixPath, int] = {}
    for f in dist.files or ():
        for i, part in enumerate(f.parts[:-1]):
            if part == package:
                folder_of = PurePosixPath(*f.parts[: i + 1])
                counts[folder_of] = counts.get(folder_of, 0) + 1
                break
    candidates = sorted(counts, key=lambda p: (-counts[p], len(p.parts), str(p)))
    return (base / candidates[0]).resolve()


@functools.lru_cache(maxsize=1)
def drake_share_folder() -> Path:
    """The folder ``package://drake/`` means: the installed Drake's ``share/drake``.

    Asked of Drake's own package map, so that a name resolves exactly as Drake resolves
    it; pydrake is imported here, on first use, and not when this module is.
    """
    from pydrake.multibody.parsing import PackageMap as DrakePackageMap

    return Path(DrakePackageMap().GetPath(DRAKE_PACKAGE)).resolve()


def _remote_package_issue(uri: str, what: str) -> str:
    """Why ``package://drake_models/...`` is refused, and what to write instead."""
    return (f"{what} '{uri}' is in the package '{_REMOTE_DRAKE_PACKAGE}', which Drake "
            "downloads from the internet on first use, and mosaic-spec never starts that "
            "download; fetch a copy of drake_models (github.com/RobotLocomotion/models) "
            f"and declare it: packages: {{{_REMOTE_DRAKE_PACKAGE}: path/to/models}}")


@dataclass(frozen=True)
class PackageMap:
    """Package folders by name, and where the map that declared each was written.

    Attributes:
        folders: Absolute folder of each package.
        declared_in: Which file declared the packages, for messages.
    """

    folders: Mapping[str, Path] = field(default_factory=dict)
    declared_in: str = ""

    def merged(self, other: PackageMap) -> PackageMap:
        """This map with ``other``'s packages added; this map's win on a clash."""
        return PackageMap({**other.folders, **self.folders}, self.declared_in or other.declared_in)

    def folder(self, name: str) -> Path | None:
        """The folder of package ``name``: declared, else Drake's own ``drake``; or None."""
        declared = self.folders.get(name)
        if declared is not None or name != DRAKE_PACKAGE:
            return declared
        return drake_share_folder()

    def resolve(self, uri: str, *, what: str, location: Location | None,
                key_path: Sequence[str | int] = (), must_exist: bool = True) -> Path:
        """The file a ``package://NAME/path`` name means.

        Raises:
            SpecError: ``unknown_package`` (with a did-you-mean and the declared names),
                ``path_outside_root`` (the path leaves the package) or ``file_not_found``.
        """
        name, _, inner = uri[len(PACKAGE_SCHEME):].partition("/")
        folder = self.folder(name)
        if folder is None and name == _REMOTE_DRAKE_PACKAGE:
            raise SpecError.single("remote_package", _remote_package_issue(uri, what),
                                   location, tuple(key_path))
        if folder is None:
            close = difflib.get_close_matches(name, [*self.folders, DRAKE_PACKAGE], n=1)
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise SpecError.single(
                "unknown_package",
                f"{what} '{uri}' refers to unknown package '{name}'; {hint}declared packages: "
                f"{listing(self.folders)} (and Drake's own '{DRAKE_PACKAGE}'). Declare it "
                "under packages: (a folder, or {distribution: NAME} for an installed Python "
                "distribution)",
                location, tuple(key_path))
        return resolve_named(inner or ".", base_dir=folder, root=folder, allow_outside=False,
                             what=f"{what} '{uri}': the file", location=location,
                             key_path=key_path, must_exist=must_exist)


def package_folders(packages: Mapping[str, PackageSpec], *, base_dir: Path, root: Path,
                    allow_outside: bool, locate: Callable[[KeyPath], Location | None],
                    key_prefix: KeyPath = ("packages",), declared_in: str = ""
                    ) -> tuple[PackageMap, list[Issue]]:
    """Resolves a ``packages:`` map to folders.

    Args:
        packages: The map as validated.
        base_dir: Directory of the file that declares it.
        root: The library root a folder entry must stay in.
        allow_outside: Skip that confinement.
        locate: Where a key path of the declaring document is written.
        key_prefix: Key path of the map in that document.
        declared_in: The declaring file, for messages.

    Returns:
        The map, and one issue per entry that does not resolve.
    """
    folders: dict[str, Path] = {}
    issues: list[Issue] = []
    for name, spec in packages.items():
        key_path = (*key_prefix, name)
        where = locate(key_path)
        if isinstance(spec, PythonPackage):
            try:
                folders[name] = _distribution_folder(spec.distribution, spec.path, name)
            except ValueError as exc:
                issues.append(Issue("package_not_found", f"package '{name}': {exc}", where,
                                    key_path))
            continue
        try:
            folder = resolve_named(spec, base_dir=base_dir, root=root,
                                   allow_outside=allow_outside, what=f"package '{name}' folder",
                                   location=where, key_path=key_path, must_exist=False)
        except SpecError as error:
            issues.extend(error.issues)
            continue
        if not folder.is_dir():
            issues.append(Issue("file_not_found",
                                f"package '{name}' names the folder '{spec}', which does not "
                                f"exist (looked for {folder})", where, key_path))
            continue
        folders[name] = folder
    return PackageMap(folders, declared_in), issues


def resolve_in_model(raw: str, *, model: Path, packages: PackageMap, root: Path,
                     allow_outside: bool, location: Location | None,
                     key_path: Sequence[str | int] = ()) -> Path:
    """A file that a model or directives file names (a mesh, a model, nested directives).

    Args:
        raw: The name as the file writes it: ``package://NAME/path``, ``file://`` and an
            absolute path, or a path relative to ``model``.
        model: The file that names it.
        packages: Where ``package://`` names resolve; such a name stays inside its package.
        root: The folder any other name must stay inside: the package or distribution the
            naming file was reached through, or the library root.
        allow_outside: Skip the confinement to ``root`` (``--allow-outside``).
        location: Where the spec names ``model``, for errors.
        key_path: Key path of that name.

    Returns:
        The absolute path (not checked for existence: whoever reads it says so).

    Raises:
        SpecError: ``path_outside_root``, ``unknown_package`` or ``remote_package``.
    """
    what = f"file named in {model.name}"
    if is_package_uri(raw):
        return packages.resolve(raw, what=what, location=location, key_path=key_path,
                                must_exist=False)
    relative = raw[len("file://"):] if raw.startswith("file://") else raw
    return resolve_named(relative, base_dir=model.parent, root=root, allow_outside=allow_outside,
                         what=what, location=location, key_path=key_path, must_exist=False)
