"""Measuring a robot in a plant of its own: the reach of its tcp and its closed jaws' shape."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import (
    Box,
    Capsule,
    CollisionFilterDeclaration,
    Convex,
    Cylinder,
    GeometrySet,
    Mesh,
    SceneGraph,
    Sphere,
)
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, Joint, ModelInstanceIndex
from pydrake.systems.framework import Context

from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene.robots import JawGeometry

__all__ = ["filter_self_collisions", "hand_extent", "jaw_geometry", "reach_of", "shape_points"]

# Enough samples that the farthest one is within a few mm of the true reach of a 6-7 DOF
# arm (the maximum of |p| over the joint box is approached from below as samples grow).
_REACH_SAMPLES = 512


def reach_of(plant: MultibodyPlant, context: Context, arm: list[Joint], tcp_frame: str,
             instance: ModelInstanceIndex) -> float:
    """The farthest distance of the tcp from the first arm joint's frame over random joints.

    Joint ranges wider than one turn are cut to one turn (a revolute joint repeats itself).
    The draw is seeded, so the same model gives the same reach.
    """
    rng = np.random.default_rng(0)
    frame = plant.GetFrameByName(tcp_frame, instance)
    origin = arm[0].frame_on_child()
    q = plant.GetPositions(context).copy()
    lo = np.array([max(j.position_lower_limits()[0], -np.pi) for j in arm])
    hi = np.array([min(j.position_upper_limits()[0], np.pi) for j in arm])
    best = 0.0
    for _ in range(_REACH_SAMPLES):
        for joint, value in zip(arm, rng.uniform(lo, hi), strict=True):
            q[joint.position_start()] = value
        plant.SetPositions(context, q)
        p = frame.CalcPose(context, origin).translation()
        best = max(best, float(np.linalg.norm(p)))
    return best


def shape_points(shape: object, inspector: object, gid: object) -> FloatArray | None:
    """Points whose convex hull bounds a shape, in the geometry's frame; None if unknown."""
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    if isinstance(shape, Box):
        return corners * (0.5 * np.asarray(shape.size()))
    if isinstance(shape, Sphere):
        return np.vstack([np.eye(3), -np.eye(3)]) * shape.radius()
    if isinstance(shape, Cylinder | Capsule):
        r, half = shape.radius(), 0.5 * shape.length()
        if isinstance(shape, Capsule):
            half += r
        return corners * np.array([r, r, half])
    if isinstance(shape, Convex | Mesh):
        hull = inspector.GetConvexHull(gid)  # type: ignore[attr-defined]
        return np.array([hull.vertex(i) for i in range(hull.num_vertices())])
    return None


def jaw_geometry(plant: MultibodyPlant, scene_graph: SceneGraph, context: Context,
                 instance: ModelInstanceIndex, tcp_frame: str,
                 jaw_joints: list[str]) -> JawGeometry:
    """The closed jaws' collision geometry in the tool frame (jaw joints at 0)."""
    q = plant.GetPositions(context).copy()
    for name in jaw_joints:
        q[plant.GetJointByName(name, instance).position_start()] = 0.0
    plant.SetPositions(context, q)
    inspector = scene_graph.model_inspector()
    X_TW = plant.GetFrameByName(tcp_frame, instance).CalcPoseInWorld(context).inverse()
    points = []
    for name in jaw_joints:
        body = plant.GetJointByName(name, instance).child_body()
        X_TB = X_TW @ plant.EvalBodyPoseInWorld(context, body)
        for gid in plant.GetCollisionGeometriesForBody(body):
            local = shape_points(inspector.GetShape(gid), inspector, gid)
            if local is None:
                continue
            X_TG = X_TB @ inspector.GetPoseInFrame(gid)
            points.extend(X_TG.multiply(local.T).T)
    if not points:
        return JawGeometry(0.0, 0.0, 0.0, 0.0)
    pts = np.array(points)
    return JawGeometry(tip_m=float(pts[:, 2].max()),
                       length_m=float(pts[:, 2].max() - pts[:, 2].min()),
                       half_width_m=float(np.abs(pts[:, 0]).max()),
                       half_thickness_m=float(np.abs(pts[:, 1]).max()))


def hand_extent(plant: MultibodyPlant, scene_graph: SceneGraph, context: Context,
                instance: ModelInstanceIndex, tcp_frame: str, jaw_joints: list[str]
                ) -> tuple[float, float]:
    """How far the hand (the tcp's body and the jaw bodies, jaws closed) reaches from the
    tool axis: its radius about tool z, and its half extent along tool x (metres)."""
    inspector = scene_graph.model_inspector()
    frame = plant.GetFrameByName(tcp_frame, instance)
    X_TW = frame.CalcPoseInWorld(context).inverse()
    bodies = {frame.body().index(): frame.body()}
    for name in jaw_joints:
        body = plant.GetJointByName(name, instance).child_body()
        bodies[body.index()] = body
    points = []
    for body in bodies.values():
        X_TB = X_TW @ plant.EvalBodyPoseInWorld(context, body)
        for gid in plant.GetCollisionGeometriesForBody(body):
            local = shape_points(inspector.GetShape(gid), inspector, gid)
            if local is not None:
                points.extend((X_TB @ inspector.GetPoseInFrame(gid)).multiply(local.T).T)
    if not points:
        return 0.0, 0.0
    pts = np.array(points)
    return float(np.linalg.norm(pts[:, :2], axis=1).max()), float(np.abs(pts[:, 0]).max())


def filter_self_collisions(plant: MultibodyPlant, scene_graph: SceneGraph,
                           instance: ModelInstanceIndex, within_joints: int) -> None:
    """Ignore collisions between robot bodies at most ``within_joints`` joints apart.

    Distances count the moving joints on the tree path between two bodies; welded bodies
    are zero apart. Drake itself ignores bodies joined by one joint, so ``1`` adds nothing.
    """
    if within_joints <= 1:
        return
    neighbours: dict[int, list[tuple[int, int]]] = {}
    for j in plant.GetJointIndices(instance):
        joint = plant.get_joint(j)
        a, b = int(joint.parent_body().index()), int(joint.child_body().index())
        cost = 1 if joint.num_velocities() > 0 else 0
        neighbours.setdefault(a, []).append((b, cost))
        neighbours.setdefault(b, []).append((a, cost))
    bodies = [int(b) for b in plant.GetBodyIndices(instance)]
    manager = scene_graph.collision_filter_manager()
    for start in bodies:
        # Breadth-first over joint counts (0-1 weights: welds cost nothing).
        best = {start: 0}
        frontier = [start]
        while frontier:
            nxt = []
            for body in frontier:
                for other, cost in neighbours.get(body, []):
                    d = best[body] + cost
                    if d <= within_joints and d < best.get(other, within_joints + 1):
                        best[other] = d
                        nxt.append(other)
            frontier = nxt
        near = [b for b in best if b > start and b in bodies]
        mine = plant.GetCollisionGeometriesForBody(plant.get_body(BodyIndex(start)))
        if not mine:
            continue
        others = [g for b in near for g in plant.GetCollisionGeometriesForBody(
            plant.get_body(BodyIndex(b)))]
        if others:
            manager.Apply(CollisionFilterDeclaration().ExcludeBetween(
                GeometrySet(mine), GeometrySet(others)))
