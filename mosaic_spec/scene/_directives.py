"""A task's ``directives:``: the bodies they add, lifted into the spec as objects and fixtures.

The directives' files are resolved and confined by :mod:`~mosaic_spec.scene._directive_files`.
A body that a directive leaves free (``add_model`` without an ``add_weld``)
becomes an object of the scene, named after its model instance; a body welded
to the world (through any chain of welds) that has collision geometry becomes a
fixture, named the same way. :func:`directive_bodies` finds both and
:func:`lift_directive_bodies` describes each as a spec body, so that goals,
regions (``on: table``), skills and the scene checks treat them like the bodies
of ``scene.objects`` and ``scene.fixtures``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
from pydrake.geometry import Box, Cylinder, SceneGraph, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex, RigidBody

from mosaic_spec.errors import SceneError
from mosaic_spec.scene._directive_files import DirectiveSource
from mosaic_spec.scene._robot_geometry import shape_points
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.models import FixtureSpec, ObjectSpec, Pose

__all__ = ["DirectiveBodies", "DirectiveFixture", "DirectiveObject", "directive_bodies",
           "lift_directive_bodies"]


class DirectiveObject(ObjectSpec):
    """An object of ``scene.objects`` that is a free body of a directive (see
    lift_directive_bodies): the plant has it from the directive, so it is not added twice."""


class DirectiveFixture(FixtureSpec):
    """A fixture of ``scene.fixtures`` that is a welded body of a directive, described by its
    collision geometry; the plant has it from the directive, so it is not added twice."""


@dataclasses.dataclass(frozen=True)
class DirectiveBodies:
    """The bodies a task's directives add, by the name the spec knows them by.

    Attributes:
        free: Bodies no joint attaches: objects.
        welded: Bodies welded to the world with collision geometry: fixtures.
        source: The directives as read, for the positions of their model instances.
    """

    free: Mapping[str, RigidBody]
    welded: Mapping[str, RigidBody]
    source: DirectiveSource


def _welded_to_world(plant: MultibodyPlant) -> set[BodyIndex]:
    """Bodies that a chain of weld joints attaches to the world (before Finalize)."""
    parent_weld: dict[BodyIndex, BodyIndex | None] = {}
    for i in range(plant.num_model_instances()):
        for j in plant.GetJointIndices(ModelInstanceIndex(i)):
            joint = plant.get_joint(j)
            parent_weld[joint.child_body().index()] = (
                joint.parent_body().index() if joint.type_name() == "weld" else None)
    world = plant.world_body().index()
    fixed: set[BodyIndex] = set()
    for body in parent_weld:
        chain, current = [], body
        while current is not None and current != world and current not in fixed:
            chain.append(current)
            current = parent_weld.get(current)
        if current is not None:
            fixed.update(chain)
    return fixed


def _named(plant: MultibodyPlant, bodies: list[RigidBody]) -> dict[str, RigidBody]:
    """Each body named after its model instance, or ``instance::body`` when an instance
    has several."""
    per_instance: dict[ModelInstanceIndex, int] = {}
    for body in bodies:
        per_instance[body.model_instance()] = per_instance.get(body.model_instance(), 0) + 1
    named = {}
    for body in bodies:
        name = plant.GetModelInstanceName(body.model_instance())
        named[name if per_instance[body.model_instance()] == 1 else f"{name}::{body.name()}"] = body
    return named


def directive_bodies(plant: MultibodyPlant, before: set[ModelInstanceIndex],
                     loaded: LoadedTask, source: DirectiveSource) -> DirectiveBodies:
    """The free and the welded bodies of the instances the directives added (before Finalize).

    Raises:
        SceneError: ``name_clash`` when such a name is already an object or a fixture;
            ``moving_joint`` when a directive model has a joint that is neither a weld nor
            a free body's.
    """
    _refuse_moving_joints(plant, before, loaded, source)
    children = {plant.get_joint(j).child_body().index()
                for i in range(plant.num_model_instances())
                for j in plant.GetJointIndices(ModelInstanceIndex(i))}
    fixed = _welded_to_world(plant)
    free: list[RigidBody] = []
    welded: list[RigidBody] = []
    for instance in _added(plant, before):
        for b in plant.GetBodyIndices(instance):
            body = plant.get_body(b)
            if b not in children and b != plant.world_body().index():
                free.append(body)
            elif b in fixed and plant.GetCollisionGeometriesForBody(body):
                welded.append(body)
    found = DirectiveBodies(_named(plant, free), _named(plant, welded), source)
    scene = loaded.task.scene
    for name in (*found.free, *found.welded):
        clash = scene.objects.get(name) or scene.fixtures.get(name)
        if clash is not None and not isinstance(clash, DirectiveObject | DirectiveFixture):
            raise SceneError(f"scene.directives: the body '{name}' a directive adds has "
                             "the name of an object or fixture of scene; rename its model "
                             "instance (add_model: name:)", code="name_clash",
                             location=source.added_at.get(name.partition("::")[0])
                             or loaded.locate(("scene", "directives")))
    return found


_RIGID_OR_FREE = ("weld", "quaternion_floating", "rpy_floating")


def _added(plant: MultibodyPlant, before: set[ModelInstanceIndex]) -> list[ModelInstanceIndex]:
    """The model instances the directives added (those not in the plant ``before``)."""
    return [ModelInstanceIndex(i) for i in range(plant.num_model_instances())
            if ModelInstanceIndex(i) not in before]


def _refuse_moving_joints(plant: MultibodyPlant, before: set[ModelInstanceIndex],
                          loaded: LoadedTask, source: DirectiveSource) -> None:
    """A scene's directive bodies are fixtures (welded) or objects (free): a model with a
    prismatic or revolute joint of its own (a desk whose top slides) is neither, and neither
    the planners' world states nor the robot's command have a place for its position."""
    for instance in _added(plant, before):
        for j in plant.GetJointIndices(instance):
            joint = plant.get_joint(j)
            if joint.type_name() in _RIGID_OR_FREE:
                continue
            model = plant.GetModelInstanceName(instance)
            raise SceneError(
                f"scene.directives: model '{model}' has a {joint.type_name()} joint "
                f"'{joint.name()}' (between '{joint.parent_body().name()}' and "
                f"'{joint.child_body().name()}'); a directive body must be welded (a fixture) "
                "or free (an object), so use a model without moving joints (a copy of this "
                "one with the joint made fixed)",
                code="moving_joint",
                location=source.added_at.get(model) or loaded.locate(("scene", "directives")))


def lift_directive_bodies(plant: MultibodyPlant, scene_graph: SceneGraph,
                          bodies: DirectiveBodies, loaded: LoadedTask) -> LoadedTask:
    """The task with each free directive body in ``scene.objects`` and each welded one in
    ``scene.fixtures`` (the plant finalised).

    Poses are those of the plant's default context, so a ``default_free_body_pose`` with a
    ``base_frame`` and a chain of welds land where Drake puts them. An object carries the
    body's mass and its collision shape when that is one box, cylinder or sphere at the
    body origin; any other shape is described by its bounding box, which is what the
    spec-level geometry (lowest point, footprint) needs. A fixture is its one collision
    shape wherever it sits on the body (a table's top), or else its bounding box. The
    positions of the lifted bodies are those of the directive that adds them, so a scene
    check about one (not at rest, penetrating) points there.
    """
    if not bodies.free and not bodies.welded:
        return loaded
    inspector = scene_graph.model_inspector()
    context = plant.CreateDefaultContext()
    objects = dict(loaded.task.scene.objects)
    fixtures = dict(loaded.task.scene.fixtures)
    for name, body in bodies.free.items():
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        mass = body.default_mass() if body.default_mass() > 0 else 0.3
        objects[name] = DirectiveObject(mass=mass, pose=_pose(X_WB),
                                        **_shape_of(plant, inspector, body))
        _point_at_directive(loaded, ("scene", "objects", name), body, plant, bodies.source)
    for name, body in bodies.welded.items():
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        X_BF, shape = _fixture_shape(plant, inspector, body)
        fixtures[name] = DirectiveFixture(pose=_pose(X_WB.multiply(X_BF)), **shape)
        _point_at_directive(loaded, ("scene", "fixtures", name), body, plant, bodies.source)
    scene = loaded.task.scene.model_copy(update={"objects": objects, "fixtures": fixtures})
    task = loaded.task.model_copy(update={"scene": scene})
    return dataclasses.replace(loaded, task=task)


def _pose(X: RigidTransform) -> Pose:
    q = X.rotation().ToQuaternion().wxyz()
    return Pose(xyz=tuple(X.translation()), quaternion_wxyz=tuple(q / np.linalg.norm(q)))


def _primitive(shape: Any) -> dict[str, Any] | None:
    if isinstance(shape, Box):
        return {"box": tuple(float(s) for s in shape.size())}
    if isinstance(shape, Cylinder):
        return {"cylinder": {"radius": shape.radius(), "length": shape.length()}}
    if isinstance(shape, Sphere):
        return {"sphere": {"radius": shape.radius()}}
    return None


def _fixture_shape(plant: MultibodyPlant, inspector: Any, body: RigidBody
                   ) -> tuple[RigidTransform, dict[str, Any]]:
    """A welded body as one shape and that shape's pose in the body frame."""
    geometries = plant.GetCollisionGeometriesForBody(body)
    if len(geometries) == 1:
        primitive = _primitive(inspector.GetShape(geometries[0]))
        if primitive is not None:
            return inspector.GetPoseInFrame(geometries[0]), primitive
    lo, hi = _bounds(inspector, geometries)
    return RigidTransform(0.5 * (lo + hi)), {
        "box": tuple(float(max(s, 1e-3)) for s in hi - lo)}


def _bounds(inspector: Any, geometries: list[Any]) -> tuple[np.ndarray, np.ndarray]:
    """The body-frame bounding box of some collision geometries (a 1 cm cube when none
    has points)."""
    points = []
    for gid in geometries:
        local = shape_points(inspector.GetShape(gid), inspector, gid)
        if local is not None:
            points.extend(inspector.GetPoseInFrame(gid).multiply(local.T).T)
    if not points:
        return np.full(3, -0.005), np.full(3, 0.005)
    pts = np.array(points)
    return pts.min(axis=0), pts.max(axis=0)


def _shape_of(plant: MultibodyPlant, inspector: Any, body: RigidBody) -> dict[str, Any]:
    """A free body as one shape centred on its origin (a state records the body's pose)."""
    geometries = plant.GetCollisionGeometriesForBody(body)
    if len(geometries) == 1 and inspector.GetPoseInFrame(geometries[0]).IsExactlyIdentity():
        primitive = _primitive(inspector.GetShape(geometries[0]))
        if primitive is not None:
            return primitive
    if not geometries:
        return {"sphere": {"radius": 0.01}}
    lo, hi = _bounds(inspector, geometries)
    half = np.maximum(np.abs(lo), np.abs(hi))
    return {"box": tuple(float(max(2 * h, 1e-3)) for h in half)}


def _point_at_directive(loaded: LoadedTask, key: tuple[str, str, str], body: RigidBody,
                        plant: MultibodyPlant, source: DirectiveSource) -> None:
    """Record the lifted body's positions as those of the directive that adds it.

    The source map's dict is extended in place: every located message goes through the
    loaded task the caller holds, and the body has no other place in the files.
    """
    instance = plant.GetModelInstanceName(body.model_instance())
    where = source.added_at.get(instance)
    values = loaded.source_map.values
    if where is None or not isinstance(values, dict):
        return
    values.setdefault(key, where)
    values.setdefault((*key, "pose"), source.pose_at.get(instance, where))
