"""The files of a task's ``scene.directives``, resolved, confined and rewritten for Drake.

``scene.directives`` is a list of Drake model directives, or the name of a
``.dmd.yaml`` file of them (a mapping with a top-level ``directives:`` list),
relative to the task. Every file a directive names (``add_model``'s model,
``add_directives``' nested file) is ``package://NAME/...`` or a path relative to
the file that names it, and obeys the confinement of every other name of a
spec: a ``package://`` name stays inside its package, any other name inside
the folder the naming file was reached through (its package, or the library
root). Nested files are followed to any depth and a cycle is refused.

Drake reads the result as it would read the user's files: each model file is
named by its absolute ``file://`` path (a copy with converted meshes if it names
meshes Drake cannot read), and each nested file by a rewritten copy in the
cache whose own names are absolute in turn. Nothing else of a directive is
touched, so welds, frames, ``default_joint_positions``, ``model_namespace`` and
``default_free_body_pose`` (``base_frame`` and rotations included) mean what
Drake says they mean.
"""

from __future__ import annotations

import copy
import functools
import hashlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.scene._directive_shape import Locate, check_directives
from mosaic_spec.scene.meshes import cache_dir, model_with_drake_meshes, write_atomically
from mosaic_spec.spec._drake_tags import TaggedMapping
from mosaic_spec.spec._packages import PACKAGE_SCHEME, is_package_uri, resolve_in_model
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec._yaml import KeyPath
from mosaic_spec.spec._yaml_files import read_yaml_file
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["DirectiveSource", "directives_file_issues", "read_directives"]

_FILE_KEYS = ("add_model", "add_directives")
"""The directives that name a file, each under ``file:``."""


@dataclass
class DirectiveSource:
    """A task's directives as Drake reads them, and where each model instance is written.

    Attributes:
        text: One directives document; every file in it an absolute ``file://`` name.
        added_at: Where each model instance is added (its ``add_model: name:``), by its
            scoped name (``ns::crate`` inside ``add_directives`` with ``model_namespace: ns``).
        pose_at: Where each instance's ``default_free_body_pose`` is written, if it is.
        names_at: Where each name is written (models, frames, bodies, joints, namespaces).
    """

    text: str
    added_at: dict[str, Location] = field(default_factory=dict)
    pose_at: dict[str, Location] = field(default_factory=dict)
    names_at: dict[str, Location] = field(default_factory=dict)


@dataclass(frozen=True)
class _FileRef:
    """One ``file:`` of an ``add_model`` or ``add_directives``, and how to rewrite it."""

    kind: str
    name: str
    location: Location | None
    key_path: KeyPath
    replace: Callable[[str], None]
    instance: str = ""
    instance_at: Location | None = None
    pose_at: Location | None = None
    namespace: str | None = None


Resolver = Callable[[str, KeyPath, Location | None, str], tuple[Path, Path]]
"""(name, key path, location, what) -> (the file, the folder names written in it stay in)."""


def _refs(directives: list[Any], locate: Locate, base: KeyPath) -> list[_FileRef]:
    """The file names of a list of directives (plain values, a task's own or a file's), each
    with where it is written; ``base`` is the list's key path (for a task's own list)."""
    refs = []
    for i, directive in enumerate(directives):
        for kind in _FILE_KEYS:
            body = directive.get(kind) if isinstance(directive, dict) else None
            if not isinstance(body, dict) or not isinstance(body.get("file"), str):
                continue  # no file name: the shape check says so
            key = (i, kind)
            refs.append(_FileRef(
                kind, body["file"], locate((*key, "file")), (*base, *key, "file"),
                functools.partial(_set_file, body),
                str(body.get("name", "")), locate((*key, "name")),
                locate((*key, "default_free_body_pose"))
                if "default_free_body_pose" in body else None,
                body.get("model_namespace") if isinstance(body.get("model_namespace"), str)
                else None))
    return refs


class _Dumper(yaml.SafeDumper):
    """Writes a task's inline directives for Drake: a ``TaggedMapping`` with its tag."""


def _represent_tagged(dumper: yaml.SafeDumper, value: TaggedMapping) -> yaml.Node:
    return dumper.represent_mapping(value.tag, dict(value))


_Dumper.add_representer(TaggedMapping, _represent_tagged)


def _set_file(body: dict[str, Any], value: str) -> None:
    body["file"] = value


def read_directives(loaded: LoadedTask) -> DirectiveSource:
    """The task's ``scene.directives`` with every file resolved, for Drake.

    Raises:
        SpecError: ``path_outside_root``, ``file_not_found``, ``unknown_package``,
            ``remote_package``, ``not_a_directives_file`` or ``directives_cycle``, each
            located where the file is named; every such problem of the task at once.
        SceneError: ``unsupported_mesh`` for a mesh of a model that cannot be converted.
    """
    walker = _Walker(loaded)
    named = loaded.task.scene.directives
    text = ""
    if isinstance(named, str):
        try:
            path, root = walker.in_task(named, ("scene", "directives"),
                                        loaded.locate(("scene", "directives")),
                                        "directives file")
            text = walker.file(path, root, namespace="", chain=())
        except SpecError as error:
            walker.issues.extend(error.issues)
    else:
        def locate(path: KeyPath) -> Location | None:
            return loaded.locate(("scene", "directives", *path))

        shape = check_directives(list(named), locate)
        walker.issues.extend(shape.issues)
        walker.names_at.update(shape.names_at)
        directives = copy.deepcopy(list(named))
        walker.rewrite(_refs(directives, locate, ("scene", "directives")), walker.in_task,
                       namespace="", chain=())
        text = _dump({"directives": directives})
    if walker.issues:
        raise SpecError(issues=walker.issues)
    return DirectiveSource(text, walker.added_at, walker.pose_at, walker.names_at)


class _Walker:
    """One walk over a task's directive files; collects every problem it meets."""

    def __init__(self, loaded: LoadedTask) -> None:
        self.loaded = loaded
        self.issues: list[Issue] = []
        self.added_at: dict[str, Location] = {}
        self.pose_at: dict[str, Location] = {}
        self.names_at: dict[str, Location] = {}

    # -- names ------------------------------------------------------------------------------

    def in_task(self, name: str, key_path: KeyPath, location: Location | None,
                what: str) -> tuple[Path, Path]:
        """A file named in the task itself, and the folder its own names must stay in."""
        loaded = self.loaded
        if is_package_uri(name):
            return self._in_package(name, location, key_path, what)
        relative = name[len("file://"):] if name.startswith("file://") else name
        path = loaded.resolve(relative, key_path=key_path, what=what)
        inside = [r for r in loaded.package_roots if path.is_relative_to(r)]
        return path, max(inside, key=lambda r: len(r.parts)) if inside else loaded.root

    def _in_package(self, name: str, location: Location | None, key_path: KeyPath,
                    what: str) -> tuple[Path, Path]:
        packages = self.loaded.packages
        path = packages.resolve(name, what=what, location=location, key_path=key_path)
        folder = packages.folder(name[len(PACKAGE_SCHEME):].partition("/")[0])
        assert folder is not None  # resolve() raised otherwise
        return path, folder

    def _beside(self, file: Path, root: Path) -> Resolver:
        """How names written in a directives file resolve: beside it, inside ``root``."""
        def resolve(name: str, key_path: KeyPath, location: Location | None,
                    what: str) -> tuple[Path, Path]:
            if is_package_uri(name):
                return self._in_package(name, location, key_path, what)
            relative = name[len("file://"):] if name.startswith("file://") else name
            path = resolve_named(relative, base_dir=file.parent, root=root,
                                 allow_outside=self.loaded.allow_outside, what=what,
                                 location=location, key_path=key_path)
            return path, root

        return resolve

    # -- documents --------------------------------------------------------------------------

    def file(self, path: Path, root: Path, *, namespace: str, chain: tuple[Path, ...]) -> str:
        """A ``.dmd.yaml`` file as Drake is to read it: its files absolute, its nested files
        followed; everything else written back as it was read (Drake's tags kept)."""
        data, listed, locate, locate_value = _read_file(path)
        shape = check_directives(listed, locate)
        shape.issues[:0] = _other_keys(data, path, locate)
        # A file included twice (in two namespaces) says each of its problems once.
        self.issues.extend(i for i in shape.issues if i not in self.issues)
        for name, at in shape.names_at.items():  # as written: Drake's errors quote them so
            self.names_at.setdefault(name, at)
        self.rewrite(_refs(listed, locate_value, ("directives",)), self._beside(path, root),
                     namespace=namespace, chain=(*chain, path))
        return _dump(data)

    def rewrite(self, refs: list[_FileRef], resolve: Resolver, *, namespace: str,
                chain: tuple[Path, ...]) -> None:
        """Point every file name of a list of directives at an absolute ``file://`` name."""
        for ref in refs:
            try:
                target = self._target(ref, resolve, namespace, chain)
            except SpecError as error:
                self.issues.extend(error.issues)
                continue
            ref.replace(f"file://{target}")

    def _target(self, ref: _FileRef, resolve: Resolver, namespace: str,
                chain: tuple[Path, ...]) -> Path:
        """The file Drake is to read for one ``add_model`` or ``add_directives``."""
        what = "directive model file" if ref.kind == "add_model" else "nested directives file"
        path, root = resolve(ref.name, ref.key_path, ref.location, what)
        if ref.kind == "add_model":
            instance = f"{namespace}{ref.instance}"
            where = ref.instance_at or ref.location
            if where is not None:
                self.added_at[instance] = where
            if ref.pose_at is not None:
                self.pose_at[instance] = ref.pose_at
            return self._model(path, root, ref.location, ref.key_path)
        if path in chain:
            cycle = " -> ".join(p.name for p in (*chain[chain.index(path):], path))
            raise SpecError.single("directives_cycle", f"add_directives includes itself: "
                                   f"{cycle}; remove one of the includes", ref.location,
                                   ref.key_path)
        scope = f"{namespace}{ref.namespace}::" if ref.namespace else namespace
        return _cached_copy(path, self.file(path, root, namespace=scope, chain=chain))

    def _model(self, model: Path, root: Path, location: Location | None,
               key_path: KeyPath) -> Path:
        """The model file, or a copy whose meshes Drake reads; every mesh name confined."""
        loaded = self.loaded

        def resolve(raw: str) -> Path:
            return resolve_in_model(raw, model=model, packages=loaded.packages, root=root,
                                    allow_outside=loaded.allow_outside, location=location,
                                    key_path=key_path)

        return model_with_drake_meshes(model, resolve, location=location)


def directives_file_issues(path: Path) -> list[Issue]:
    """The shape of one ``.dmd.yaml`` file on its own (``mosaic validate scene.dmd.yaml``)."""
    try:
        data, listed, locate, _ = _read_file(path)
    except SpecError as error:
        return list(error.issues)
    return _other_keys(data, path, locate) + check_directives(listed, locate).issues


def _other_keys(data: dict[str, Any], path: Path, locate: Locate) -> list[Issue]:
    """Top-level keys Drake would refuse: a directives file holds ``directives:`` alone."""
    return [Issue("bad_directive", f"unknown top-level key '{key}' in {path.name}; a Drake "
                  "directives file holds only 'directives:' (define an &anchor inside the "
                  "list)", locate(("..", key)) or Location(str(path)))
            for key in data if key != "directives"]


def _read_file(path: Path) -> tuple[dict[str, Any], list[Any], Locate, Locate]:
    """A directives file read as every spec file is (one reader, one set of caps), its
    ``directives:`` list, and where each path below the list is written: for a message (one
    about a key at the key), and its value.

    Raises:
        SpecError: The file's own YAML problems (syntax, a duplicate key, an alias bomb,
            too large, not UTF-8), or ``not_a_directives_file``: no top-level
            ``directives:`` list.
    """
    read = read_yaml_file(path, what="directives file", tags_below=("directives",))
    listed = read.data.get("directives") if isinstance(read.data, dict) else None
    if not isinstance(listed, list):
        raise SpecError.single(
            "not_a_directives_file",
            f"{path} is not a Drake model directives file: it needs a top-level "
            "'directives:' list (add_model, add_weld, add_frame, add_directives, ...)",
            read.keys.get(("directives",)) or Location(str(path), 1, 1))
    values, keys = read.values, read.keys

    def locate_value(below: KeyPath) -> Location | None:
        full = ("directives", *below)
        for end in range(len(full), -1, -1):
            if full[:end] in values:
                return values[full[:end]]
        return None

    def locate(below: KeyPath) -> Location | None:
        if below[:1] == ("..",):  # a top-level key
            return keys.get(below[1:])
        return keys.get(("directives", *below)) or locate_value(below)

    return read.data, listed, locate, locate_value


def _dump(data: dict[str, Any]) -> str:
    """Directives as Drake reads them; a ``TaggedMapping`` with its tag, keys in order."""
    return str(yaml.dump(data, Dumper=_Dumper, sort_keys=False))


def _cached_copy(source: Path, rewritten: str) -> Path:
    """A rewritten nested directives file in the cache, named by its content."""
    text = rewritten.encode()
    digest = hashlib.sha256(str(source).encode() + text).hexdigest()[:32]
    target = cache_dir() / "directives" / digest / source.name
    if not target.is_file():
        write_atomically(target, text)
    return target
