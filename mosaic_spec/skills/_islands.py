"""Where islands may be: edge cells for Pick weighted by the geometry, and cleared spots.

Pick's islands are drawn from cells along the table edges, each weighted by

* reach: whether the robot has an IK solution for the pre-grasp there at all
  (kinematics only; the skill's own IK then adds the collision constraints);
* free space: 0 when a fixture (a rail) or an object marked ``movable: false``
  overlaps the plate's footprint at the island, or the gripper's corridor beyond
  the edge. A *movable* object in the way does not remove the cell: the island
  is proposed with that object moved clear (:func:`clear_blockers`), so a plan
  that reaches it has to move the object first, by Rearrange;
* the goal: ``exp(-d / goal_distance_scale_m)``, with ``d`` the plate's distance to
  the region the goal puts it in, so that islands on the goal's side come first.

The cells are computed once per skill (about 1 s of IK on this machine).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from mosaic_spec.geometry import FloatArray
from mosaic_spec.sdk import SkillContext
from mosaic_spec.spec.free_space import (
    Footprint,
    blocking,
    footprints_on,
    free_spot,
    path_blocker,
    plan_radius,
)
from mosaic_spec.spec.skill_refs import goal_regions
from mosaic_spec.spec.task_geometry import TopFace
from mosaic_spec.state import WorldState

__all__ = ["EdgeCell", "EdgeIslands", "clear_blockers", "edge_frame", "extent"]

NORMALS: dict[str, FloatArray] = {
    "+x": np.array([1.0, 0, 0]), "-x": np.array([-1.0, 0, 0]),
    "+y": np.array([0, 1.0, 0]), "-y": np.array([0, -1.0, 0]),
}
# Length of one cell along an edge: the plate moves 5 cm per cell, small against its
# 24 cm diameter, so the weight within a cell hardly changes.
_CELL_M = 0.05


def edge_frame(face: TopFace, edge: str) -> tuple[int, float, FloatArray]:
    """The axis an edge is normal to (0 for x), its coordinate there, and its outward normal."""
    axis = 0 if edge[1] == "x" else 1
    return axis, float(face.hi[axis] if edge[0] == "+" else face.lo[axis]), NORMALS[edge]


def extent(face: TopFace, edge: str) -> tuple[float, float]:
    """The face's extent along an edge (y for the x edges, x for the y edges), metres."""
    along = 1 - edge_frame(face, edge)[0]
    return float(face.lo[along]), float(face.hi[along])


def island_xy(face: TopFace, edge: str, along: float, overhang: float, radius: float
              ) -> FloatArray:
    """Centre of a plate of ``radius`` that overhangs ``edge`` by ``overhang`` at ``along``."""
    axis, coord, n = edge_frame(face, edge)
    xy = np.zeros(2)
    xy[axis] = coord + n[axis] * (overhang - radius)
    xy[1 - axis] = along
    return xy


def grasp_pose(face: TopFace, edge: str, centre: FloatArray, pad_outside_m: float
               ) -> RigidTransform:
    """Tool pose pinching the rim across ``edge``: pads just beyond it, at the plate's height,
    tool z pointing into the table and tool y up (the jaw axis vertical)."""
    axis, coord, n = edge_frame(face, edge)
    point = np.array(centre, dtype=float)
    point[axis] = coord + n[axis] * pad_outside_m
    z_T, y_T = -n, np.array([0.0, 0.0, 1.0])
    return RigidTransform(RotationMatrix(np.column_stack([np.cross(y_T, z_T), y_T, z_T])),
                          point)


@dataclass(frozen=True)
class EdgeCell:
    """One stretch of one edge, and how likely an island is drawn there.

    Attributes:
        edge: Index into the skill's ``edges``.
        lo: Start of the stretch along the edge, metres.
        hi: Its end.
        weight: Relative probability (0: never drawn).
        why: Why the weight is 0, if it is.
    """

    edge: int
    lo: float
    hi: float
    weight: float
    why: str = ""


@dataclass
class EdgeIslands:
    """Weighted cells of the edges an object may overhang, for one pick skill.

    Attributes:
        context: The scene services.
        obj: The object picked.
        fixture: The table.
        edges: The edges offered, by outward normal.
        along_range_m: Where along the edges islands may be, or None for anywhere.
        overhang_m: Range of overhang.
        radius: The object's radius.
        pad_outside_m: How far the pads stay beyond the edge.
        approach_m: Length of the straight approach.
        clearance_m: Least gap between the island's footprint and anything standing there.
        corridor_m: Half-width of the gripper's corridor beyond the edge.
        goal_scale_m: Length scale of the goal weight.
    """

    context: SkillContext
    obj: str
    fixture: str
    edges: Sequence[str]
    along_range_m: tuple[float, float] | None
    overhang_m: tuple[float, float]
    radius: float
    pad_outside_m: float
    approach_m: float
    clearance_m: float
    corridor_m: float
    goal_scale_m: float
    _cells: list[EdgeCell] | None = None

    @property
    def face(self) -> TopFace:
        """The table's top face."""
        return self.context.geometry.top_faces[self.fixture]

    def along_bounds(self, edge: str) -> tuple[float, float]:
        """Where the plate's centre may be along an edge (resting on the face), metres."""
        lo, hi = extent(self.face, edge)
        lo, hi = lo + self.radius, hi - self.radius
        if self.along_range_m is not None:
            lo, hi = max(lo, self.along_range_m[0]), min(hi, self.along_range_m[1])
        return lo, max(lo, hi)

    def static_footprints(self) -> list[Footprint]:
        """Fixtures and immovable objects standing on the table, where they start."""
        geometry = self.context.geometry
        return [f for f in footprints_on(geometry, self.fixture, geometry.X_WO_start,
                                         exclude=(self.obj,)) if not f.movable]

    def blocker(self, footprints: Sequence[Footprint], edge: str, along: float,
                overhang: float) -> Footprint | None:
        """What overlaps the island's footprint or the gripper's corridor, if anything."""
        xy = island_xy(self.face, edge, along, overhang, self.radius)
        hit = blocking(footprints, xy, self.radius + self.clearance_m)
        if hit is not None:
            return hit
        axis, coord, n = edge_frame(self.face, edge)
        inner = np.array(xy, dtype=float)
        inner[axis] = coord
        outer = inner + n[:2] * (self.pad_outside_m + self.approach_m + self.corridor_m)
        return path_blocker(footprints, inner, outer, self.corridor_m)

    def cells(self) -> list[EdgeCell]:
        """Every cell with its weight (computed on first use)."""
        if self._cells is None:
            self._cells = self._compute()
        return self._cells

    def _goal_weight(self, xy: FloatArray) -> float:
        geometry = self.context.geometry
        names = goal_regions(geometry.task, self.obj)
        if not names or self.goal_scale_m <= 0:
            return 1.0
        box = geometry.regions[names[0]]
        gap = np.maximum(0.0, np.maximum(box.lo[:2] - xy, xy - box.hi[:2]))
        return math.exp(-float(np.linalg.norm(gap)) / self.goal_scale_m)

    def _reachable(self, edge: str, xy: FloatArray) -> bool:
        start = self.context.start_state()
        centre = np.array([*xy, self.face.z + 0.01])
        X = grasp_pose(self.face, edge, centre, self.pad_outside_m)
        n = NORMALS[edge]
        X_pre = RigidTransform(X.rotation(), X.translation() + n * self.approach_m)
        # Kinematic reach only (no clearance): collisions are the skill's own IK's business.
        # Two restarts: a reachable pose solves in ~3 ms, an unreachable one costs 0.25 s per
        # seed.
        answer = self.context.ik(start, X_pre, np.random.default_rng(0), min_distance_m=0.0,
                                 restarts=2)
        return answer.ok

    def _compute(self) -> list[EdgeCell]:
        statics = self.static_footprints()
        mid = 0.5 * (self.overhang_m[0] + self.overhang_m[1])
        cells = []
        for k, edge in enumerate(self.edges):
            lo, hi = self.along_bounds(edge)
            count = max(1, math.ceil((hi - lo) / _CELL_M - 1e-9))
            for i in range(count):
                a, b = lo + i * (hi - lo) / count, lo + (i + 1) * (hi - lo) / count
                centre = 0.5 * (a + b)
                xy = island_xy(self.face, edge, centre, mid, self.radius)
                hit = self.blocker(statics, edge, centre, mid)
                if hit is not None:
                    cells.append(EdgeCell(k, a, b, 0.0, f"'{hit.name}' is in the way"))
                elif not self._reachable(edge, xy):
                    cells.append(EdgeCell(k, a, b, 0.0, "out of reach"))
                else:
                    cells.append(EdgeCell(k, a, b, self._goal_weight(xy)))
        return cells

    def sample(self, rng: np.random.Generator) -> tuple[int, float, float]:
        """An edge index, a position along it and an overhang, drawn by the cells' weights
        (uniformly over every cell when none has weight, so that calls still say why)."""
        cells = self.cells()
        weights = np.array([c.weight for c in cells])
        if weights.sum() <= 0:
            weights = np.ones(len(cells))
        cell = cells[int(rng.choice(len(cells), p=weights / weights.sum()))]
        return (cell.edge, float(rng.uniform(cell.lo, cell.hi)),
                float(rng.uniform(*self.overhang_m)))


def clear_blockers(context: SkillContext, fixture: str, state: WorldState,
                   blockers: Sequence[str], keep_clear: Sequence[Footprint], clearance_m: float,
                   rng: np.random.Generator) -> WorldState | str:
    """``state`` with each movable blocker moved to a free spot of the fixture's face.

    Args:
        context: The scene services.
        fixture: The face the blockers stand on.
        state: The world, with the island's other objects where they belong.
        blockers: The objects to move.
        keep_clear: Footprints the moved objects must stay clear of besides everything in
            ``state`` (a gripper corridor).
        clearance_m: Least gap to anything, metres.
        rng: Draws where the free-space search starts.

    Returns:
        The cleared state, or why there is no room.
    """
    geometry = context.geometry
    face = geometry.top_faces[fixture]
    for name in blockers:
        others = footprints_on(geometry, fixture, state.X_WO, exclude=(name,))
        X = np.array(state.X_WO[name], dtype=float)
        spot = free_spot(face, [*others, *keep_clear], plan_radius(geometry, name) + clearance_m,
                         rng.uniform(size=2))
        if spot is None:
            return f"no free spot on '{fixture}' to move '{name}' out of the way"
        X[:2] = spot
        state = state.with_objects(**{name: X})
    return state
