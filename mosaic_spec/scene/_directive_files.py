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
import hashlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.scene.meshes import cache_dir, model_with_drake_meshes, write_atomically
from mosaic_spec.spec._packages import PACKAGE_SCHEME, is_package_uri, resolve_in_model
from mosaic_spec.spec._paths import resolve_named
from mosaic_spec.spec._yaml import KeyPath, parse_yaml
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["DirectiveSource", "read_directives"]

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
    """

    text: str
    added_at: dict[str, Location] = field(default_factory=dict)
    pose_at: dict[str, Location] = field(default_factory=dict)


@dataclass(frozen=True)
class _Document:
    """One list of directives: inline in the task, or the ``directives:`` of a file."""

    directives: list[Any]
    locate: Callable[[KeyPath], Location | None]
    resolve: Callable[[str, KeyPath, str], tuple[Path, Path]]
    """(name, key path, what) -> (the file, the folder names written in it must stay in)."""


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
    prefix: KeyPath = ("scene", "directives")
    if isinstance(named, str):
        directives: list[Any] = []
        try:
            path, root = walker.resolve_in_task(named, prefix, "directives file")
            directives = walker.file(path, root, namespace="", chain=())
        except SpecError as error:
            walker.issues.extend(error.issues)
    else:
        document = _Document(list(named), lambda key: loaded.locate((*prefix, *key)),
                             lambda name, key, what: walker.resolve_in_task(
                                 name, (*prefix, *key), what))
        directives = walker.rewrite(document, namespace="", chain=())
    if walker.issues:
        raise SpecError(issues=walker.issues)
    return DirectiveSource(yaml.safe_dump({"directives": directives}), walker.added_at,
                           walker.pose_at)


class _Walker:
    """One walk over a task's directive files; collects every problem it meets."""

    def __init__(self, loaded: LoadedTask) -> None:
        self.loaded = loaded
        self.issues: list[Issue] = []
        self.added_at: dict[str, Location] = {}
        self.pose_at: dict[str, Location] = {}

    # -- names ------------------------------------------------------------------------------

    def resolve_in_task(self, name: str, key_path: KeyPath, what: str) -> tuple[Path, Path]:
        """A file named in the task itself, and the folder its own names must stay in."""
        loaded = self.loaded
        if is_package_uri(name):
            return self._in_package(name, loaded.locate(key_path), key_path, what)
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

    def _resolver(self, file: Path, root: Path, locate: Callable[[KeyPath], Location | None]
                  ) -> Callable[[str, KeyPath, str], tuple[Path, Path]]:
        """How names written in a directives file resolve: beside it, inside ``root``."""
        loaded = self.loaded

        def resolve(name: str, key_path: KeyPath, what: str) -> tuple[Path, Path]:
            location = locate(key_path)
            if is_package_uri(name):
                return self._in_package(name, location, key_path, what)
            relative = name[len("file://"):] if name.startswith("file://") else name
            path = resolve_named(relative, base_dir=file.parent, root=root,
                                 allow_outside=loaded.allow_outside, what=what,
                                 location=location, key_path=key_path)
            return path, root

        return resolve

    # -- documents --------------------------------------------------------------------------

    def file(self, path: Path, root: Path, *, namespace: str,
             chain: tuple[Path, ...]) -> list[Any]:
        """The directives of a ``.dmd.yaml`` file, rewritten (its nested files followed)."""
        data, values, _keys = parse_yaml(path.read_text(encoding="utf-8"), str(path))

        def locate(key_path: Sequence[str | int]) -> Location | None:
            full = ("directives", *key_path)
            for end in range(len(full), -1, -1):
                if full[:end] in values:
                    return values[full[:end]]
            return Location(str(path))

        listed = data.get("directives") if isinstance(data, dict) else None
        if not isinstance(listed, list):
            raise SpecError.single(
                "not_a_directives_file",
                f"{path} is not a Drake model directives file: it needs a top-level "
                "'directives:' list (add_model, add_weld, add_frame, add_directives, ...)",
                Location(str(path), 1, 1))
        document = _Document(listed, locate, self._resolver(path, root, locate))
        return self.rewrite(document, namespace=namespace, chain=(*chain, path))

    def rewrite(self, document: _Document, *, namespace: str,
                chain: tuple[Path, ...]) -> list[Any]:
        """A copy of a list of directives whose files are absolute ``file://`` names."""
        directives = copy.deepcopy(document.directives)
        for i, directive in enumerate(directives):
            for kind in _FILE_KEYS:
                body = directive.get(kind) if isinstance(directive, dict) else None
                if not isinstance(body, dict) or not isinstance(body.get("file"), str):
                    continue
                key_path: KeyPath = (i, kind, "file")
                try:
                    target = self._target(document, body, key_path, namespace, chain)
                except SpecError as error:
                    self.issues.extend(error.issues)
                    continue
                body["file"] = f"file://{target}"
        return directives

    def _target(self, document: _Document, body: dict[str, Any], key_path: KeyPath,
                namespace: str, chain: tuple[Path, ...]) -> Path:
        """The file Drake is to read for one ``add_model`` or ``add_directives``."""
        i, kind = key_path[0], key_path[1]
        what = "directive model file" if kind == "add_model" else "nested directives file"
        path, root = document.resolve(body["file"], key_path, what)
        location = document.locate(key_path)
        if kind == "add_model":
            instance = f"{namespace}{body.get('name', '')}"
            added_at = document.locate((i, kind, "name")) or location
            pose_at = document.locate((i, kind, "default_free_body_pose"))
            if added_at is not None:
                self.added_at[instance] = added_at
            if pose_at is not None and "default_free_body_pose" in body:
                self.pose_at[instance] = pose_at
            return self._model(path, root, location, key_path)
        if path in chain:
            cycle = " -> ".join(p.name for p in (*chain[chain.index(path):], path))
            raise SpecError.single("directives_cycle", f"add_directives includes itself: "
                                   f"{cycle}; remove one of the includes", location, key_path)
        scope = body.get("model_namespace")
        nested = self.file(path, root, namespace=f"{namespace}{scope}::" if scope else namespace,
                           chain=chain)
        return _cached_copy(path, nested)

    def _model(self, model: Path, root: Path, location: Location | None,
               key_path: KeyPath) -> Path:
        """The model file, or a copy whose meshes Drake reads; every mesh name confined."""
        loaded = self.loaded

        def resolve(raw: str) -> Path:
            return resolve_in_model(raw, model=model, packages=loaded.packages, root=root,
                                    allow_outside=loaded.allow_outside, location=location,
                                    key_path=key_path)

        return model_with_drake_meshes(model, resolve, location=location)


def _cached_copy(source: Path, directives: list[Any]) -> Path:
    """A rewritten nested directives file in the cache, named by its content."""
    text = yaml.safe_dump({"directives": directives}).encode()
    digest = hashlib.sha256(str(source).encode() + text).hexdigest()[:32]
    target = cache_dir() / "directives" / digest / source.name
    if not target.is_file():
        write_atomically(target, text)
    return target
