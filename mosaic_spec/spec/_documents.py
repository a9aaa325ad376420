"""Reading one document of a load: the file, its template, its YAML and what it extends.

::

    DocumentReader.document(path)
    ├── read the file as UTF-8 (a BOM is allowed)
    ├── render a .yaml.j2 family in a Jinja2 sandbox (``--set`` variables)
    ├── parse safely, recording where every key and value starts (SourceMap)
    └── extends: base.yaml      deep-merge over the base: mappings merge, lists and scalars replace

:mod:`mosaic_spec.spec.loader` builds tasks and skill libraries from such documents.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec import _paths
from mosaic_spec.spec._describe import describe_value
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec._template import render_template
from mosaic_spec.spec._yaml import KeyPath, parse_yaml
from mosaic_spec.spec._yaml_files import read_text

__all__ = ["EXTENDS", "Document", "DocumentReader", "SourceMap", "merge"]

EXTENDS = "extends"
"""The top-level key that names a base document."""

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


@dataclass
class Document:
    """One parsed (and possibly merged) document and its positions."""

    data: dict[str, Any]
    values: dict[KeyPath, Location]
    keys: dict[KeyPath, Location]

    def source_map(self) -> SourceMap:
        return SourceMap(self.values, self.keys)


def _copy_positions(doc: Document, value: Any, path: KeyPath, out: Document) -> None:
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
    base: Document, base_value: Any, child: Document, child_value: Any, path: KeyPath, out: Document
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


def merge(base: Document, child: Document) -> Document:
    """``child`` over ``base``: mappings merge key by key; lists and scalars replace."""
    out = Document({}, {}, {})
    out.data = _merge_value(base, base.data, child, child.data, (), out)
    return out


class DocumentReader:
    """Reads the documents of one load: the root, the options, and what the files share.

    Args:
        variables: ``--set`` values for templates.
        allow_outside: Let documents name files outside the root.
    """

    def __init__(self, variables: Mapping[str, str], allow_outside: bool) -> None:
        self.variables = dict(variables)
        self.allow_outside = allow_outside
        self.root = Path.cwd()
        self.rendered_any = False
        self.renumbered: set[str] = set()
        self.main_file = ""
        self.package_roots: set[Path] = set()

    def resolve(self, named: str, *, base_dir: Path, what: str, location: Location | None,
                key_path: KeyPath) -> Path:
        """A name written in a document: relative to ``base_dir``, or ``pkg:NAME/path``.

        A ``pkg:`` reference adds its distribution to :attr:`package_roots`, so the names
        written inside the files found there stay confined to that distribution.
        """
        target = resolve_named(named, base_dir=base_dir, root=self.root,
                               allow_outside=self.allow_outside, what=what, location=location,
                               key_path=key_path, package_roots=self.package_roots)
        if _paths.is_pkg_reference(named):
            self.package_roots.add(_paths.distribution_root(named[len(_paths.PKG_SCHEME):]
                                                            .partition("/")[0]))
        return target

    def enter(self, path: Path, root: Path | None, what: str) -> Path:
        """Checks the file a load starts from and settles the root."""
        source = Path(os.path.abspath(path))
        self.main_file = str(source)
        chosen = Path(root).absolute() if root is not None else _paths.find_root(source)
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
            location=Location(str(source)),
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

    def _read(self, path: Path, what: str) -> str:
        return read_text(path, what=f"{what} file")

    def document(self, path: Path, chain: tuple[Path, ...], what: str) -> Document:
        """Reads one file (rendering a template), then merges it over what it extends."""
        file = str(path)
        text = self._read(path, what)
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
        doc = Document(data, values, keys)
        if EXTENDS not in data:
            return doc
        return self._extend(doc, path, chain, what)

    def _show(self, path: Path) -> str:
        return str(path.relative_to(self.root)) if path.is_relative_to(self.root) else str(path)

    def _extend(self, doc: Document, path: Path, chain: tuple[Path, ...],
                what: str) -> Document:
        named = doc.data.pop(EXTENDS)
        where = doc.values.get((EXTENDS,))
        doc.values = {k: v for k, v in doc.values.items() if k[:1] != (EXTENDS,)}
        doc.keys = {k: v for k, v in doc.keys.items() if k[:1] != (EXTENDS,)}
        if not isinstance(named, str):
            raise SpecError.single(
                "wrong_type",
                f"extends: expected the name of a base {what} file (a string), got "
                f"{describe_value(named)}",
                where,
                (EXTENDS,),
            )
        base_path = self.resolve(named, base_dir=path.parent, what=f"base {what}",
                                 location=where, key_path=(EXTENDS,))
        visited = (*chain, path.resolve())
        if base_path in visited:
            loop = [*visited[visited.index(base_path) :], base_path]
            raise SpecError.single(
                "extends_cycle",
                f"extends makes a cycle: {' -> '.join(self._show(p) for p in loop)}; a file "
                "cannot extend itself, directly or through others, so remove one of these "
                "extends",
                where,
                (EXTENDS,),
            )
        base = self.document(base_path, visited, what)
        return merge(base, doc)


_NEEDS = {
    "task": "a task needs at least name, scene, goal and skills",
    "skill library": "a skill library needs library and skills",
}
