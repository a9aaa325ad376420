"""Loading tasks and skill libraries from YAML files.

::

    load_task(path, variables=...)
    ├── render a .yaml.j2 family in a Jinja2 sandbox (``--set`` variables)
    ├── parse safely, recording where every key and value starts (SourceMap)
    ├── extends: base.yaml      deep-merge over the base: mappings merge, lists and scalars replace
    ├── skills: lib.yaml        load_library(...), which may itself extend a base library
    │   (either may be pkg:NAME/path, a file inside an installed distribution)
    ├── validate with pydantic; every problem becomes an Issue at file:line:col
    └── check that named files (meshes, a robot file) exist inside the library root

Every file a task names resolves relative to the file that names it and must
stay inside the library root (:func:`find_root`) unless ``allow_outside`` is
given; a ``pkg:NAME/path`` reference stays inside its distribution instead
(:mod:`mosaic_spec.spec._paths`). All problems of a document are collected and raised as one
:class:`~mosaic_spec.errors.SpecError`. Reading one document (rendering,
parsing, ``extends``) is :mod:`mosaic_spec.spec._documents`; this module
assembles tasks and libraries from documents.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec import _paths
from mosaic_spec.spec._documents import EXTENDS, DocumentReader, SourceMap
from mosaic_spec.spec._packages import PackageMap, is_package_uri
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec._validation import issues_from_validation
from mosaic_spec.spec._variables import load_params_file, render_task_template
from mosaic_spec.spec._yaml import KeyPath
from mosaic_spec.spec.models import SkillLibrary, Task
from mosaic_spec.spec.robots import LoadedRobot, resolve_task_robot

__all__ = [
    "LoadedTask",
    "SourceMap",
    "find_root",
    "load_library",
    "load_params_file",
    "load_task",
    "parse_set_options",
    "render_task_template",
]

_LIBRARY_SUFFIXES = (".yaml", ".yml")


@dataclass(frozen=True)
class LoadedTask:
    """A validated task together with where each part of it came from.

    Attributes:
        task: The task; ``task.skills`` is always a ``SkillLibrary`` (a path is loaded).
        source: The task file (for a ``.yaml.j2`` family: the template).
        root: The library root that every referenced file must stay inside.
        source_map: Positions in the task document, with keys as in the task.
        library_source: The file the skill library came from; None if it is inline.
        library_map: Positions in the library file; None if the library is inline.
        allow_outside: Whether referenced files may lie outside ``root``.
        package_roots: Distributions the task reached through ``pkg:`` references; a name
            written in a file inside one is confined to that one.
        packages: Where ``package://NAME/...`` names resolve (the task's and its library's
            ``packages:``).
        robot: The robot description and where it was written (:mod:`mosaic_spec.spec.robots`).
    """

    task: Task
    source: Path
    root: Path
    source_map: SourceMap
    library_source: Path | None = None
    library_map: SourceMap | None = None
    allow_outside: bool = False
    package_roots: tuple[Path, ...] = ()
    packages: PackageMap = field(default_factory=PackageMap)
    robot: LoadedRobot | None = None

    def locate(self, key_path: Sequence[str | int]) -> Location | None:
        """Where the value at ``key_path`` (a path in the task) was written.

        Paths below ``skills`` lead into the library file when the library came from one:
        ``("skills", "skills", "pick", "params")`` is ``skills.pick.params`` there.

        Args:
            key_path: Keys and list indices from the task's root.

        Returns:
            The location of the longest known prefix, or None.
        """
        path = tuple(key_path)
        if self.library_map is not None and len(path) >= 2 and path[0] == "skills":
            return self.library_map.locate(path[1:])
        return self.source_map.locate(path)

    def resolve(
        self,
        relative: str,
        *,
        key_path: Sequence[str | int] = (),
        what: str = "file",
        must_exist: bool = True,
    ) -> Path:
        """Resolves a file named in the task, e.g. a skill's checkpoint, inside the root.

        The name is relative to the file that wrote ``key_path`` (the library file for a path
        below ``skills``, a base file for a value inherited through ``extends``), or to the
        task file when ``key_path`` is empty.

        Args:
            relative: The name as written.
            key_path: Where it is written, for the base directory and for error locations.
            what: What the file is, for messages (``checkpoint``).
            must_exist: Also require that the file exists.

        Returns:
            The absolute path, symlinks followed.

        Raises:
            SpecError: ``path_outside_root`` (unless ``allow_outside``) or ``file_not_found``,
                located at ``key_path``.
        """
        location = self.locate(key_path) if key_path else None
        named_in = Path(location.file) if location is not None else self.source
        return resolve_named(
            relative,
            base_dir=named_in.parent,
            root=self.root,
            allow_outside=self.allow_outside,
            what=what,
            location=location or Location(str(self.source)),
            key_path=key_path,
            must_exist=must_exist,
            package_roots=self.package_roots,
        )


def find_root(path: Path) -> Path:
    """The library root of a task or library file.

    Args:
        path: The file (or a directory).

    Returns:
        The nearest enclosing directory, starting at the file's own, that holds
        ``pyproject.toml``, ``.git`` or a ``.mosaic-root`` file, or that is an installed
        package (an ``__init__.py`` beside the ``*.dist-info`` folders of site-packages);
        else the file's own directory.
    """
    return _paths.find_root(Path(path))


def parse_set_options(items: Sequence[str]) -> dict[str, str]:
    """Parses the ``--set name=value`` options of a task family.

    Args:
        items: The option values, e.g. ``["n_obstacles=4", "seed=3"]``. A later item with the
            same name replaces an earlier one.

    Returns:
        ``name -> value``, the values still strings; a template binds each to the YAML value
        it spells, so ``--set 'sizes=[0.1, 0.2]'`` is a list and ``--set 'at={x: 1}'`` a
        mapping.

    Raises:
        SpecError: ``bad_set_option`` for every item that is not ``name=value`` with a name
            that a template can use (letters, digits and ``_``, not starting with a digit).
    """
    result: dict[str, str] = {}
    issues: list[Issue] = []
    for item in items:
        name, equals, value = item.partition("=")
        name = name.strip()
        if not equals or not name.isidentifier():
            issues.append(
                Issue(
                    "bad_set_option",
                    f"--set {item!r} is not name=value with a name made of letters, digits and "
                    "'_'; write e.g. --set n_obstacles=4",
                )
            )
            continue
        result[name] = value
    if issues:
        raise SpecError(issues=issues)
    return result


def load_task(
    path: str | Path,
    *,
    variables: Mapping[str, str] | None = None,
    root: Path | None = None,
    allow_outside: bool = False,
) -> LoadedTask:
    """Loads, merges and validates a task file.

    Args:
        path: The task, ``.yaml`` or a ``.yaml.j2`` family.
        variables: ``--set`` values for a family; an error for a file that is no template.
        root: The library root; :func:`find_root` of ``path`` when omitted.
        allow_outside: Let the task name files outside ``root``.

    Returns:
        The task with its skill library loaded, and the positions of everything in it.

    Raises:
        SpecError: Holding every problem found, each located at ``file:line:col``.
    """
    session = _Session(variables or {}, allow_outside)
    try:
        return session.load_task(Path(path), root)
    except SpecError as error:
        raise session.finish(error) from error


def load_library(
    path: str | Path, *, root: Path | None = None, allow_outside: bool = False
) -> tuple[SkillLibrary, SourceMap]:
    """Loads, merges and validates a skill library file.

    Args:
        path: The library file.
        root: The library root; :func:`find_root` of ``path`` when omitted.
        allow_outside: Let the library name files outside ``root``.

    Returns:
        The library, and the positions of everything in it.

    Raises:
        SpecError: Holding every problem found, each located at ``file:line:col``.
    """
    session = _Session({}, allow_outside)
    try:
        source = session.enter(Path(path), root, "skill library")
        return session.load_library(source)
    except SpecError as error:
        raise session.finish(error) from error


class _Session(DocumentReader):
    """One load of a task or a skill library, from the documents the reader reads."""

    def load_library(self, path: Path) -> tuple[SkillLibrary, SourceMap]:
        doc = self.document(path, (), "skill library")
        source_map = doc.source_map()
        try:
            library = SkillLibrary.model_validate(doc.data)
        except ValidationError as error:
            raise SpecError(
                issues=issues_from_validation(
                    error,
                    SkillLibrary,
                    doc.data,
                    locate_value=source_map.locate,
                    locate_key=source_map.locate_key,
                    root_name="the skill library",
                    root_extra_keys=(EXTENDS,),
                )
            ) from error
        return library, source_map

    def load_task(self, path: Path, root: Path | None) -> LoadedTask:
        source = self.enter(path, root, "task")
        doc = self.document(source, (), "task")
        source_map = doc.source_map()
        data = dict(doc.data)
        issues: list[Issue] = []

        library_source: Path | None = None
        library_map: SourceMap | None = None
        named = data.get("skills")
        if isinstance(named, str) and named.endswith(_LIBRARY_SUFFIXES):
            where = source_map.locate(("skills",))
            try:
                library_source = self.resolve(named, base_dir=_named_in(where, source).parent,
                                              what="skill library", location=where,
                                              key_path=("skills",))
                library, library_map = self.load_library(library_source)
            except SpecError as error:
                issues.extend(error.issues)
                library_source = None
            else:
                data["skills"] = library

        task: Task | None = None
        try:
            task = Task.model_validate(data)
        except ValidationError as error:
            issues.extend(
                issues_from_validation(
                    error,
                    Task,
                    data,
                    locate_value=source_map.locate,
                    locate_key=source_map.locate_key,
                    root_name="the task",
                    root_extra_keys=(EXTENDS,),
                )
            )
        issues.extend(self._check_files(data, source_map, source))
        packages, robot = PackageMap(), None
        if task is not None:
            task, packages, robot, robot_issues = resolve_task_robot(
                task, source=source, root=self.root, allow_outside=self.allow_outside,
                locate=source_map.locate, locate_key=source_map.locate_key,
                library_source=library_source,
                locate_in_library=library_map.locate if library_map is not None else None)
            issues.extend(robot_issues)

        if self.variables and not self.rendered_any:
            issues.append(
                Issue(
                    "unused_variables",
                    f"--set {', '.join(sorted(self.variables))} given, but the task is not a "
                    "template (.yaml.j2) and extends none; drop --set, or write a .yaml.j2 "
                    "family that uses {{ name }}",
                    Location(str(source)),
                )
            )
        if issues or task is None:
            raise SpecError(issues=issues)
        return LoadedTask(
            task=task,
            source=source,
            root=self.root,
            source_map=source_map,
            library_source=library_source,
            library_map=library_map if library_source is not None else None,
            allow_outside=self.allow_outside,
            package_roots=tuple(sorted(self.package_roots)),
            packages=packages,
            robot=robot,
        )

    def _check_files(
        self, data: dict[str, Any], source_map: SourceMap, source: Path
    ) -> list[Issue]:
        """Checks the mesh and robot files the scene names; they must exist inside the root."""
        named: list[tuple[KeyPath, str, str]] = []
        scene = data.get("scene")
        if not isinstance(scene, dict):
            return []
        for group in ("fixtures", "objects"):
            bodies = scene.get(group)
            if not isinstance(bodies, dict):
                continue
            for name, body in bodies.items():
                mesh = body.get("mesh") if isinstance(body, dict) else None
                if (isinstance(mesh, dict) and isinstance(mesh.get("file"), str)
                        and not is_package_uri(mesh["file"])):
                    mesh_path: KeyPath = ("scene", group, name, "mesh", "file")
                    named.append((mesh_path, mesh["file"], "mesh file"))
        # The robot's files (and package:// names) are checked by spec.robots.resolve_robot.
        issues: list[Issue] = []
        for key_path, relative, what in named:
            where = source_map.locate(key_path)
            try:
                self.resolve(relative, base_dir=_named_in(where, source).parent, what=what,
                             location=where, key_path=key_path)
            except SpecError as error:
                issues.extend(error.issues)
        return issues


def _named_in(location: Location | None, default: Path) -> Path:
    """The file that wrote a value, so that a name in it resolves relative to that file."""
    return Path(location.file) if location is not None and location.file else default
