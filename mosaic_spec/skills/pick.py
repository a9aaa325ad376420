"""Edge pick (generator): pinch the rim of a flat object that overhangs a table edge.

Physically: the gripper approaches horizontally from beyond the edge, its jaws
open one above and one below the overhanging rim, closes (about 50 N through
the sphere pads), and lifts. A thin plate lying fully on the table cannot be
grasped this way, which is why scenario (a) needs a push first.

Roles: generator. From ``state=None`` it proposes an island: the task's start
with the object moved to overhang a sampled edge, and the pick from there (or
the start itself, if the object already overhangs an edge enough). Islands are
drawn by reach, free space and distance to the goal (``mosaic_spec/skills/_islands.py``).
A fixture or an immovable object in the way rules a stretch of edge out; a
movable object in the way is moved clear in the island, so that a plan that
reaches it must move that object first. From a given state it picks the object
where it lies.

Assumptions: the fixture is a level box; the object is flat (a plate); the
gripper's tool frame has +z along the approach and +y along the jaw axis.

Reasons it returns:
    not_applicable: the object overhangs no edge enough for a pinch, or an island is
        blocked by a fixture or an immovable object, or has no room to clear a movable one.
    ik_failed: no collision-free arm configuration for the pre-grasp, or the straight
        approach or lift breaks off.
    trajopt_failed: no collision-free motion to the pre-grasp.
    collision: the simulated arm touched the table or another object.
    disturbed: an object marked ``movable: false`` moved.
    object_dropped: after the lift the object is not held by both jaws, or it fell.
    target_missed: the object is held but was not lifted clear of the table.
"""

from __future__ import annotations

import numpy as np

from mosaic_spec.sdk import (
    Failure,
    Free,
    Generator,
    Grasp,
    Grip,
    Hold,
    Motion,
    Reason,
    RigidTransform,
    Role,
    SkillContext,
    Step,
    Straight,
    Target,
    Theta,
    ThetaRange,
    ThetaSpace,
    WorldState,
)
from mosaic_spec.skills._islands import (
    NORMALS,
    EdgeIslands,
    clear_blockers,
    edge_frame,
    grasp_pose,
    island_xy,
)
from mosaic_spec.skills.declarations import EdgePickParams
from mosaic_spec.spec.free_space import footprints_on, swept

__all__ = ["EdgePick", "EdgePickParams"]


class EdgePick(Generator[EdgePickParams]):
    """Pinch the rim of a plate that overhangs a table edge, and lift it."""

    def __init__(self, name: str, context: SkillContext, params: EdgePickParams,
                 roles: tuple[Role, ...]) -> None:
        super().__init__(name, context, params, roles)
        p = self.p  # resolved: the object, its fixture and the gripper's geometry are known
        self.obj, self.fixture = p.object, p.fixture
        body = context.geometry.object_body(self.obj)
        self.radius = body.cylinder.radius if body.cylinder is not None else 0.0
        self.islands = EdgeIslands(context, self.obj, self.fixture, p.edges, p.along_range_m,
                                   p.overhang_m, self.radius, p.pad_outside_edge_m,
                                   p.approach_m, p.clearance_m, p.corridor_m,
                                   p.goal_distance_scale_m)
    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Edge index, position along the edge and overhang, weighted by reach, free space
        and distance to the goal."""
        edge, along, overhang = self.islands.sample(rng)
        return {"edge": float(edge), "along_m": along, "overhang_m": overhang}

    def theta_space(self) -> ThetaSpace:
        """The ranges :meth:`sample_theta` draws from."""
        p = self.p
        bounds = [self.islands.along_bounds(e) for e in p.edges]
        return {"edge": ThetaRange(0.0, float(len(p.edges) - 1), integer=True),
                "along_m": ThetaRange(min(b[0] for b in bounds), max(b[1] for b in bounds)),
                "overhang_m": ThetaRange(*p.overhang_m)}

    # -- geometry -------------------------------------------------------------------------

    def island(self, theta: Theta, rng: np.random.Generator | None = None) -> WorldState | str:
        """The task's start with the object overhanging an edge as ``theta`` says, and every
        movable object in the way moved clear; or why there is no such island."""
        p, islands = self.p, self.islands
        edge = p.edges[int(theta["edge"]) % len(p.edges)]
        lo, hi = islands.along_bounds(edge)
        along = float(np.clip(theta["along_m"], lo, hi))
        X = np.array(self.context.start_state().X_WO[self.obj], dtype=float)
        X[:2] = island_xy(islands.face, edge, along, theta["overhang_m"], self.radius)
        X[3:] = [1.0, 0.0, 0.0, 0.0]
        return self._cleared_island(X, edge, along, theta["overhang_m"], rng)

    def _cleared_island(self, X: np.ndarray, edge: str, along: float, overhang: float,
                        rng: np.random.Generator | None) -> WorldState | str:
        """The task's start with the object at ``X`` (overhanging ``edge``) and every movable
        object in the way moved clear; or why there is no such island."""
        p, islands = self.p, self.islands
        start = self.context.start_state()
        geometry = self.context.geometry
        around = footprints_on(geometry, self.fixture, start.X_WO, exclude=(self.obj,))
        in_way: list[str] = []
        while (hit := islands.blocker([f for f in around if f.name not in in_way], edge,
                                      along, overhang)) is not None:
            if not hit.movable:
                return f"the island at {np.round(X[:2], 3).tolist()} is blocked by '{hit.name}'"
            in_way.append(hit.name)
        state = start.with_objects(**{self.obj: X})
        if not in_way:
            return state
        # Keep the moved objects off the object's way from where it starts (and off the room
        # a pusher needs behind it, 15 cm), so that a world cleared like this one admits
        # the push there (the planner pairs cleared worlds with islands by distance); on a
        # table too small for that, only off the island and off where the object starts.
        rng = rng or np.random.default_rng(0)
        route = swept(f"{self.obj}'s way", start.X_WO[self.obj][:2], self.radius + 0.15,
                      X[:2], self.radius)
        here = footprints_on(geometry, self.fixture, {self.obj: X})
        cleared = clear_blockers(self.context, self.fixture, state, in_way, [*here, route],
                                 p.clearance_m, rng)
        if isinstance(cleared, str):
            where = start.X_WO[self.obj][:2]
            was = swept(f"where {self.obj} starts", where, self.radius, where, self.radius)
            cleared = clear_blockers(self.context, self.fixture, state, in_way, [*here, was],
                                     p.clearance_m, rng)
        return cleared

    def _in_the_way(self, state: WorldState, edge: str, overhang: float) -> str | None:
        """What stands in the way of a pick of the object where it lies, in words."""
        axis = edge_frame(self.islands.face, edge)[0]
        around = self.context.footprints(self.fixture, state.X_WO, exclude=(self.obj,))
        hit = self.islands.blocker(around, edge, float(state.position(self.obj)[1 - axis]),
                                   overhang)
        return None if hit is None else (f"'{hit.name}' is in the way of a pick across the "
                                         f"{edge} edge")

    def _best_edge(self, state: WorldState) -> tuple[str, float]:
        face = self.islands.face
        c, r = state.position(self.obj), self.radius
        overhangs = {}
        for e in self.p.edges:
            axis, coord, n = edge_frame(face, e)
            overhangs[e] = r + (c[axis] - coord) * n[axis]
        edge = max(overhangs, key=lambda e: overhangs[e])
        return edge, overhangs[edge]

    def grasp_pose(self, state: WorldState, edge: str) -> RigidTransform:
        """Tool pose pinching the rim across ``edge``: pads just beyond the edge, at mid-height."""
        return grasp_pose(self.islands.face, edge, state.position(self.obj),
                          self.p.pad_outside_edge_m)

    # -- the stages -----------------------------------------------------------------------

    def _start(self, state: WorldState | None, theta: Theta, rng: np.random.Generator
               ) -> tuple[WorldState, str, float] | Failure:
        """Where the pick starts, across which edge and with what overhang: a proposed
        island (``state=None``) or the state given; or why not."""
        p = self.p
        if state is not None:
            edge, overhang = self._best_edge(state)
            hit = self._in_the_way(state, edge, overhang)
            if hit is not None:
                return Failure(Reason.NOT_APPLICABLE, hit, start=state)
            return state, edge, overhang
        start = self.context.start_state()
        edge, overhang = self._best_edge(start)
        if overhang >= p.min_overhang_m:
            # The start itself is the island (the plate is pickable there), with anything
            # movable in the way moved clear.
            axis = edge_frame(self.islands.face, edge)[0]
            island = self._cleared_island(np.array(start.X_WO[self.obj]), edge,
                                          float(start.position(self.obj)[1 - axis]),
                                          overhang, rng)
        else:
            island = self.island(theta, rng)
            edge = p.edges[int(theta["edge"]) % len(p.edges)]
            overhang = theta["overhang_m"]
        if isinstance(island, str):
            return Failure(Reason.NOT_APPLICABLE, island)
        return island, edge, overhang

    def motion(self, start: WorldState | None, target: Target | None, theta: Theta,
               rng: np.random.Generator) -> Motion | Failure:
        """Over the rim beyond the edge, in, close, lift: a table of keyframes."""
        p = self.p
        begun = self._start(start, theta, rng)
        if isinstance(begun, Failure):
            return begun
        state, edge, overhang = begun
        if overhang < p.min_overhang_m:
            return Failure(Reason.NOT_APPLICABLE,
                           f"'{self.obj}' overhangs the {edge} edge of '{self.fixture}' by "
                           f"{overhang * 100:.1f} cm; a rim pinch needs at least "
                           f"{p.min_overhang_m * 100:.0f} cm", start=state)
        X_grasp = self.grasp_pose(state, edge)
        X_pre = RigidTransform(X_grasp.rotation(),
                               X_grasp.translation() + NORMALS[edge] * p.approach_m)
        X_lift = RigidTransform(X_grasp.rotation(),
                                X_grasp.translation() + np.array([0, 0, p.lift_m]))
        # The jaws close on the rim and stop there: the lift is planned with them open.
        steps: list[Step] = [Grip(p.jaw_open_m, 0.3),
                             Free("pre-grasp", X_pre),
                             Straight("approach", X_grasp, speed_m_s=0.08),
                             Hold(0.2),
                             Grasp(0.5),
                             Hold(0.3),
                             Straight("lift", X_lift, speed_m_s=0.1),
                             Hold(0.3)]
        # The first step opens the jaws, so whatever they hold is planned around where it
        # is, not carried.
        return Motion.compose(self.context, state.replace(grasped=None), steps, rng,
                              touching=(self.obj,), island=state)

    def judge(self, start: WorldState, target: Target | None, motion: Motion,
              end: WorldState) -> tuple[Reason, str] | None:
        """Held between the jaws, and lifted at least half the lift clear of the table."""
        if end.grasped != self.obj:
            return (Reason.OBJECT_DROPPED, f"after the lift '{self.obj}' is not between the "
                                           f"jaws (it is at z = {end.position(self.obj)[2]:.3f} m)")
        geometry = self.context.geometry
        top = geometry.top_faces[self.fixture].z
        bottom = geometry.lowest_z(self.obj, end.X_WO[self.obj])
        if bottom < top + 0.5 * self.p.lift_m:
            return (Reason.TARGET_MISSED, f"'{self.obj}' is held but only "
                                          f"{100 * (bottom - top):.1f} cm above '{self.fixture}'")
        return None
