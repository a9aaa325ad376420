"""One plant of a scene and its simulator: the free one, or one with some objects asleep.

:class:`Engine` holds what a rollout needs of a plant (the simulator, the body and
geometry tables the monitors read) and commands it; :meth:`Engine.wake` is the sleeping
bodies' wake monitor (:mod:`~mosaic_spec.sim.sleeping`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from pydrake.geometry import GeometryId
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.sim._records import command_polynomial
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from mosaic_spec.sim.sleeping import SleepPlanner

__all__ = ["Engine"]


class Engine:
    """One compiled scene (the free one, or one with some objects asleep) and its simulator."""

    def __init__(self, scene: CompiledScene) -> None:
        self.scene = scene
        self.simulator = Simulator(scene.diagram)
        if scene.plant.time_step() == 0.0:
            from pydrake.systems.analysis import ApplySimulatorConfig, SimulatorConfig

            from mosaic_spec.scene._plant import continuous_physics

            ApplySimulatorConfig(SimulatorConfig(
                integration_scheme="cenic", max_step_size=0.05,
                accuracy=continuous_physics() or 1e-3, use_error_control=True), self.simulator)
        self.scratch = scene.plant.CreateDefaultContext()
        plant = scene.plant
        inst = scene.parts.robot_instance
        self.jaw_bodies = {
            plant.GetJointByName(j, inst).child_body().index() for j in scene.robot.gripper_joints
        }
        self.body_owner: dict[BodyIndex, str] = {
            rb.index(): name for name, rb in scene.parts.object_bodies.items()
        }
        self.asleep = scene.sleeping
        self.asleep_geoms = {g: o for g, o in scene.parts.geometry_owner.items()
                             if o in self.asleep}
        self.object_body = {name: int(rb.index())
                            for name, rb in scene.parts.object_bodies.items()}
        self.awake_objects = tuple(n for n in scene.parts.object_bodies if n not in self.asleep)
        self.body_geoms: dict[int, list[GeometryId]] = {}
        for b in range(plant.num_bodies()):
            geoms = plant.GetCollisionGeometriesForBody(plant.get_body(BodyIndex(b)))
            if geoms:
                self.body_geoms[b] = list(geoms)
        self.sleeper_geoms = {name: self.body_geoms.get(self.object_body[name], [])
                              for name in self.asleep}
        self._moving: tuple[list[int], np.ndarray, np.ndarray] | None = None
        self.sphere_centres = np.zeros((0, 3))

    def moving_bodies(self, planner: SleepPlanner) -> tuple[list[int], np.ndarray, np.ndarray]:
        """The bounding spheres of what is awake: the bodies they are on, each sphere's index
        into them, and its radius (centres in ``sphere_centres``, body frames)."""
        if self._moving is None:
            bodies = [int(b) for b in planner.robot_body]
            centres = [planner.robot_centre]
            radii = [planner.robot_radius]
            for name in self.awake_objects:
                bodies.append(self.object_body[name])
                centres.append(np.zeros((1, 3)))
                radii.append(np.array([planner.radius(name)]))
            slot = sorted(set(bodies))
            self._moving = (slot, np.array([slot.index(b) for b in bodies]),
                            np.concatenate(radii))
            self.sphere_centres = np.vstack(centres)
        return self._moving

    def _gravity_torques(self, arm_qs: np.ndarray, gravity: Engine) -> np.ndarray:
        """Gravity compensation -B^T g(q) in actuator order, one row per arm configuration
        (``gravity``'s plant: the same robot torques in every plant of the scene)."""
        plant, ctx = gravity.scene.plant, gravity.scratch
        q_full = plant.GetPositions(ctx)
        B_T = np.asarray(plant.MakeActuationMatrix()).T
        torques = []
        for q in arm_qs:
            q_full[self.scene.robot_position_indices] = q
            plant.SetPositions(ctx, q_full)
            torques.append(-(B_T @ np.asarray(plant.CalcGravityGeneralizedForces(ctx))))
        return np.array(torques)

    def _feedforward(self, poly: PiecewisePolynomial, duration: float,
                     gravity: Engine) -> PiecewisePolynomial:
        """Gravity compensation along the command, every 20 ms, in straight lines between."""
        times = np.linspace(0.0, duration, max(2, int(duration / 0.02) + 1))
        arm_qs = np.array([poly.value(t).ravel() for t in times])
        return PiecewisePolynomial.FirstOrderHold(times, self._gravity_torques(arm_qs,
                                                                               gravity).T)

    def set_command(self, traj: JointTrajectory, gravity: Engine) -> PiecewisePolynomial:
        """Command ``traj`` (open loop); ``gravity``'s plant computes the feed-forward."""
        scene = self.scene
        t0 = float(traj.t[0])
        knots = traj.shifted(-t0)
        poly = command_polynomial(knots)
        order = scene.actuator_order
        reordered = command_polynomial(JointTrajectory(knots.t, knots.q[:, order], traj.n_arm,
                                                       knots.linear_mask))
        scene.desired_state_source.UpdateTrajectory(reordered)
        scene.feedforward_source.UpdateTrajectory(self._feedforward(poly, knots.duration, gravity))
        return poly

    def set_segment(self, traj: JointTrajectory, t0: float, gravity: Engine) -> None:
        """Command ``traj`` (times relative to its first knot) from absolute time ``t0`` on.

        First-order hold between knots, plus a final knot that holds the end still, so
        that the desired velocity is zero once the segment runs out (a first-order hold
        keeps its last slope beyond its end).
        """
        scene = self.scene
        times = np.append(traj.t - traj.t[0] + t0, t0 + traj.duration + 1e-3)
        knots = np.vstack([traj.q, traj.q[-1]])
        order = scene.actuator_order
        scene.desired_state_source.UpdateTrajectory(
            PiecewisePolynomial.FirstOrderHold(times, knots[:, order].T))
        # Gravity torques at the knots, in straight lines between, as the command moves.
        scene.feedforward_source.UpdateTrajectory(
            PiecewisePolynomial.FirstOrderHold(times, self._gravity_torques(knots, gravity).T))
        # The sources' outputs are cached against time: mark them stale at t0.
        self.simulator.get_mutable_context().SetTime(t0)

    def wake(self, planner: SleepPlanner, results: ContactResults | None,
             start: WorldState, margin_m: float, period_s: float) -> list[str]:
        """Sleepers that something touches, or that something awake will reach within the
        wake margin before the next sample, at the speed it has now.

        Bounding spheres first (the robot's, as the sleep planner has them, and each free
        object's about its origin); a sleeper within reach of one is then measured against
        that body's geometry. A sphere's speed bound is its body's speed plus the body's
        turn rate times the sphere's farthest point from the body origin."""
        engine = self
        woken: set[str] = set()
        if results is not None:
            for i in range(results.num_point_pair_contacts()):
                pair = results.point_pair_contact_info(i).point_pair()
                for gid in (pair.id_A, pair.id_B):
                    if gid in engine.asleep_geoms:
                        woken.add(engine.asleep_geoms[gid])
        scene = engine.scene
        context = engine.simulator.get_context()
        plant, plant_ctx = scene.plant, scene.plant.GetMyContextFromRoot(context)
        poses = plant.get_body_poses_output_port().Eval(plant_ctx)
        velocities = plant.get_body_spatial_velocities_output_port().Eval(plant_ctx)
        slot, k, radius = engine.moving_bodies(planner)  # k: each sphere's body, in slot
        R = np.array([poses[b].rotation().matrix() for b in slot])
        origins = np.array([poses[b].translation() for b in slot])
        V = [velocities[b] for b in slot]
        v = np.linalg.norm(np.array([x.translational() for x in V]), axis=1)
        w = np.linalg.norm(np.array([x.rotational() for x in V]), axis=1)
        local = engine.sphere_centres
        centre = np.einsum("kij,kj->ki", R[k], local) + origins[k]
        speed = v[k] + w[k] * (np.linalg.norm(local, axis=1) + radius)
        reach = margin_m + speed * period_s
        body = np.asarray(slot)[k]
        query = None
        names = sorted(engine.asleep - woken)
        if not names:
            return sorted(woken)
        points = np.array([start.X_WO[n][:3] for n in names])
        sizes = np.array([planner.radius(n) for n in names])
        gaps = (np.linalg.norm(centre[:, None, :] - points[None, :, :], axis=2)
                - radius[:, None] - sizes[None, :])
        close = gaps < reach[:, None]
        for j in np.nonzero(close.any(axis=0))[0]:
            name = names[j]
            near = np.nonzero(close[:, j])[0]
            if query is None:
                query = scene.scene_graph.get_query_output_port().Eval(
                    scene.scene_graph.GetMyContextFromRoot(context))
            for b in sorted({int(body[i]) for i in near}):
                threshold = float(reach[near][body[near] == b].max())
                if self._nearer(query, engine.body_geoms.get(b, ()),
                                engine.sleeper_geoms[name], threshold):
                    woken.add(name)
                    break
        return sorted(woken)

    @staticmethod
    def _nearer(query: object, mine: Sequence[object], theirs: Sequence[object],
                threshold: float) -> bool:
        """Whether any geometry of ``mine`` is within ``threshold`` of one of ``theirs``
        (a pair Drake cannot measure counts as near)."""
        for a in mine:
            for b in theirs:
                try:
                    d = query.ComputeSignedDistancePairClosestPoints(a, b).distance  # type: ignore[attr-defined]
                except RuntimeError:
                    return True
                if d < threshold:
                    return True
        return False
