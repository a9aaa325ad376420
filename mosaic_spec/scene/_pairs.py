"""Contact pairs that cannot happen, filtered before the first step.

Drake already leaves out the pairs of one welded group (fixtures, which all hang on the
world body, against each other; a sleeping object against them) and of bodies joined by
one joint. What is left that cannot happen is found here, with bounds that hold for every
joint value within the limits, so that no contact the robot could make is lost:

* **A robot link against a fixture it cannot reach.** Every point of a link stays within
  a radius of the first moving joint's origin (which is fixed in the world): the sum of
  the distances between the joint origins up the chain, plus the link's own extent from
  its joint (a prismatic joint adds its travel). A fixture geometry farther than that from
  the origin, by :data:`MARGIN_M`, is never touched.

Robot self-pairs are left as they are (Drake filters the pairs one joint apart, and a
description's ``ignore_collisions_within_joints`` more). A grid over the joints between two
links at most two revolute joints apart, with a bound on what half a step can change their
distance, was tried: on the UR10e it filtered 6 of the 135 self pairs, two of them among the
eight whose bounding boxes overlap at home (the only ones that cost a narrow-phase test per
step), and took 20 s per robot model; filtering every self pair saved 8 % of the
robot-alone step (docs/performance.md). The pairs that cost are links next to each other,
which no margin filters.

:func:`prune_pairs` applies the filter and says how many geometry pairs it filtered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    CollisionFilterDeclaration,
    GeometryId,
    GeometrySet,
    SceneGraph,
    Sphere,
)
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex, ModelInstanceIndex
from pydrake.systems.framework import Context

from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene._robot_geometry import shape_points

__all__ = ["MARGIN_M", "PrunedPairs", "prune_pairs"]

MARGIN_M = 0.01
"""How far apart (metres) a pair must provably stay to be filtered."""



@dataclass(frozen=True)
class PrunedPairs:
    """How many geometry pairs :func:`prune_pairs` filtered, by kind."""

    robot_fixture: int = 0


@dataclass
class _Reach:
    """Where a body's points can be, whatever the joints: within ``radius`` of ``origin_W``,
    the origin of the first moving joint on its way from the world (fixed in the world)."""

    origin_W: FloatArray
    radius: float


def _points_in_body(plant: MultibodyPlant, scene_graph: SceneGraph, body_index: BodyIndex
                    ) -> list[tuple[FloatArray, float]]:
    """Each collision geometry of a body as points in the body frame that bound it, with an
    extra radius (a sphere is its centre plus its radius; any other shape, the corners of
    its box or its hull's vertices)."""
    inspector = scene_graph.model_inspector()
    out = []
    for gid in plant.GetCollisionGeometriesForBody(plant.get_body(body_index)):
        shape = inspector.GetShape(gid)
        X_BG = inspector.GetPoseInFrame(gid)
        if isinstance(shape, Sphere):
            out.append((np.atleast_2d(X_BG.translation()), shape.radius()))
            continue
        local = shape_points(shape, inspector, gid)
        if local is None:
            return []  # unknown shape: no bound
        out.append((X_BG.multiply(local.T).T, 0.0))
    return out


def _extent(points: list[tuple[FloatArray, float]], p: FloatArray) -> float:
    """The farthest any of ``points`` (with their radii) lies from ``p``."""
    return max((float(np.linalg.norm(P - p, axis=1).max()) + r for P, r in points),
               default=0.0)


def _reaches(plant: MultibodyPlant, scene_graph: SceneGraph, context: Context,
             instance: ModelInstanceIndex) -> dict[BodyIndex, _Reach]:
    """For each robot body below the first moving joint, a world sphere it never leaves."""
    inboard = {plant.get_joint(j).child_body().index(): plant.get_joint(j)
               for j in plant.GetJointIndices(instance)}
    world = plant.world_body().index()
    # (origin of the last moving joint in the body frame, its world anchor, sum so far)
    chain: dict[BodyIndex, tuple[FloatArray, FloatArray, float] | None] = {}

    def visit(b: BodyIndex) -> tuple[FloatArray, FloatArray, float] | None:
        if b in chain:
            return chain[b]
        joint = inboard.get(b)
        result: tuple[FloatArray, FloatArray, float] | None
        if b == world or joint is None:
            result = None  # fixed in the world (or not the robot's): no moving joint yet
        else:
            parent = joint.parent_body().index()
            up = visit(parent) if parent != world else None
            X_PF = joint.frame_on_parent().CalcPoseInBodyFrame(context)
            X_BM = joint.frame_on_child().CalcPoseInBodyFrame(context)
            kind = joint.type_name()
            if kind == "weld":
                if up is None:
                    result = None
                else:
                    o_P, anchor, acc = up
                    X_BP = X_BM @ X_PF.inverse()
                    result = (X_BP.multiply(o_P), anchor, acc)
            elif kind in ("revolute", "prismatic"):
                travel = 0.0
                if kind == "prismatic":
                    lo, hi = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
                    travel = max(abs(lo), abs(hi))
                    if not math.isfinite(travel):
                        return None
                if up is None:
                    X_WP = plant.get_body(parent).EvalPoseInWorld(context)
                    anchor = (X_WP @ X_PF).translation()
                    acc = travel
                else:
                    o_P, anchor, acc = up
                    acc += float(np.linalg.norm(X_PF.translation() - o_P)) + travel
                result = (X_BM.translation(), anchor, acc)
            else:
                result = None
                chain[b] = None
                return None
        chain[b] = result
        return result

    reaches = {}
    for b in plant.GetBodyIndices(instance):
        up = visit(b)
        if up is None or inboard.get(b) is None:
            continue
        points = _points_in_body(plant, scene_graph, b)
        o_B, anchor, acc = up
        reaches[b] = _Reach(np.asarray(anchor), acc + _extent(points, o_B))
    return reaches


def _lower_distance(scene_graph: SceneGraph, gid: GeometryId, X_WG: object,
                    p_W: FloatArray) -> float | None:
    """A lower bound of the distance from a world point to a geometry (to its bounding box in
    its own frame); None for a shape without bounding points."""
    inspector = scene_graph.model_inspector()
    shape = inspector.GetShape(gid)
    p_G = X_WG.inverse().multiply(p_W)  # type: ignore[attr-defined]
    if isinstance(shape, Sphere):
        return float(np.linalg.norm(p_G)) - shape.radius()
    local = shape_points(shape, inspector, gid)
    if local is None:
        return None
    lo, hi = local.min(axis=0), local.max(axis=0)
    return float(np.linalg.norm(np.maximum(0.0, np.maximum(lo - p_G, p_G - hi))))


def _filter_unreachable_fixtures(plant: MultibodyPlant, scene_graph: SceneGraph,
                                 context: Context, reaches: dict[BodyIndex, _Reach],
                                 fixture_geoms: list[GeometryId]) -> int:
    inspector = scene_graph.model_inspector()
    manager = scene_graph.collision_filter_manager()
    count = 0
    poses = {}
    for gid in fixture_geoms:
        frame = inspector.GetFrameId(gid)
        body = plant.GetBodyFromFrameId(frame)
        X_WF = body.EvalPoseInWorld(context) if body is not None else None
        if X_WF is not None:
            poses[gid] = X_WF @ inspector.GetPoseInFrame(gid)
    for b, reach in reaches.items():
        mine = plant.GetCollisionGeometriesForBody(plant.get_body(b))
        if not mine:
            continue
        far = []
        for gid, X_WG in poses.items():
            d = _lower_distance(scene_graph, gid, X_WG, reach.origin_W)
            if d is not None and d > reach.radius + MARGIN_M:
                far.append(gid)
        if far:
            manager.Apply(CollisionFilterDeclaration().ExcludeBetween(GeometrySet(mine),
                                                                      GeometrySet(far)))
            count += len(mine) * len(far)
    return count


def prune_pairs(plant: MultibodyPlant, scene_graph: SceneGraph, instance: ModelInstanceIndex,
                fixture_geoms: list[GeometryId]) -> PrunedPairs:
    """Filter the robot's pairs that cannot happen (module docstring); after Finalize.

    Args:
        plant: The finalised plant.
        scene_graph: Its scene graph.
        instance: The robot's model instance.
        fixture_geoms: The geometries fixed in the world (fixtures).
    """
    context = plant.CreateDefaultContext()
    reaches = _reaches(plant, scene_graph, context, instance)
    fixtures = _filter_unreachable_fixtures(plant, scene_graph, context, reaches, fixture_geoms)
    return PrunedPairs(fixtures)
