"""Edge pick (generator): pinch the rim of a flat object that overhangs a table edge.

Physically: the gripper approaches horizontally from beyond the edge, its jaws
open one above and one below the overhanging rim, closes (about 50 N through
the sphere pads), and lifts. A thin plate lying fully on the table cannot be
grasped this way, which is why scenario (a) needs a push first.

Roles: generator. From ``state=None`` it proposes an island: the task's start
with the object moved to overhang a sampled edge, and the pick from there (or
the start itself, if the object already overhangs an edge enough). From a
given state it picks the object where it lies.

Assumptions: the fixture is a level box; the object is flat (a plate); the
gripper's tool frame has +z along the approach and +y along the jaw axis.

Reasons it returns:
    not_applicable: the object overhangs no edge enough for a pinch, or an island pose
        collides with another object.
    ik_failed: no collision-free arm configuration for the pre-grasp, or the straight
        approach or lift breaks off.
    trajopt_failed: no collision-free motion to the pre-grasp.
    collision: the simulated arm touched the table or another object.
    object_dropped: after the lift the object is not held by both jaws, or it fell.
    target_missed: the object is held but was not lifted clear of the table.
"""

from __future__ import annotations

import time
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field
from pydrake.math import RigidTransform, RotationMatrix

from mosaic_spec.errors import ConfigError
from mosaic_spec.reasons import Reason
from mosaic_spec.registry import SKILLS
from mosaic_spec.sim.rollout import ContactRules
from mosaic_spec.skills.base import (
    Generator,
    Role,
    SkillParams,
    SkillResult,
    Theta,
    ThetaRange,
    ThetaSpace,
)
from mosaic_spec.skills.command_builder import CommandBuilder
from mosaic_spec.state import WorldState

__all__ = ["EdgePick", "EdgePickParams"]

Edge = Literal["+x", "-x", "+y", "-y"]
_NORMALS: dict[str, np.ndarray] = {
    "+x": np.array([1.0, 0, 0]), "-x": np.array([-1.0, 0, 0]),
    "+y": np.array([0, 1.0, 0]), "-y": np.array([0, -1.0, 0]),
}


class EdgePickParams(SkillParams):
    """Parameters of ``edge_pick``."""

    object: str = "plate"
    """The flat object to pick (a cylinder lying on the fixture)."""
    fixture: str = "table"
    """The box fixture whose edge the object overhangs."""
    edges: list[Edge] = Field(default=["-y", "+y"], min_length=1)
    """Edges an island may use, by outward normal. The defaults are the table's sides,
    which a UR10e beside the table reaches with a horizontal gripper."""
    overhang_m: tuple[float, float] = (0.05, 0.08)
    """Range of overhang for proposed islands, metres. Measured: 7 cm held the plate."""
    min_overhang_m: float = Field(0.04, gt=0)
    """Least overhang a pinch can use: the lower jaw must stay beyond the edge."""
    along_range_m: tuple[float, float] = (0.45, 0.85)
    """Range of the island's position along the edge (x for y-edges, y for x-edges), metres.
    The default is the part of the table's sides where a UR10e on the pedestal reaches the
    rim with a horizontal gripper: pre-grasps beyond x = 0.9 had no IK solution."""
    pad_outside_edge_m: float = Field(0.015, ge=0)
    """How far beyond the edge the pad centres stay, so the lower jaw clears the table."""
    approach_m: float = Field(0.08, gt=0)
    """Length of the straight approach, metres."""
    lift_m: float = Field(0.12, gt=0)
    """Height of the lift, metres (12 cm: the lift the picks were measured with)."""
    jaw_open_m: float = Field(0.025, gt=0)
    """Opening of each jaw from the centre during the approach, metres."""


@SKILLS.register("edge_pick")
class EdgePick(Generator[EdgePickParams]):
    """Pinch the rim of a plate that overhangs a table edge, and lift it."""

    Params: ClassVar[type[SkillParams]] = EdgePickParams
    supported_roles: ClassVar[tuple[Role, ...]] = ("generator",)

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Edge index, position along the edge and overhang."""
        p = self.p
        return {"edge": float(rng.integers(len(p.edges))),
                "along_m": float(rng.uniform(*p.along_range_m)),
                "overhang_m": float(rng.uniform(*p.overhang_m))}

    def theta_space(self) -> ThetaSpace:
        """The ranges :meth:`sample_theta` draws from."""
        p = self.p
        return {"edge": ThetaRange(0.0, float(len(p.edges) - 1), integer=True),
                "along_m": ThetaRange(*p.along_range_m),
                "overhang_m": ThetaRange(*p.overhang_m)}

    # -- geometry -------------------------------------------------------------------------

    def _radius(self) -> float:
        body = self.context.scene.geometry.object_body(self.p.object)
        if body.cylinder is None:
            raise ConfigError(f"edge_pick needs a cylinder object; '{self.p.object}' is "
                              f"a {body.shape_kind}", code="needs_cylinder")
        return body.cylinder.radius

    def island(self, theta: Theta) -> WorldState | str:
        """The task's start with the object overhanging an edge as ``theta`` says, or why not."""
        p, geometry = self.p, self.context.scene.geometry
        face = geometry.top_faces[p.fixture]
        edge = p.edges[int(theta["edge"]) % len(p.edges)]
        n = _NORMALS[edge]
        r = self._radius()
        start = self.context.scene.start_state()
        X = np.array(start.X_WO[p.object], dtype=float)
        axis = 0 if edge[1] == "x" else 1
        edge_coord = face.hi[axis] if edge[0] == "+" else face.lo[axis]
        X[axis] = edge_coord + n[axis] * (theta["overhang_m"] - r)
        X[1 - axis] = theta["along_m"]
        X[3:] = [1.0, 0.0, 0.0, 0.0]
        for other, X_other in start.X_WO.items():
            if other == p.object:
                continue
            gap = float(np.linalg.norm(X_other[:2] - X[:2]))
            if gap < r + 0.08:
                return f"the island pose is {gap:.2f} m from '{other}'"
        return start.with_objects(**{p.object: X})

    def _best_edge(self, state: WorldState) -> tuple[str, float]:
        p, geometry = self.p, self.context.scene.geometry
        face = geometry.top_faces[p.fixture]
        c, r = state.position(p.object), self._radius()
        overhangs = {e: r - ((face.hi if e[0] == "+" else face.lo)[0 if e[1] == "x" else 1]
                             - c[0 if e[1] == "x" else 1]) * (1 if e[0] == "+" else -1)
                     for e in p.edges}
        edge = max(overhangs, key=lambda e: overhangs[e])
        return edge, overhangs[edge]

    def grasp_pose(self, state: WorldState, edge: str) -> RigidTransform:
        """Tool pose pinching the rim across ``edge``: pads just beyond the edge, at mid-height."""
        p, geometry = self.p, self.context.scene.geometry
        face = geometry.top_faces[p.fixture]
        n = _NORMALS[edge]
        axis = 0 if edge[1] == "x" else 1
        c = state.position(p.object)
        point = c.copy()
        edge_coord = face.hi[axis] if edge[0] == "+" else face.lo[axis]
        point[axis] = edge_coord + n[axis] * p.pad_outside_edge_m
        z_T, y_T = -n, np.array([0.0, 0.0, 1.0])
        R_WT = RotationMatrix(np.column_stack([np.cross(y_T, z_T), y_T, z_T]))
        return RigidTransform(R_WT, point)

    # -- the skill ------------------------------------------------------------------------

    def generate(self, state: WorldState | None, theta: Theta,
                 rng: np.random.Generator) -> SkillResult:
        """Pick the object, from a proposed island (``state=None``) or where it lies."""
        t0 = time.perf_counter()
        p = self.p
        if state is None:
            start = self.context.scene.start_state()
            edge, overhang = self._best_edge(start)
            if overhang >= p.min_overhang_m:
                state = start  # the start itself is an island: the plate is pickable there
            else:
                island = self.island(theta)
                if isinstance(island, str):
                    return SkillResult.failure(self.name, Reason.NOT_APPLICABLE, island,
                                               start, theta)
                state = island
                edge = p.edges[int(theta["edge"]) % len(p.edges)]
                overhang = theta["overhang_m"]
        else:
            edge, overhang = self._best_edge(state)
        if overhang < p.min_overhang_m:
            return SkillResult.failure(
                self.name, Reason.NOT_APPLICABLE,
                f"'{p.object}' overhangs the {edge} edge of '{p.fixture}' by "
                f"{overhang * 100:.1f} cm; a rim pinch needs at least "
                f"{p.min_overhang_m * 100:.0f} cm", state, theta)
        motion = self.context.motion
        X_grasp = self.grasp_pose(state, edge)
        n = _NORMALS[edge]
        X_pre = RigidTransform(X_grasp.rotation(), X_grasp.translation() + n * p.approach_m)
        X_lift = RigidTransform(X_grasp.rotation(),
                                X_grasp.translation() + np.array([0, 0, p.lift_m]))
        open_state = state.replace(q_gripper=np.full(len(state.q_gripper), p.jaw_open_m))
        pre = motion.ik(open_state, X_pre, rng)
        if pre.q_arm is None:
            return SkillResult.failure(self.name, Reason.IK_FAILED,
                                       f"pre-grasp: {pre.message}", state, theta,
                                       time.perf_counter() - t0)
        reach = motion.plan(open_state, pre.q_arm)
        if reach.trajectory is None:
            return SkillResult.failure(self.name, Reason.TRAJOPT_FAILED,
                                       f"to the pre-grasp: {reach.message}", state, theta,
                                       time.perf_counter() - t0)
        approach = motion.cartesian(open_state, pre.q_arm, X_grasp, speed_m_s=0.08)
        if approach.trajectory is None:
            return SkillResult.failure(self.name, Reason.IK_FAILED,
                                       f"approach: {approach.message}", state, theta,
                                       time.perf_counter() - t0)
        q_grasp = approach.trajectory.q[-1]
        lift = motion.cartesian(open_state, q_grasp, X_lift, speed_m_s=0.1)
        if lift.trajectory is None:
            return SkillResult.failure(self.name, Reason.IK_FAILED, f"lift: {lift.message}",
                                       state, theta, time.perf_counter() - t0)
        command = (CommandBuilder(state.q_arm, state.q_gripper)
                   .grip(p.jaw_open_m, 0.3)
                   .move(reach.trajectory)
                   .move(approach.trajectory)
                   .hold(0.2)
                   .grip(0.0, 0.5)
                   .hold(0.3)
                   .move(lift.trajectory)
                   .hold(0.3)
                   .build())
        solve_time = time.perf_counter() - t0
        rollout = self.context.sim.run(state, command,
                                       rules=ContactRules(robot_may_touch=(p.object,)))
        if not rollout.ok:
            return SkillResult.rollout_failed(self.name, state, theta, solve_time, rollout,
                                              command)
        end = rollout.end
        if end.grasped != p.object:
            return SkillResult.failure(self.name, Reason.OBJECT_DROPPED,
                                       f"after the lift '{p.object}' is not between the jaws "
                                       f"(it is at z = {end.position(p.object)[2]:.3f} m)",
                                       state, theta, solve_time, rollout, command)
        top = self.context.scene.geometry.top_faces[p.fixture].z
        bottom = self.context.scene.geometry.lowest_z(p.object, end.X_WO[p.object])
        if bottom < top + 0.5 * p.lift_m:
            return SkillResult.failure(self.name, Reason.TARGET_MISSED,
                                       f"'{p.object}' is held but only {100 * (bottom - top):.1f}"
                                       f" cm above '{p.fixture}'", state, theta, solve_time,
                                       rollout, command)
        return SkillResult.success(self.name, state, command, rollout, theta, solve_time)
