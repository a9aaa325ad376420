"""Loading tasks and skill libraries from YAML files.

::

    load_task(path, variables=...)
    ├── render a .yaml.j2 family in a Jinja2 sandbox (``--set`` variables)
    ├── parse safely, recording where every key and value starts (SourceMap)
    ├── extends: base.yaml      deep-merge over the base: mappings merge, lists and scalars replace
    ├── skills: lib.yaml        load_library(...), which may itself extend a base library
    ├── validate with pydantic; every problem becomes an Issue at file:line:col
    └── check that named files (meshes, a robot file) exist inside the library root

Every file a task names resolves relative to the file that names it and must
stay inside the library root (:func:`find_root`) unless ``allow_outside`` is
given. All problems of a document are collected and raised as one
:class:`~mosaic_spec.errors.SpecError`.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec import _paths
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec._template import render_template
from mosaic_spec.spec._validation import describe_value, issues_from_validation
from mosaic_spec.spec._yaml import KeyPath, parse_yaml
from mosaic_spec.spec.models import SkillLibrary, Task

__all__ = [
    "LoadedTask",
    "SourceMap",
    "find_root",
    "load_library",
    "load_task",
    "parse_set_options",
]

_EXTENDS = "extends"
_LIBRARY_SUFFIXES = (".yaml", ".yml")
_RENUMBERED_NOTE = " (line numbers refer to the rendered template)"


@dataclass(frozen=True)
class SourceMap:
    """Where each part of a loaded document was written.

    Attributes:
        values: Start of every value (mapping, list item, scalar) by key path; the empty path
            is the document itself. Each location names the file that supplied the value, which
            differs from the document's own file for values inherited through ``extends``.
        keys: Start of every mapping key by key path.
    """

    values: Mapping[KeyPath, Location] = field(default_factory=dict)
    keys: Mapping[KeyPath, Location] = field(default_factory=dict)

    def locate(self, key_path: Sequence[str | int]) -> Location | None:
        """Where the value at ``key_path`` starts; the longest known prefix wins.

        Args:
            key_path: Keys and list indices from the document root, e.g.
                ``("scene", "objects", "plate", "mass")``.

        Returns:
            The location, or None when not even the document is known.
        """
        path = tuple(key_path)
        for end in range(len(path), -1, -1):
            location = self.values.get(path[:end])
            if location is not None:
                return location
        return None

    def locate_key(self, key_path: Sequence[str | int]) -> Location | None:
        """Where the key of ``key_path`` is written; :meth:`locate` when it has no key."""
        path = tuple(key_path)
        location = self.keys.get(path)
        return location if location is not None else self.locate(path)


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
    """

    task: Task
    source: Path
    root: Path
    source_map: SourceMap
    library_source: Path | None = None
    library_map: SourceMap | None = None
    allow_outside: bool = False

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
        )


def find_root(path: Path) -> Path:
    """The library root of a task or library file.

    Args:
        path: The file (or a directory).

    Returns:
        The nearest enclosing directory, starting at the file's own, that holds
        ``pyproject.toml``, ``.git`` or a ``.mosaic-root`` file; else the file's own directory.
    """
    return _paths.find_root(Path(path))


def parse_set_options(items: Sequence[str]) -> dict[str, str]:
    """Parses the ``--set name=value`` options of a task family.

    Args:
        items: The option values, e.g. ``["n_obstacles=4", "seed=3"]``. A later item with the
            same name replaces an earlier one.

    Returns:
        ``name -> value``, the values still strings.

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


@dataclass
class _Doc:
    """One parsed (and possibly merged) document and its positions."""

    data: dict[str, Any]
    values: dict[KeyPath, Location]
    keys: dict[KeyPath, Location]

    def source_map(self) -> SourceMap:
        return SourceMap(self.values, self.keys)


def _copy_positions(doc: _Doc, value: Any, path: KeyPath, out: _Doc) -> None:
    """Copies the positions of ``value`` (at ``path`` in ``doc``) and of everything inside it."""
    if path in doc.values:
        out.values[path] = doc.values[path]
    if isinstance(value, dict):
        for key, item in value.items():
            sub = (*path, key)
            if sub in doc.keys:
                out.keys[sub] = doc.keys[sub]
            _copy_positions(doc, item, sub, out)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            _copy_positions(doc, item, (*path, index), out)


def _merge_value(
    base: _Doc, base_value: Any, child: _Doc, child_value: Any, path: KeyPath, out: _Doc
) -> Any:
    if not (isinstance(base_value, dict) and isinstance(child_value, dict)):
        _copy_positions(child, child_value, path, out)
        return child_value
    if path in child.values:
        out.values[path] = child.values[path]
    merged: dict[str, Any] = {}
    for key, value in base_value.items():
        sub = (*path, key)
        owner = child if key in child_value else base
        if sub in owner.keys:
            out.keys[sub] = owner.keys[sub]
        if key in child_value:
            merged[key] = _merge_value(base, value, child, child_value[key], sub, out)
        else:
            _copy_positions(base, value, sub, out)
            merged[key] = value
    for key, value in child_value.items():
        if key not in base_value:
            sub = (*path, key)
            if sub in child.keys:
                out.keys[sub] = child.keys[sub]
            _copy_positions(child, value, sub, out)
            merged[key] = value
    return merged


def _merge(base: _Doc, child: _Doc) -> _Doc:
    """``child`` over ``base``: mappings merge key by key; lists and scalars replace."""
    out = _Doc({}, {}, {})
    out.data = _merge_value(base, base.data, child, child.data, (), out)
    return out


class _Session:
    """One load: the root, the options, and what the loaded files have in common."""

    def __init__(self, variables: Mapping[str, str], allow_outside: bool) -> None:
        self.variables = dict(variables)
        self.allow_outside = allow_outside
        self.root = Path.cwd()
        self.rendered_any = False
        self.renumbered: set[str] = set()
        self.main_file = ""

    def enter(self, path: Path, root: Path | None, what: str) -> Path:
        """Checks the file a load starts from and settles the root."""
        source = Path(os.path.abspath(path))
        self.main_file = str(source)
        chosen = Path(root).absolute() if root is not None else find_root(source)
        if not chosen.is_dir():
            raise SpecError.single(
                "bad_root",
                f"the library root {chosen} is not a directory; pass an existing directory "
                "that holds the task and the files it names",
                Location(str(source)),
            )
        self.root = chosen.resolve()
        resolve_named(
            str(path),
            base_dir=Path.cwd(),
            root=self.root,
            allow_outside=True,
            what=what,
            location=None,
        )
        if not self.allow_outside and not source.resolve().is_relative_to(self.root):
            raise SpecError.single(
                "path_outside_root",
                f"the {what} {source} is outside the library root {self.root}; pass a root "
                "that contains it, or --allow-outside",
                Location(str(source)),
            )
        return source

    def finish(self, error: SpecError) -> SpecError:
        """The final error: issues in file order, one line each, renumbered lines noted."""
        issues = []
        for issue in error.issues:
            message = " ".join(issue.message.split())
            location = issue.location
            if (
                location is not None
                and location.file in self.renumbered
                and location.line > 0
                and not issue.code.startswith("template_")
            ):
                message += _RENUMBERED_NOTE
            issues.append(dataclasses.replace(issue, message=message))

        def order(issue: Issue) -> tuple[int, str, int, int]:
            location = issue.location
            if location is None:
                return (2, "", 0, 0)
            first = 0 if location.file == self.main_file else 1
            return (first, location.file, location.line, location.column)

        issues.sort(key=order)
        return SpecError(issues=issues)

    def _read(self, path: Path) -> str:
        try:
            return path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as error:
            line = path.read_bytes()[: error.start].count(b"\n") + 1
            raise SpecError.single(
                "bad_encoding",
                f"byte {error.object[error.start]:#04x} is not UTF-8; save the file as UTF-8 text",
                Location(str(path), line, 1),
            ) from error
        except OSError as error:
            raise SpecError.single(
                "file_not_found",
                f"cannot read {path}: {error.strerror}; check that it is a readable file",
                Location(str(path)),
            ) from error

    def document(self, path: Path, chain: tuple[Path, ...], what: str) -> _Doc:
        """Reads one file (rendering a template), then merges it over what it extends."""
        file = str(path)
        text = self._read(path)
        if path.name.endswith(".j2"):
            text, renumbered = render_template(text, file, self.variables)
            self.rendered_any = True
            if renumbered:
                self.renumbered.add(file)
        data, values, keys = parse_yaml(text, file)
        if data is None:
            raise SpecError.single(
                "empty_document",
                f"the {what} file is empty; " + _NEEDS[what],
                Location(file),
            )
        if not isinstance(data, dict):
            raise SpecError.single(
                "not_a_mapping",
                f"the top level of a {what} file must be a mapping of keys, got "
                f"{describe_value(data)}; " + _NEEDS[what],
                values.get(()),
            )
        doc = _Doc(data, values, keys)
        if _EXTENDS not in data:
            return doc
        return self._extend(doc, path, chain, what)

    def _show(self, path: Path) -> str:
        return str(path.relative_to(self.root)) if path.is_relative_to(self.root) else str(path)

    def _extend(self, doc: _Doc, path: Path, chain: tuple[Path, ...], what: str) -> _Doc:
        named = doc.data.pop(_EXTENDS)
        where = doc.values.get((_EXTENDS,))
        doc.values = {k: v for k, v in doc.values.items() if k[:1] != (_EXTENDS,)}
        doc.keys = {k: v for k, v in doc.keys.items() if k[:1] != (_EXTENDS,)}
        if not isinstance(named, str):
            raise SpecError.single(
                "wrong_type",
                f"extends: expected the name of a base {what} file (a string), got "
                f"{describe_value(named)}",
                where,
                (_EXTENDS,),
            )
        base_path = resolve_named(
            named,
            base_dir=path.parent,
            root=self.root,
            allow_outside=self.allow_outside,
            what=f"base {what}",
            location=where,
            key_path=(_EXTENDS,),
        )
        visited = (*chain, path.resolve())
        if base_path in visited:
            loop = [*visited[visited.index(base_path) :], base_path]
            raise SpecError.single(
                "extends_cycle",
                f"extends makes a cycle: {' -> '.join(self._show(p) for p in loop)}; a file "
                "cannot extend itself, directly or through others, so remove one of these "
                "extends",
                where,
                (_EXTENDS,),
            )
        base = self.document(base_path, visited, what)
        return _merge(base, doc)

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
                    root_extra_keys=(_EXTENDS,),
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
                library_source = resolve_named(
                    named,
                    base_dir=_named_in(where, source).parent,
                    root=self.root,
                    allow_outside=self.allow_outside,
                    what="skill library",
                    location=where,
                    key_path=("skills",),
                )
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
                    root_extra_keys=(_EXTENDS,),
                )
            )
        issues.extend(self._check_files(data, source_map, source))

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
                if isinstance(mesh, dict) and isinstance(mesh.get("file"), str):
                    mesh_path: KeyPath = ("scene", group, name, "mesh", "file")
                    named.append((mesh_path, mesh["file"], "mesh file"))
        robot = scene.get("robot")
        if isinstance(robot, dict) and isinstance(robot.get("file"), str):
            named.append((("scene", "robot", "file"), robot["file"], "robot file"))
        issues: list[Issue] = []
        for key_path, relative, what in named:
            where = source_map.locate(key_path)
            try:
                resolve_named(
                    relative,
                    base_dir=_named_in(where, source).parent,
                    root=self.root,
                    allow_outside=self.allow_outside,
                    what=what,
                    location=where,
                    key_path=key_path,
                )
            except SpecError as error:
                issues.extend(error.issues)
        return issues


_NEEDS = {
    "task": "a task needs at least name, scene, goal and skills",
    "skill library": "a skill library needs library and skills",
}


def _named_in(location: Location | None, default: Path) -> Path:
    """The file that wrote a value, so that a name in it resolves relative to that file."""
    return Path(location.file) if location is not None and location.file else default
