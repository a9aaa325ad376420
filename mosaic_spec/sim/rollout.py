"""The rollout service: simulate a commanded joint trajectory in Drake and judge what happened.

One :class:`Simulation` per compiled scene and process. It owns a Drake
``Simulator`` whose context is reset for every rollout, and it reports
unwanted contact, dropped objects, divergence and wall-time overruns as a
failed :class:`Rollout`, never as an exception.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, cast

import numpy as np
from pydrake.geometry import GeometryId
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.geometry import FloatArray
from mosaic_spec.profiling import phase
from mosaic_spec.reasons import Reason
from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from mosaic_spec.sim.sleeping import SleepPlanner

__all__ = ["ContactRules", "Rollout", "Simulation", "StepFn", "command_polynomial"]

_log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ContactRules:
    """Which contacts a rollout tolerates.

    Attributes:
        robot_may_touch: Objects the robot may touch (the one it pushes or grasps).
        robot_may_touch_fixtures: Fixtures the robot may touch (rarely any).
        force_threshold_n: Contacts with a normal force below this are ignored as grazing.
        objects_must_stay: Objects that must not move more than ``stay_tolerance_m``.
        stay_tolerance_m: Allowed displacement of those objects, metres.
        immovable_tolerance_m: Allowed displacement of every object marked ``movable: false``,
            metres; beyond it the rollout fails as ``disturbed`` whatever the skill or goal.
            1 cm, as for the objects that must stay: objects settle by at most 5 mm on their
            pads at the start (the scene check's rest tolerance).
    """

    robot_may_touch: Collection[str] = ()
    robot_may_touch_fixtures: Collection[str] = ()
    force_threshold_n: float = 2.0
    objects_must_stay: Collection[str] = ()
    stay_tolerance_m: float = 0.01
    immovable_tolerance_m: float = 0.01


@dataclass
class Rollout:
    """What a simulated trajectory did.

    Attributes:
        ok: Whether no monitor fired.
        reason: Why not, if not ok.
        message: Human-readable detail with the numbers (which pair, how much).
        times: Sample times, seconds, shape (M,).
        states: World states at the sample times.
        sim_time_s: Simulated seconds.
        wall_time_s: Wall-clock seconds spent simulating.
        max_contact_force: Peak normal force per contact pair, N.
        command: What was commanded, when the command was assembled during the rollout
            (closed loop); None for :meth:`Simulation.run`, whose command is its input.
        asleep: Objects that slept through the rollout (welded where they lay;
            :mod:`~mosaic_spec.sim.sleeping`).
        woken: Objects woken during earlier runs of the same rollout, in order: each
            woken one made the rollout run again from its start with that body free.
        resimulated_s: Simulated seconds of those earlier runs (their wall time is in
            ``wall_time_s``).
    """

    ok: bool
    reason: Reason | None
    message: str
    times: FloatArray
    states: list[WorldState]
    sim_time_s: float
    wall_time_s: float
    max_contact_force: dict[tuple[str, str], float] = field(default_factory=dict)
    command: JointTrajectory | None = None
    asleep: tuple[str, ...] = ()
    woken: tuple[str, ...] = ()
    resimulated_s: float = 0.0

    @property
    def end(self) -> WorldState:
        """The last sampled state."""
        return self.states[-1]

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall second."""
        return self.sim_time_s / max(self.wall_time_s, 1e-9)


def command_polynomial(traj: JointTrajectory) -> PiecewisePolynomial:
    """Shape-preserving cubic through the knots, with zero end velocities.

    Shape-preserving interpolation does not overshoot during holds (a plain cubic
    spline through repeated knots does), which matters while jaws squeeze a plate.
    """
    if len(traj.t) == 2:
        return PiecewisePolynomial.FirstOrderHold(traj.t, traj.q.T)
    return PiecewisePolynomial.CubicShapePreserving(traj.t, traj.q.T,
                                                    zero_end_point_derivatives=True)


StepFn = Callable[[float, WorldState], JointTrajectory | None]
"""A closed-loop controller: ``(t, state) -> next command segment``, or None to stop."""


@dataclass
class _Log:
    """States recorded during one rollout and the peak force per contact pair."""

    start: WorldState
    times: list[float] = field(default_factory=lambda: [0.0])
    states: list[WorldState] = field(default_factory=list)
    peak: dict[tuple[str, str], float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.states.append(self.start)

    def rollout(self, failure: tuple[Reason, str] | None, wall_time_s: float) -> Rollout:
        reason, message = (None, "") if failure is None else failure
        return Rollout(failure is None, reason, message, np.asarray(self.times), self.states,
                       self.times[-1], wall_time_s, self.peak)


class _Engine:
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


class Simulation:
    """Simulates commanded robot trajectories on a compiled scene.

    Objects that a rollout does not act on sleep unless ``sleeping`` is False: they are
    welded where they lie, in a plant of their own (one per set of sleepers, kept for
    later rollouts), and woken, with the rollout run again, when anything comes near
    them (:mod:`~mosaic_spec.sim.sleeping`).

    Args:
        scene: The compiled scene; its diagram is reused for every rollout.
        sample_period_s: How often monitors run and states are recorded.
        sleeping: Let objects sleep (per rollout, ``run(..., sleeping=...)`` decides).
        wake_margin_m: A sleeper is woken when anything awake comes this close, plus the
            distance it covers in one sample period at its speed then.
        max_plants: Plants with sleepers kept at once (the least recently used goes).
    """

    def __init__(self, scene: CompiledScene, sample_period_s: float = 0.05, *,
                 sleeping: bool = True, wake_margin_m: float = 0.02,
                 max_plants: int = 8) -> None:
        self.scene = scene
        self.sample_period_s = sample_period_s
        self.sleeping = sleeping
        self.wake_margin_m = wake_margin_m
        self.max_plants = max_plants
        self._free = _Engine(scene)
        self._engine = self._free
        self._engines: dict[frozenset[str], _Engine] = {}
        self._floor_z = min((f.z for f in scene.geometry.top_faces.values()), default=0.0) - 0.05
        self._immovable = tuple(n for n, o in scene.loaded.task.scene.objects.items()
                                if not o.movable)
        self._woken: list[str] = []
        self._sleep: SleepPlanner | None = None

    @property
    def _simulator(self) -> Simulator:
        """The simulator of the plant in use (the free one between rollouts)."""
        return self._engine.simulator

    @property
    def sleep_planner(self) -> SleepPlanner:
        """Who may sleep in a rollout (built on first use)."""
        if self._sleep is None:
            from mosaic_spec.sim.sleeping import SleepPlanner

            self._sleep = SleepPlanner(self.scene, self._probe)
        return self._sleep

    def _use(self, asleep: frozenset[str]) -> _Engine:
        """The engine with exactly ``asleep`` asleep, built and kept on first use."""
        if not asleep:
            self._engine = self._free
            return self._free
        engine = self._engines.pop(asleep, None)
        if engine is None:
            with phase("plants"):
                engine = _Engine(self.scene.with_sleeping(asleep))
            while len(self._engines) >= self.max_plants:
                self._engines.pop(next(iter(self._engines)))
        self._engines[asleep] = engine  # most recently used last
        self._engine = engine
        return engine

    # -- commands -------------------------------------------------------------------------

    def _feedforward(self, poly: PiecewisePolynomial, duration: float) -> PiecewisePolynomial:
        """Gravity compensation -B^T g(q_d) along the command, in actuator order."""
        scene, plant, ctx = self._engine.scene, self._free.scene.plant, self._free.scratch
        times = np.linspace(0.0, duration, max(2, int(duration / 0.02) + 1))
        q_full = plant.GetPositions(ctx)
        B = plant.MakeActuationMatrix()
        values = []
        for t in times:
            q_full[scene.robot_position_indices] = poly.value(t).ravel()
            plant.SetPositions(ctx, q_full)
            tau_g = plant.CalcGravityGeneralizedForces(ctx)
            u = -B.T @ tau_g
            values.append(u)
        return PiecewisePolynomial.FirstOrderHold(times, np.array(values).T)

    def _set_command(self, traj: JointTrajectory) -> PiecewisePolynomial:
        scene = self._engine.scene
        t0 = float(traj.t[0])
        knots = JointTrajectory(traj.t - t0, traj.q, traj.n_arm)
        poly = command_polynomial(knots)
        order = scene.actuator_order
        reordered = command_polynomial(JointTrajectory(knots.t, knots.q[:, order], traj.n_arm))
        scene.desired_state_source.UpdateTrajectory(reordered)
        scene.feedforward_source.UpdateTrajectory(self._feedforward(poly, knots.duration))
        return poly

    def _set_segment(self, traj: JointTrajectory, t0: float) -> None:
        """Command ``traj`` (times relative to its first knot) from absolute time ``t0`` on.

        First-order hold between knots, plus a final knot that holds the end still, so
        that the desired velocity is zero once the segment runs out (a first-order hold
        keeps its last slope beyond its end).
        """
        scene = self._engine.scene
        times = np.append(traj.t - traj.t[0] + t0, t0 + traj.duration + 1e-3)
        knots = np.vstack([traj.q, traj.q[-1]])
        order = scene.actuator_order
        scene.desired_state_source.UpdateTrajectory(
            PiecewisePolynomial.FirstOrderHold(times, knots[:, order].T))
        # Gravity torques of the robot's joints: the same in every plant of the scene.
        plant, ctx = self._free.scene.plant, self._free.scratch
        q_full = plant.GetPositions(ctx)
        B_T = np.asarray(plant.MakeActuationMatrix()).T
        torques = []
        for q in knots:
            q_full[scene.robot_position_indices] = q
            plant.SetPositions(ctx, q_full)
            torques.append(-(B_T @ np.asarray(plant.CalcGravityGeneralizedForces(ctx))))
        scene.feedforward_source.UpdateTrajectory(
            PiecewisePolynomial.FirstOrderHold(times, np.array(torques).T))
        # The sources' outputs are cached against time: mark them stale at t0.
        self._simulator.get_mutable_context().SetTime(t0)

    # -- monitors -------------------------------------------------------------------------

    def _scan(self, results: ContactResults) -> tuple[list[tuple[str, str, float]], str | None]:
        """Every contact as (owner, owner, normal force in N), and the held object, in one
        pass over the contact results (two passes were a tenth of a rollout's monitors)."""
        engine = self._engine
        owner = engine.scene.parts.geometry_owner
        jaws, body_owner = engine.jaw_bodies, engine.body_owner
        contacts = []
        touching: dict[str, set[BodyIndex]] = {}
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            pair = info.point_pair()
            force = info.contact_force()
            contacts.append((owner.get(pair.id_A, "?"), owner.get(pair.id_B, "?"),
                             math.sqrt(float(force @ force))))
            a, b = info.bodyA_index(), info.bodyB_index()
            for jaw, other in ((a, b), (b, a)):
                if jaw in jaws and other in body_owner:
                    touching.setdefault(body_owner[other], set()).add(jaw)
        held = next((name for name, touched in touching.items() if touched == jaws), None)
        return contacts, held

    def held_object(self, results: ContactResults) -> str | None:
        """The object touched by every jaw, if any (the definition of 'grasped')."""
        return self._scan(results)[1]

    def _check(self, rules: ContactRules, contacts: list[tuple[str, str, float]],
               state: WorldState, start: WorldState,
               peak: dict[tuple[str, str], float]) -> tuple[Reason, str] | None:
        fixtures = self.scene.loaded.task.scene.fixtures
        for a, b, force in contacts:
            key = (a, b) if a <= b else (b, a)
            peak[key] = max(peak.get(key, 0.0), force)
            if "robot" not in (a, b) or force < rules.force_threshold_n:
                continue
            other = b if a == "robot" else a
            if other == "robot":
                return Reason.COLLISION, f"the robot collided with itself ({force:.1f} N)"
            if other in fixtures and other not in rules.robot_may_touch_fixtures:
                return Reason.COLLISION, f"the robot hit fixture '{other}' with {force:.1f} N"
            if other not in fixtures and other not in rules.robot_may_touch:
                return Reason.COLLISION, f"the robot touched object '{other}' with {force:.1f} N"
        for name in self._immovable:
            moved = float(np.linalg.norm(state.position(name) - start.position(name)))
            if moved > rules.immovable_tolerance_m:
                return (Reason.DISTURBED,
                        f"object '{name}' is movable: false but moved {moved * 1000:.0f} mm "
                        f"(at most {rules.immovable_tolerance_m * 1000:.0f} mm allowed)")
        for name in rules.objects_must_stay:
            moved = float(np.linalg.norm(state.position(name) - start.position(name)))
            if moved > rules.stay_tolerance_m:
                return (Reason.COLLISION,
                        f"object '{name}' was disturbed: it moved {moved * 1000:.0f} mm")
        for name, X in state.X_WO.items():
            if X[2] < self._floor_z:
                return Reason.OBJECT_DROPPED, f"object '{name}' fell to z = {X[2]:.2f} m"
        return None

    def _wake(self, results: ContactResults | None, start: WorldState) -> list[str]:
        """Sleepers that something touches, or that something awake will reach within the
        wake margin before the next sample, at the speed it has now.

        Bounding spheres first (the robot's, as the sleep planner has them, and each free
        object's about its origin); a sleeper within reach of one is then measured against
        that body's geometry. A sphere's speed bound is its body's speed plus the body's
        turn rate times the sphere's farthest point from the body origin."""
        engine = self._engine
        woken: set[str] = set()
        if results is not None:
            for i in range(results.num_point_pair_contacts()):
                pair = results.point_pair_contact_info(i).point_pair()
                for gid in (pair.id_A, pair.id_B):
                    if gid in engine.asleep_geoms:
                        woken.add(engine.asleep_geoms[gid])
        scene, planner = engine.scene, self.sleep_planner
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
        reach = self.wake_margin_m + speed * self.sample_period_s
        body = np.asarray(slot)[k]
        query = None
        for name in sorted(engine.asleep - woken):
            p, r = start.X_WO[name][:3], planner.radius(name)
            gap = np.linalg.norm(centre - p, axis=1) - radius - r
            near = np.nonzero(gap < reach)[0]
            if near.size == 0:
                continue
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

    def _probe(self, start: WorldState, duration_s: float) -> dict[str, float]:
        """The free model from ``start``, the robot held: each object's fastest point speed."""
        saved = self._engine
        self._use(frozenset())
        scene, sim = self.scene, self._free.simulator
        q = np.concatenate([start.q_arm, start.q_gripper])
        self._set_command(JointTrajectory(np.array([0.0, 2 * duration_s]), np.vstack([q, q]),
                                          len(start.q_arm)))
        context = sim.get_mutable_context()
        context.SetTime(0.0)
        scene.write_state(context, start)
        sim.Initialize()
        speeds: dict[str, float] = {}
        try:
            with phase("simulation"):
                sim.AdvanceTo(duration_s)
        except RuntimeError:
            self._engine = saved
            return speeds
        plant, ctx = scene.plant, scene.plant_context(context)
        radius = self.sleep_planner.radius
        for name, rb in scene.parts.object_bodies.items():
            if name in start.X_WO and rb.is_floating_base_body():
                V = plant.EvalBodySpatialVelocityInWorld(ctx, rb)
                speeds[name] = (float(np.linalg.norm(V.translational()))
                                + float(np.linalg.norm(V.rotational())) * radius(name))
        self._engine = saved
        return speeds

    def _asleep_for(self, start: WorldState, rules: ContactRules, sleeping: bool | None,
                    commands: list[FloatArray]) -> frozenset[str]:
        if not (self.sleeping if sleeping is None else sleeping):
            return frozenset()
        with phase("monitors"):
            return self.sleep_planner.choose(start, rules.robot_may_touch, commands)

    def _samples(self, traj: JointTrajectory) -> FloatArray:
        """The command's joints every 0.1 s and at its knots."""
        poly = command_polynomial(JointTrajectory(traj.t - traj.t[0], traj.q, traj.n_arm))
        times = np.union1d(np.arange(0.0, traj.duration, 0.1), traj.t - traj.t[0])
        return np.array([poly.value(t).ravel() for t in times])

    # -- the service ----------------------------------------------------------------------

    def run(self, start: WorldState, traj: JointTrajectory, *,
            rules: ContactRules = ContactRules(), settle_s: float = 0.2,
            wall_time_limit_s: float = 60.0, sleeping: bool | None = None) -> Rollout:
        """Simulate ``traj`` from ``start`` (then hold its last command for ``settle_s``).

        Args:
            start: The world at t = 0. The robot starts at rest at ``start``'s joints.
            traj: The commanded trajectory; its first knot should match ``start``'s joints.
            rules: Which contacts are tolerated. The objects the robot may touch (and the
                held one) are what the rollout acts on: they never sleep.
            settle_s: Extra simulated time holding the final command, so objects come to rest.
            wall_time_limit_s: Stop with ``Reason.TIMEOUT`` beyond this wall time (of each
                run, when a woken object makes it run again).
            sleeping: Let the objects the rollout does not act on sleep (the
                simulation's ``sleeping`` by default); False keeps every object free.

        Returns:
            The rollout; ``ok`` is False when a monitor fired, with the reason and message.
        """
        wall_start = time.perf_counter()
        asleep = self._asleep_for(start, rules, sleeping, [self._samples(traj)])
        woken: list[str] = []
        resimulated = 0.0
        while True:
            rollout = self._run_once(self._use(asleep), start, traj, rules, settle_s,
                                     wall_time_limit_s)
            if not self._woken:
                break
            woken += self._woken
            resimulated += rollout.sim_time_s
            asleep = asleep - set(self._woken)
        self._engine = self._free
        rollout.wall_time_s = time.perf_counter() - wall_start
        rollout.asleep, rollout.woken = tuple(sorted(asleep)), tuple(woken)
        rollout.resimulated_s = resimulated
        return rollout

    def _run_once(self, engine: _Engine, start: WorldState, traj: JointTrajectory,
                  rules: ContactRules, settle_s: float, wall_time_limit_s: float) -> Rollout:
        scene, sim = engine.scene, engine.simulator
        wall_start = time.perf_counter()
        self._set_command(traj)
        context = sim.get_mutable_context()
        context.SetTime(0.0)
        scene.write_state(context, start)
        sim.Initialize()
        t_end = traj.duration + settle_s
        log = _Log(start)
        failure: tuple[Reason, str] | None = None
        self._woken = self._start_awake(start)
        t = 0.0
        while t < t_end - 1e-9 and failure is None and not self._woken:
            t = min(t_end, t + self.sample_period_s)
            failure = self._step_to(t, rules, log, wall_start, wall_time_limit_s, t_end)
        return log.rollout(failure, time.perf_counter() - wall_start)

    def _start_awake(self, start: WorldState) -> list[str]:
        """Sleepers already too near something awake at t = 0 (before any step)."""
        if not self._engine.asleep:
            return []
        with phase("monitors"):
            return self._wake(None, start)

    def run_closed_loop(self, start: WorldState, first_command: JointTrajectory,
                        step_fn: StepFn, *, rules: ContactRules = ContactRules(),
                        max_time_s: float = 60.0, settle_s: float = 0.2,
                        wall_time_limit_s: float = 120.0,
                        restart: Callable[[], StepFn] | None = None) -> Rollout:
        """Simulate a command that a controller extends segment by segment, without a reset.

        The context is set from ``start`` once; after that the simulation only moves
        forward. Each segment (``first_command`` and every one ``step_fn`` returns) has
        knot times relative to the moment it takes over: its first knot, at 0, should be
        the last command sent, so that the desired state stays continuous. Segments are
        interpolated linearly between knots (first-order hold), so that a constant
        velocity carries across segment boundaries; give dense knots for smooth moves.
        When a segment ends, ``step_fn(t, state)`` receives the simulated time and the
        world then, and returns the next segment, or None to stop, after which the last
        command is held for ``settle_s``. The monitors are those of :meth:`run`.

        Args:
            start: The world at t = 0; the robot starts at rest at its joints.
            first_command: The first segment.
            step_fn: The controller, called at the end of every segment.
            rules: Which contacts are tolerated.
            max_time_s: Simulated-time budget; beyond it the rollout fails with
                ``Reason.TIMEOUT`` (controllers should stop themselves well before).
            settle_s: Time holding the last command after ``step_fn`` returned None.
            wall_time_limit_s: Stop with ``Reason.TIMEOUT`` beyond this wall time.
            restart: A controller as new, from the same start (its state and its random
                generator as they were before ``step_fn`` was first called). Only with it
                may objects sleep: a woken one makes the rollout run again from the start,
                with ``restart()`` as the controller. Without it every object is free.

        Returns:
            The rollout, with ``command`` set to every segment joined at the times they
            took over (first-order-hold knots, absolute times).
        """
        wall_start = time.perf_counter()
        asleep = (frozenset() if restart is None else
                  self._asleep_for(start, rules, None, [self._samples(first_command)]))
        woken: list[str] = []
        resimulated = 0.0
        while True:
            rollout = self._closed_loop_once(self._use(asleep), start, first_command, step_fn,
                                             rules, max_time_s, settle_s, wall_time_limit_s)
            if not self._woken or restart is None:
                break
            woken += self._woken
            resimulated += rollout.sim_time_s
            asleep = asleep - set(self._woken)
            step_fn = restart()
        self._engine = self._free
        rollout.wall_time_s = time.perf_counter() - wall_start
        rollout.asleep, rollout.woken = tuple(sorted(asleep)), tuple(woken)
        rollout.resimulated_s = resimulated
        return rollout

    def _closed_loop_once(self, engine: _Engine, start: WorldState,
                          first_command: JointTrajectory, step_fn: StepFn,
                          rules: ContactRules, max_time_s: float, settle_s: float,
                          wall_time_limit_s: float) -> Rollout:
        scene, sim = engine.scene, engine.simulator
        wall_start = time.perf_counter()
        context = sim.get_mutable_context()
        context.SetTime(0.0)
        scene.write_state(context, start)
        self._set_segment(first_command, 0.0)
        sim.Initialize()
        log = _Log(start)
        knots_t: list[float] = []
        knots_q: list[FloatArray] = []
        segment: JointTrajectory | None = first_command
        t = 0.0
        failure: tuple[Reason, str] | None = None
        stopping = False
        self._woken = self._start_awake(start)
        while segment is not None and failure is None and not self._woken:
            t0 = t
            rel = segment.t - segment.t[0]
            keep = slice(1, None) if knots_t else slice(None)
            knots_t.extend((rel + t0)[keep].tolist())
            knots_q.extend(segment.q[keep])
            t_end = t0 + segment.duration
            if t_end > max_time_s + 1e-9 and not stopping:
                failure = (Reason.TIMEOUT, f"the controller ran past the simulated budget of "
                                           f"{max_time_s:.1f} s")
                break
            while t < t_end - 1e-9 and failure is None and not self._woken:
                t = min(t_end, t + self.sample_period_s)
                failure = self._step_to(t, rules, log, wall_start, wall_time_limit_s, t_end)
            if failure is not None or stopping or self._woken:
                break
            segment = step_fn(t, log.states[-1])
            if segment is None:
                stopping = True
                q_last = knots_q[-1]
                segment = JointTrajectory(np.array([0.0, max(settle_s, 1e-3)]),
                                          np.vstack([q_last, q_last]), first_command.n_arm)
            self._set_segment(segment, t)
        rollout = log.rollout(failure, time.perf_counter() - wall_start)
        if len(knots_t) >= 2:
            rollout.command = JointTrajectory(np.array(knots_t), np.array(knots_q),
                                              first_command.n_arm)
        return rollout

    def _step_to(self, t: float, rules: ContactRules, log: _Log, wall_start: float,
                 wall_time_limit_s: float, t_end: float) -> tuple[Reason, str] | None:
        """Advance to ``t``, record the state and run every monitor; the failure, if any.
        A sleeper to wake is put in ``self._woken`` instead (no state is recorded)."""
        try:
            with phase("simulation"):
                self._simulator.AdvanceTo(t)
        except RuntimeError as exc:
            return Reason.SIM_DIVERGED, f"Drake stopped at t = {t:.2f} s: {exc}"
        with phase("monitors"):
            return self._monitor(t, rules, log, wall_start, wall_time_limit_s, t_end)

    def _monitor(self, t: float, rules: ContactRules, log: _Log, wall_start: float,
                 wall_time_limit_s: float, t_end: float) -> tuple[Reason, str] | None:
        """Record the state at ``t`` and run every monitor; the failure, if any."""
        engine = self._engine
        scene, sim = engine.scene, engine.simulator
        context = sim.get_mutable_context()
        plant_ctx = scene.plant_context(context)
        q = scene.plant.GetPositions(plant_ctx)
        if not np.all(np.isfinite(q)):
            return Reason.SIM_DIVERGED, f"non-finite positions at t = {t:.2f} s"
        results = cast(ContactResults,
                       scene.plant.get_contact_results_output_port().Eval(plant_ctx))
        if engine.asleep:
            self._woken = self._wake(results, log.start)
            if self._woken:
                return None
        contacts, held = self._scan(results)
        state = scene.read_state(context, grasped=held,
                                 poses={n: log.start.X_WO[n] for n in engine.asleep})
        log.times.append(t)
        log.states.append(state)
        failure = self._check(rules, contacts, state, log.start, log.peak)
        if failure is None and time.perf_counter() - wall_start > wall_time_limit_s:
            failure = (Reason.TIMEOUT,
                       f"simulating took over {wall_time_limit_s:.0f} s of wall time "
                       f"(reached t = {t:.2f} of {t_end:.2f} s)")
        return failure

    def hold(self, start: WorldState, duration_s: float,
             rules: ContactRules = ContactRules(force_threshold_n=float("inf"))) -> Rollout:
        """Simulate the robot holding ``start``'s joints (used to check objects are at rest),
        every object free."""
        q = np.concatenate([start.q_arm, start.q_gripper])
        traj = JointTrajectory(np.array([0.0, duration_s]), np.vstack([q, q]),
                               len(start.q_arm))
        return self.run(start, traj, rules=rules, settle_s=0.0, sleeping=False)
