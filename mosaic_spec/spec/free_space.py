"""Free space on a fixture's top face: what stands on it, and whether a disk or a path is clear.

Skills use these queries before they simulate anything: Pick and Push sample only
edges, targets and contact points whose footprint is clear of fixtures and of the
other objects standing on the table, and Rearrange looks for somewhere to put
an object down. Everything is 2-D in the table plane (metres, world x-y): each
body is its convex footprint, the hull of its bounding points projected down.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from mosaic_spec.geometry import FloatArray, rotation_from_quat
from mosaic_spec.spec.task_geometry import TaskGeometry, TopFace, body_points, pose_vector

__all__ = ["Footprint", "blocking", "footprints_on", "free_spot", "path_blocker",
           "plan_radius", "side_edges", "swept"]


def _hull(points: FloatArray) -> FloatArray:
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain), shape (K, 2)."""
    pts = sorted({(round(float(x), 9), round(float(y), 9)) for x, y in points})
    if len(pts) <= 2:
        return np.array(pts, dtype=float)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def _segment_distances(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance from points ``p`` (N, 2) to the segment ``a``-``b``, shape (N,)."""
    ab = b - a
    denom = float(ab @ ab)
    t = np.zeros(len(p)) if denom < 1e-18 else np.clip((p - a) @ ab / denom, 0.0, 1.0)
    return np.asarray(np.linalg.norm(p - (a + t[:, None] * ab), axis=1))


@dataclass(frozen=True)
class Footprint:
    """A body standing on (or over) a face, as its convex outline in the plane.

    Attributes:
        name: The fixture or object.
        hull: Corners, counter-clockwise, world x-y metres, shape (K, 2).
        is_fixture: Whether it is welded (a rail) rather than a free object.
        movable: Whether a skill may move it on purpose (fixtures never).
    """

    name: str
    hull: FloatArray
    is_fixture: bool
    movable: bool

    def distance(self, xy: FloatArray) -> float:
        """Distance from a point to the outline; 0 inside."""
        xy = np.asarray(xy, dtype=float)
        if self._inside(xy):
            return 0.0
        return float(min(_segment_distances(xy[None, :], a, b)[0] for a, b in self._edges()))

    def segment_distance(self, a: FloatArray, b: FloatArray) -> float:
        """Distance from the segment ``a``-``b`` to the outline; 0 when they meet."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        if self._inside(a) or self._inside(b) or self._crosses(a, b):
            return 0.0
        ends = float(_segment_distances(self.hull, a, b).min())
        sides = min(min(_segment_distances(np.array([a, b]), p, q)) for p, q in self._edges())
        return min(ends, float(sides))

    def _edges(self) -> list[tuple[FloatArray, FloatArray]]:
        h = self.hull
        return [(h[i], h[(i + 1) % len(h)]) for i in range(len(h))]

    def _inside(self, xy: FloatArray) -> bool:
        if len(self.hull) < 3:
            return False
        return all((q[0] - p[0]) * (xy[1] - p[1]) - (q[1] - p[1]) * (xy[0] - p[0]) >= 0
                   for p, q in self._edges())

    def _crosses(self, a: FloatArray, b: FloatArray) -> bool:
        def side(p: FloatArray, q: FloatArray, r: FloatArray) -> float:
            return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

        return any(side(a, b, p) * side(a, b, q) < 0 and side(p, q, a) * side(p, q, b) < 0
                   for p, q in self._edges())


def footprints_on(geometry: TaskGeometry, fixture: str, X_WO: Mapping[str, FloatArray], *,
                  exclude: Collection[str] = (), height_m: float = 0.3) -> list[Footprint]:
    """Everything that rises above a fixture's top face within ``height_m``: fixtures (rails,
    posts, a wall) and the free objects at the poses ``X_WO``.

    Bodies entirely below the face (a pedestal whose top is flush with it, a bin beside the
    table) are left out, and so are the fixture itself and the names in ``exclude``.
    """
    face = geometry.top_faces[fixture]
    task = geometry.task
    out = []
    bodies: list[tuple[str, object, FloatArray, bool]] = [
        (n, task.scene.fixtures[n], X, True) for n, X in geometry.X_WF.items()]
    bodies += [(n, task.scene.objects[n], X, False) for n, X in X_WO.items()
               if n in task.scene.objects]
    for name, body, X, is_fixture in bodies:
        if name == fixture or name in exclude:
            continue
        pts = body_points(body) @ rotation_from_quat(X[3:]).T + X[:3]  # type: ignore[arg-type]
        if pts[:, 2].max() <= face.z + 1e-3 or pts[:, 2].min() >= face.z + height_m:
            continue
        movable = not is_fixture and bool(task.scene.objects[name].movable)
        out.append(Footprint(name, _hull(pts[:, :2]), is_fixture, movable))
    return out


def swept(name: str, a: FloatArray, radius_a: float, b: FloatArray, radius_b: float
          ) -> Footprint:
    """The outline a disk sweeps from ``a`` (radius ``radius_a``) to ``b`` (``radius_b``):
    the hull of the two disks, as a fixture-like footprint named ``name``."""
    angles = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    points = np.vstack([np.asarray(a) + radius_a * ring, np.asarray(b) + radius_b * ring])
    return Footprint(name, _hull(points), True, False)


def plan_radius(geometry: TaskGeometry, name: str) -> float:
    """Radius of an object's footprint about its origin (upright at any yaw), metres."""
    pts = body_points(geometry.object_body(name))
    return float(np.max(np.linalg.norm(pts[:, :2], axis=1)))


def blocking(footprints: Sequence[Footprint], xy: FloatArray, radius: float
             ) -> Footprint | None:
    """The nearest footprint closer than ``radius`` to a point (a disk that overlaps it)."""
    near = [(f.distance(xy), k) for k, f in enumerate(footprints)]
    near = [(d, k) for d, k in near if d < radius]
    return footprints[min(near)[1]] if near else None


def path_blocker(footprints: Sequence[Footprint], a: FloatArray, b: FloatArray,
                 radius: float) -> Footprint | None:
    """The first footprint the disk of ``radius`` swept from ``a`` to ``b`` touches."""
    hits = [(f.segment_distance(a, b), k) for k, f in enumerate(footprints)]
    hits = [(d, k) for d, k in hits if d < radius]
    return footprints[min(hits)[1]] if hits else None


def free_spot(face: TopFace, footprints: Sequence[Footprint], radius: float,
              uv: FloatArray, *, lo: FloatArray | None = None, hi: FloatArray | None = None,
              tries: int = 64, snug: bool = False) -> FloatArray | None:
    """A point where a disk of ``radius`` lies on the face, clear of every footprint.

    The first candidate is at fractions ``uv`` (2,) of the area ``lo``-``hi`` (the face
    shrunk by ``radius`` by default); further candidates follow a fixed low-discrepancy
    sequence from there, so the answer depends only on ``uv`` and the scene. With ``snug``
    the free candidate is then slid into the corner nearest ``uv`` (:func:`_snug`).

    Returns:
        World x-y of the spot, or None when no candidate is free.
    """
    lo = np.maximum(face.lo + radius, lo if lo is not None else -np.inf)
    hi = np.minimum(face.hi - radius, hi if hi is not None else np.inf)
    if np.any(hi < lo):
        return None
    golden = np.array([0.7548776662466927, 0.5698402909980532])  # the R2 sequence's steps
    for k in range(tries):
        frac = (np.asarray(uv, dtype=float) + k * golden) % 1.0
        xy = lo + frac * (hi - lo)
        if blocking(footprints, xy, radius) is None:
            return _snug(np.asarray(xy), footprints, radius, lo, hi, uv) if snug else \
                np.asarray(xy)
    return None


def _snug(xy: FloatArray, footprints: Sequence[Footprint], radius: float, lo: FloatArray,
          hi: FloatArray, uv: FloatArray, step_m: float = 0.005) -> FloatArray:
    """A free spot slid towards the corner of ``lo``-``hi`` nearest ``uv`` (x, then y,
    twice), as far as it stays free: objects put into one region one after another pack
    against its sides and each other, and leave room for the next (bottom-left fill)."""
    towards = np.where(np.asarray(uv, dtype=float) < 0.5, -1.0, 1.0)
    xy = xy.copy()
    for _ in range(2):
        for axis in (0, 1):
            while True:
                moved = xy.copy()
                moved[axis] += towards[axis] * step_m
                if not lo[axis] <= moved[axis] <= hi[axis] or \
                        blocking(footprints, moved, radius) is not None:
                    break
                xy = moved
    return xy


def side_edges(geometry: TaskGeometry, fixture: str) -> list[str]:
    """The two edges of a fixture's top face beside the robot, by outward normal, minus
    first: those whose normals lie across the direction from the robot's base to the
    face's centre, the sides a horizontal gripper reaches from a base beside the near
    edge (``["-y", "+y"]`` in the shipped scenarios, where the base stands on the x axis
    in front of the table; a tie goes to the y edges).

    Args:
        geometry: The task's geometry (the robot's base is read from its spec).
        fixture: A fixture with a top face.
    """
    face = geometry.top_faces[fixture]
    frames = {"world": np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), **geometry.X_WF}
    base = pose_vector(geometry.task.scene.robot.base, frames)[:2]
    towards = 0.5 * (np.asarray(face.lo) + np.asarray(face.hi)) - base
    return ["-x", "+x"] if abs(towards[1]) > abs(towards[0]) else ["-y", "+y"]
