"""Spec bodies as Drake bodies: shapes, mass properties, contact properties.

Fixtures and objects share this code; :mod:`mosaic_spec.scene._plant` decides
which body (the world's or a free one) each spec body's geometry goes on.
"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    Capsule,
    Convex,
    Cylinder,
    GeometryId,
    ProximityProperties,
    Shape,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import RigidBody, RotationalInertia, SpatialInertia, UnitInertia

from mosaic_spec.errors import SceneError
from mosaic_spec.scene.meshes import drake_mesh
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.models import Body, ObjectSpec, PhysicsConfig
from mosaic_spec.spec.robots import resolve_in_task

__all__ = ["proximity", "register_body", "shape_of", "spatial_inertia", "support_spheres"]


# Point stiffness of every contact, N/m. Drake's default (1e6) with a 2e-3 step
# kept the resting plate within 0.1 mm once dissipation was lowered.
_POINT_STIFFNESS = 1.0e6


def shape_of(body: Body, source: LoadedTask | None,
             key_path: tuple[str, ...] = ()) -> list[tuple[RigidTransform, Shape]]:
    """The Drake shapes of a spec body, each with its pose in the body frame."""
    if body.box is not None:
        return [(RigidTransform(), Box(*body.box))]
    if body.cylinder is not None:
        return [(RigidTransform(), Cylinder(body.cylinder.radius, body.cylinder.length))]
    if body.sphere is not None:
        return [(RigidTransform(), Sphere(body.sphere.radius))]
    if body.capsule is not None:
        return [(RigidTransform(), Capsule(body.capsule.radius, body.capsule.length))]
    if body.open_box is not None:
        sx, sy, sz = body.open_box.size
        w = body.open_box.wall
        return [
            (RigidTransform([0, 0, w / 2]), Box(sx, sy, w)),
            (RigidTransform([(sx - w) / 2, 0, sz / 2]), Box(w, sy, sz)),
            (RigidTransform([-(sx - w) / 2, 0, sz / 2]), Box(w, sy, sz)),
            (RigidTransform([0, (sy - w) / 2, sz / 2]), Box(sx - 2 * w, w, sz)),
            (RigidTransform([0, -(sy - w) / 2, sz / 2]), Box(sx - 2 * w, w, sz)),
        ]
    assert body.mesh is not None
    if source is None:
        raise SceneError(f"mesh {body.mesh.file!r} needs the task's source to resolve",
                         code="mesh_needs_source")
    mesh_key = (*key_path, "mesh", "file")
    where = source.locate(mesh_key)
    named = body.mesh.file
    path = resolve_in_task(named, packages=source.packages,
                           resolve_relative=lambda: source.resolve(named, key_path=mesh_key),
                           what="mesh file", location=where, key_path=mesh_key)
    # Drake reads OBJ, glTF and VTK only; anything else trimesh reads is converted once.
    return [(RigidTransform(), Convex(str(drake_mesh(path, location=where)), body.mesh.scale))]



def support_spheres(body: Body) -> list[tuple[RigidTransform, Shape]]:
    """Small spheres flush with the rims of a free body's flat faces.

    Point contact between two flat faces yields a single contact point, so a
    plate resting on the table balances on one point and slides off an edge it
    overhangs (measured: 3 cm in 0.2 s at 6 cm overhang). Spheres at the rims
    of the faces give it a stable ring of contacts (0.3 mm in 0.2 s). They are
    flush, not proud: 0.5 mm proud made the resting plate pop and slide 1.7 cm.

    A cylinder gets, per face, an outer ring of 8 at 0.9 of its radius and an inner
    triangle at a quarter of it. The triangle keeps the centre of mass inside the
    support polygon whatever the yaw, as long as the table edge is farther from the
    centre than the triangle (overhangs up to 0.75 of the radius); a ring alone needs
    24 spheres for that at 9 cm overhang of a 12 cm plate (with 8 it fell at 7-10 cm,
    depending on its yaw). Every resting contact costs the contact solver at each step:
    11 spheres on the table instead of 24 cut a resting plate's simulation cost by 60 %
    (measured at a 4 ms step), and 2 s holds at 5, 7, 8 and 9 cm overhang, each at 4 yaws,
    moved the plate by at most 0.1 mm (1.8 mm at 9 cm). With 6 in the ring it fell at 9 cm.
    """
    proud = 0.0
    if body.cylinder is not None:
        r, h = body.cylinder.radius, body.cylinder.length
        ring = [(0.9 * r * np.cos(a), 0.9 * r * np.sin(a))
                for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
        ring += [(0.25 * r * np.cos(a), 0.25 * r * np.sin(a))
                 for a in np.linspace(0, 2 * np.pi, 3, endpoint=False)]
    elif body.box is not None:
        sx, sy, h = body.box
        ring = [(0.45 * sx * i, 0.45 * sy * j) for i in (-1, 1) for j in (-1, 1)]
    else:
        return []
    radius = min(0.004, h / 4)
    z = h / 2 - radius + proud
    return [(RigidTransform([x, y, side * z]), Sphere(radius))
            for x, y in ring for side in (-1, 1)]



def spatial_inertia(obj: ObjectSpec) -> SpatialInertia:
    """Mass properties of a free object: its given inertia, or a solid of its shape."""
    m = obj.mass
    if obj.inertia is not None:
        i = obj.inertia
        rot = RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz)
        return SpatialInertia(m, np.zeros(3), UnitInertia(rot * (1.0 / m)))
    if obj.box is not None:
        return SpatialInertia.SolidBoxWithMass(m, *obj.box)
    if obj.cylinder is not None:
        return SpatialInertia.SolidCylinderWithMass(m, obj.cylinder.radius,
                                                     obj.cylinder.length, [0, 0, 1])
    if obj.sphere is not None:
        return SpatialInertia.SolidSphereWithMass(m, obj.sphere.radius)
    if obj.capsule is not None:
        return SpatialInertia.SolidCapsuleWithMass(m, obj.capsule.radius, obj.capsule.length,
                                                    [0, 0, 1])
    if obj.open_box is not None:
        sx, sy, sz = obj.open_box.size
        return SpatialInertia.SolidBoxWithMass(m, sx, sy, sz)
    # A mesh object: treat as a 10 cm cube of that mass unless inertia is given.
    return SpatialInertia.SolidBoxWithMass(m, 0.1, 0.1, 0.1)



def proximity(friction: float, physics: PhysicsConfig) -> ProximityProperties:
    """Contact properties of a geometry with this friction coefficient."""
    props = ProximityProperties()
    AddContactMaterial(
        dissipation=physics.hunt_crossley_dissipation,
        point_stiffness=_POINT_STIFFNESS,
        friction=CoulombFriction(friction, friction),
        properties=props,
    )
    return props



def register_body(plant: MultibodyPlant, rb: RigidBody, X_BF: RigidTransform, name: str,
                  body: Body, physics: PhysicsConfig, source: LoadedTask | None,
                  owner: dict[GeometryId, str], key_path: tuple[str, ...]) -> None:
    """Register a spec body's collision and visual geometry on ``rb`` at ``X_BF``."""
    for k, (X_FG, shape) in enumerate(shape_of(body, source, key_path)):
        X_BG = X_BF @ X_FG
        geom_name = f"{name}::{k}"
        gid = plant.RegisterCollisionGeometry(rb, X_BG, shape, geom_name,
                                              proximity(body.friction, physics))
        plant.RegisterVisualGeometry(rb, X_BG, shape, geom_name, np.asarray(body.color))
        owner[gid] = name
