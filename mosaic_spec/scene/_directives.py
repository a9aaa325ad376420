"""A task's ``directives:``: their files confined and converted, their free bodies found.

Drake's model directives name files as ``package://NAME/...`` or ``file://``
URIs. A task writes them relative to itself (inside the library root), or
``package://NAME/...`` through its ``packages:``; :func:`directive_text`
resolves each under the same confinement as every other path of a spec,
converts any mesh Drake cannot read, and hands Drake absolute ``file://``
URIs. A body that a directive leaves free (``add_model`` without an
``add_weld``) becomes an object of the scene, named after its model instance:
:func:`free_directive_bodies` finds them and :func:`lift_objects` describes
each as a spec object, so goals, skills and the scene checks treat it like
any object of ``scene.objects``.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydrake.geometry import Box, Cylinder, SceneGraph, Sphere
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, RigidBody

from mosaic_spec.errors import Issue, SceneError, SpecError
from mosaic_spec.scene._robot_geometry import shape_points
from mosaic_spec.scene.meshes import model_with_drake_meshes
from mosaic_spec.spec._packages import is_package_uri
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.models import ObjectSpec, Pose

__all__ = ["DirectiveObject", "directive_text", "free_directive_bodies", "lift_objects"]


class DirectiveObject(ObjectSpec):
    """An object of ``scene.objects`` that is a free body of a directive (see lift_objects):
    the plant has it from the directive, so it is not added a second time."""

_FILE_KEYS = {"add_model": "file", "add_directives": "file"}


def _resolve(loaded: LoadedTask, named: str, key_path: tuple[str | int, ...]) -> Path:
    location = loaded.locate(key_path)
    if is_package_uri(named):
        return loaded.packages.resolve(named, what="directive file", location=location,
                                       key_path=key_path)
    # file:///abs is an absolute path by another name: the same confinement applies.
    relative = named[len("file://"):] if named.startswith("file://") else named
    return loaded.resolve(relative, key_path=key_path, what="directive file")


def directive_text(loaded: LoadedTask) -> str:
    """The task's directives as Drake reads them: every file an absolute ``file://`` URI.

    Raises:
        SpecError: ``path_outside_root``, ``file_not_found`` or ``unknown_package``, located
            at the directive's ``file:``.
        SceneError: ``unsupported_mesh`` for a mesh of a directive model that cannot be
            converted.
    """
    directives: list[dict[str, Any]] = copy.deepcopy(list(loaded.task.scene.directives))
    issues: list[Issue] = []
    for i, directive in enumerate(directives):
        for kind, key in _FILE_KEYS.items():
            body = directive.get(kind)
            if not isinstance(body, dict) or not isinstance(body.get(key), str):
                continue
            key_path = ("scene", "directives", i, kind, key)
            try:
                path = _resolve(loaded, body[key], key_path)
            except SpecError as error:
                issues.extend(error.issues)
                continue
            if kind == "add_model":
                path = _model_with_meshes(loaded, path, key_path)
            body[key] = f"file://{path}"
    if issues:
        raise SpecError(issues=issues)
    return yaml.safe_dump({"directives": directives})


def _model_with_meshes(loaded: LoadedTask, model: Path, key_path: tuple[str | int, ...]) -> Path:
    location = loaded.locate(key_path)

    def resolve(raw: str) -> Path:
        if is_package_uri(raw):
            return loaded.packages.resolve(raw, what=f"mesh of {model.name}",
                                           location=location, key_path=key_path)
        raw = raw[len("file://"):] if raw.startswith("file://") else raw
        return (model.parent / raw).resolve()

    return model_with_drake_meshes(model, resolve, location=location)


def free_directive_bodies(plant: MultibodyPlant, before: set[ModelInstanceIndex],
                          loaded: LoadedTask) -> dict[str, RigidBody]:
    """Bodies of the instances the directives added that no joint attaches (before Finalize).

    Each is named after its model instance, or ``instance::body`` when an instance leaves
    several bodies free.

    Raises:
        SceneError: ``name_clash`` when such a name is already an object or a fixture.
    """
    children = {plant.get_joint(j).child_body().index()
                for i in range(plant.num_model_instances())
                for j in plant.GetJointIndices(ModelInstanceIndex(i))}
    found: dict[str, RigidBody] = {}
    for i in range(plant.num_model_instances()):
        instance = ModelInstanceIndex(i)
        if instance in before:
            continue
        free = [plant.get_body(b) for b in plant.GetBodyIndices(instance)
                if b not in children and b != plant.world_body().index()]
        for body in free:
            name = plant.GetModelInstanceName(instance)
            if len(free) > 1:
                name = f"{name}::{body.name()}"
            found[name] = body
    scene = loaded.task.scene
    for name in found:
        clash = scene.objects.get(name)
        if (clash is not None and not isinstance(clash, DirectiveObject)) or \
                name in scene.fixtures:
            raise SceneError(f"scene.directives: the free body '{name}' a directive adds has "
                             "the name of an object or fixture of scene; rename its model "
                             "instance (add_model: name:)", code="name_clash",
                             location=loaded.locate(("scene", "directives")))
    return found


def lift_objects(plant: MultibodyPlant, scene_graph: SceneGraph,
                 bodies: Mapping[str, RigidBody], loaded: LoadedTask) -> LoadedTask:
    """The task with each free directive body added to ``scene.objects``.

    The spec object carries the body's mass, its default pose (the directive's
    ``default_free_body_pose``), and its collision shape when that is one box, cylinder or
    sphere at the body origin; any other shape is described by its bounding box, which is
    what the spec-level geometry (lowest point, footprint) needs. Positions of the lifted
    objects are those of the directive that adds them, so a scene check about one (not at
    rest, penetrating) points there.
    """
    if not bodies:
        return loaded
    inspector = scene_graph.model_inspector()
    objects = dict(loaded.task.scene.objects)
    for name, body in bodies.items():
        X_WB = plant.GetDefaultFloatingBaseBodyPose(body)
        shape_key = _shape_of(plant, inspector, body)
        q = X_WB.rotation().ToQuaternion().wxyz()
        pose = Pose(xyz=tuple(X_WB.translation()), quaternion_wxyz=tuple(q / np.linalg.norm(q)))
        mass = body.default_mass() if body.default_mass() > 0 else 0.3
        objects[name] = DirectiveObject(mass=mass, pose=pose, **shape_key)
        _point_at_directive(loaded, name, plant.GetModelInstanceName(body.model_instance()))
    scene = loaded.task.scene.model_copy(update={"objects": objects})
    task = loaded.task.model_copy(update={"scene": scene})
    return dataclasses.replace(loaded, task=task)


def _shape_of(plant: MultibodyPlant, inspector: Any, body: RigidBody) -> dict[str, Any]:
    geometries = plant.GetCollisionGeometriesForBody(body)
    if len(geometries) == 1 and inspector.GetPoseInFrame(geometries[0]).IsExactlyIdentity():
        shape = inspector.GetShape(geometries[0])
        if isinstance(shape, Box):
            return {"box": tuple(float(s) for s in shape.size())}
        if isinstance(shape, Cylinder):
            return {"cylinder": {"radius": shape.radius(), "length": shape.length()}}
        if isinstance(shape, Sphere):
            return {"sphere": {"radius": shape.radius()}}
    points = []
    for gid in geometries:
        X_BG = inspector.GetPoseInFrame(gid)
        local = shape_points(inspector.GetShape(gid), inspector, gid)
        if local is not None:
            points.extend(X_BG.multiply(local.T).T)
    if not points:
        return {"sphere": {"radius": 0.01}}
    pts = np.array(points)
    half = np.maximum(np.abs(pts.min(axis=0)), np.abs(pts.max(axis=0)))
    return {"box": tuple(float(max(2 * h, 1e-3)) for h in half)}


def _point_at_directive(loaded: LoadedTask, name: str, instance: str) -> None:
    """Record the lifted object's positions as those of the directive that adds it.

    The source map's dict is extended in place: every located message goes through the
    loaded task the caller holds, and the object has no other place in the files.
    """
    values = loaded.source_map.values
    where = pose_where = None
    for i, directive in enumerate(loaded.task.scene.directives):
        add = directive.get("add_model")
        if isinstance(add, dict) and add.get("name") == instance:
            where = loaded.locate(("scene", "directives", i, "add_model", "name"))
            pose_where = loaded.locate(("scene", "directives", i, "add_model",
                                        "default_free_body_pose"))
            break
    if where is None or not isinstance(values, dict):
        return
    values.setdefault(("scene", "objects", name), where)
    values.setdefault(("scene", "objects", name, "pose"), pose_where or where)
