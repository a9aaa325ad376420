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

__all__ = ["PACKAGE_SCHEME", "PackageMap", "is_package_uri", "package_folders"]

PACKAGE_SCHEME = "package://"
"""The prefix of a name resolved through a ``packages:`` map."""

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

    def resolve(self, uri: str, *, what: str, location: Location | None,
                key_path: Sequence[str | int] = (), must_exist: bool = True) -> Path:
        """The file a ``package://NAME/path`` name means.

        Raises:
            SpecError: ``unknown_package`` (with a did-you-mean and the declared names),
                ``path_outside_root`` (the path leaves the package) or ``file_not_found``.
        """
        name, _, inner = uri[len(PACKAGE_SCHEME):].partition("/")
        folder = self.folders.get(name)
        if folder is None:
            close = difflib.get_close_matches(name, list(self.folders), n=1)
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise SpecError.single(
                "unknown_package",
                f"{what} '{uri}' refers to unknown package '{name}'; {hint}declared packages: "
                f"{listing(self.folders)}. Declare it under packages: (a folder, or "
                "{distribution: NAME} for an installed Python distribution)",
                location, tuple(key_path))
        return resolve_named(inner or ".", base_dir=folder, root=folder, allow_outside=False,
                             what=f"{what} '{uri}'", location=location, key_path=key_path,
                             must_exist=must_exist)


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
