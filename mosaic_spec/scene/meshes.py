"""Mesh files Drake cannot read, converted once to OBJ and cached by content.

Drake 1.51 reads OBJ, glTF and VTK meshes only: a URDF whose collision
geometry is STL fails to parse ("MakeConvexHull only applies to .obj, .vtk,
and .gltf meshes", measured with example-robot-data's Panda), and DAE
visuals are not loaded either. :func:`drake_mesh` converts any other format
that trimesh reads (STL, DAE through pycollada, PLY, OFF, ...) to an OBJ file
in the user cache folder, named by the SHA-256 of the source bytes, so a model
is converted once per machine and a changed file gets a new name.
:func:`model_with_drake_meshes` rewrites a URDF, SDF or MJCF model so that
every mesh it names is one Drake reads.

The cache folder is ``$MOSAIC_SPEC_CACHE_DIR``, else ``$XDG_CACHE_HOME/mosaic-spec``,
else ``~/.cache/mosaic-spec``.
"""

from __future__ import annotations

import hashlib
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mosaic_spec.cache import CACHE_ENV, cache_dir, write_atomically
from mosaic_spec.errors import Location, SceneError

__all__ = [
    "CACHE_ENV",
    "DRAKE_MESH_SUFFIXES",
    "cache_dir",
    "drake_mesh",
    "model_with_drake_meshes",
    "write_atomically",
]

DRAKE_MESH_SUFFIXES = (".obj", ".gltf", ".vtk")
"""Mesh formats Drake's geometry reads itself; the others are converted."""

# Bumped when the conversion changes, so that stale cache entries are not reused.
_CONVERTER_VERSION = b"mosaic-spec-obj-1"

UriResolver = Callable[[str], Path]
"""Turns a mesh reference as a model writes it (relative, ``package://``) into a path."""


# The formats worth naming in a message (trimesh reads a few more, such as .dxf and .xyz).
_NAMED_FORMATS = (".stl", ".dae", ".ply", ".off", ".glb", ".3mf")


def _supported_formats() -> str:
    import trimesh

    readable = {f".{s}" for s in trimesh.available_formats()}
    return ", ".join(f for f in _NAMED_FORMATS if f in readable)


def drake_mesh(path: Path, *, location: Location | None = None) -> Path:
    """A mesh file Drake reads: ``path`` itself, or its OBJ conversion from the cache.

    Args:
        path: An existing mesh file.
        location: Where the spec or model names it, for errors.

    Returns:
        ``path`` for OBJ, glTF and VTK; otherwise the cached OBJ of its content.

    Raises:
        SceneError: ``unsupported_mesh`` when trimesh cannot read the file, or reads no
            triangles from it; the message lists the formats it reads.
    """
    if path.suffix.lower() in DRAKE_MESH_SUFFIXES:
        return path
    data = path.read_bytes()
    digest = hashlib.sha256(_CONVERTER_VERSION + data).hexdigest()[:32]
    target = cache_dir() / "meshes" / f"{digest}.obj"
    if target.is_file():
        return target
    import trimesh

    try:
        # force="mesh" flattens a scene (a DAE holds a node tree) into one triangle mesh
        # in the file's own frame, which is what a URDF <mesh> means.
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable or unknown files
        raise SceneError(
            f"mesh '{path}' cannot be read ({type(exc).__name__}: {exc}); give a mesh in one "
            f"of the formats Drake reads ({', '.join(DRAKE_MESH_SUFFIXES)}) or that is "
            f"converted to OBJ ({_supported_formats()})",
            code="unsupported_mesh", location=location) from exc
    faces = getattr(mesh, "faces", None)
    if faces is None or len(faces) == 0:
        raise SceneError(
            f"mesh '{path}' holds no triangles; give a triangle mesh that Drake reads "
            f"({', '.join(DRAKE_MESH_SUFFIXES)}) or that is converted to OBJ "
            f"({_supported_formats()})",
            code="unsupported_mesh", location=location)
    from trimesh.exchange.obj import export_obj

    triangles: Any = mesh  # trimesh.load types it as any Geometry; force="mesh" made a Trimesh
    write_atomically(target, export_obj(triangles).encode())
    return target


# Which attribute or text of which element names a mesh file, per model format.
def _mesh_references(root: ET.Element, fmt: str) -> list[tuple[ET.Element, str | None]]:
    """(element, attribute) pairs naming mesh files; attribute None means the element text."""
    if fmt == "urdf":
        return [(e, "filename") for e in root.iter("mesh") if e.get("filename")]
    if fmt == "sdf":
        return [(e, None) for m in root.iter("mesh") for e in m.iter("uri") if e.text]
    return [(e, "file") for e in root.iter("mesh") if e.get("file")]


def _mjcf_mesh_dir(root: ET.Element) -> str:
    compiler = root.find("compiler")
    if compiler is None:
        return ""
    return compiler.get("meshdir") or compiler.get("assetdir") or ""


def model_with_drake_meshes(model: Path, resolve: UriResolver, *,
                            location: Location | None = None) -> Path:
    """The model file itself, or a copy in the cache whose meshes are all ones Drake reads.

    Every mesh the model names is resolved with ``resolve`` (so that ``package://`` works);
    when all are OBJ, glTF or VTK the original file is returned unchanged, so that Drake's
    own messages name the user's file. Otherwise each unsupported mesh is converted
    (:func:`drake_mesh`) and the copy names every mesh by its absolute path.

    Args:
        model: A URDF (``.urdf``), SDF (``.sdf``) or MJCF (``.xml``) file.
        resolve: Resolves a mesh reference relative to the model file.
        location: Where the spec names the model, for errors.

    Raises:
        SceneError: ``unsupported_mesh`` for a mesh that cannot be converted;
            ``robot_model_rejected`` for a model that is not well-formed XML.
    """
    fmt = {".urdf": "urdf", ".sdf": "sdf"}.get(model.suffix.lower(), "mjcf")
    source = model.read_bytes()
    try:
        root = ET.fromstring(source)
    except ET.ParseError as exc:
        raise SceneError(f"{model}: the model is not well-formed XML: {exc}",
                         code="robot_model_rejected", location=location) from exc
    references = _mesh_references(root, fmt)
    prefix = _mjcf_mesh_dir(root) if fmt == "mjcf" else ""

    def name_of(element: ET.Element, attribute: str | None) -> str:
        raw = (element.get(attribute) if attribute else element.text) or ""
        raw = raw.strip()
        if fmt == "mjcf" and prefix and "://" not in raw and not raw.startswith("/"):
            raw = f"{prefix.rstrip('/')}/{raw}"
        return raw

    # Every name is resolved, also when the file goes to Drake unchanged: the resolver is
    # where a name that leaves its package or the library root is refused.
    paths = [resolve(name_of(e, a)) for e, a in references]
    if all(Path(name_of(e, a)).suffix.lower() in DRAKE_MESH_SUFFIXES for e, a in references):
        return model
    for (element, attribute), path in zip(references, paths, strict=True):
        raw = name_of(element, attribute)
        if not path.is_file():
            raise SceneError(f"{model}: mesh '{raw}' not found (looked for {path})",
                             code="file_not_found", location=location)
        converted = str(drake_mesh(path, location=location))
        if attribute is None:
            element.text = converted
        else:
            element.set(attribute, converted)
    if fmt == "mjcf":
        compiler = root.find("compiler")
        if compiler is not None:
            compiler.attrib.pop("meshdir", None)
    text = ET.tostring(root, encoding="unicode").encode()
    digest = hashlib.sha256(_CONVERTER_VERSION + str(model).encode() + text).hexdigest()[:32]
    # The copy keeps the original file name, so that Drake names the model instance as it
    # would have named the original (a URDF's instance is its robot name; an SDF's its model).
    target = cache_dir() / "models" / digest / model.name
    if not target.is_file():
        write_atomically(target, text)
    return target
