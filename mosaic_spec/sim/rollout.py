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
from collections.abc import Callable
from typing import TYPE_CHECKING, cast

import numpy as np
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.geometry import FloatArray
from mosaic_spec.profiling import phase
from mosaic_spec.reasons import Reason
from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.sim._engine import Engine
from mosaic_spec.sim._records import (
    ContactRules,
    Rollout,
    RolloutLog,
    StepFn,
    command_polynomial,
)
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from mosaic_spec.sim.sleeping import SleepPlanner

__all__ = ["ContactRules", "Rollout", "Simulation", "StepFn", "command_polynomial"]

_log = logging.getLogger(__name__)

# The default rules: the robot may touch nothing; and none of its contacts count.
_ANY_OBJECT_NO = ContactRules()
_NO_CONTACT_COUNTS = ContactRules(force_threshold_n=float("inf"))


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
        self._free = Engine(scene)
        self._engine = self._free
        self._engines: dict[frozenset[str], Engine] = {}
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

    def _use(self, asleep: frozenset[str]) -> Engine:
        """The engine with exactly ``asleep`` asleep, built and kept on first use."""
        if not asleep:
            self._engine = self._free
            return self._free
        engine = self._engines.pop(asleep, None)
        if engine is None:
            with phase("plants"):
                engine = Engine(self.scene.with_sleeping(asleep))
            while len(self._engines) >= self.max_plants:
                self._engines.pop(next(iter(self._engines)))
        self._engines[asleep] = engine  # most recently used last
        self._engine = engine
        return engine

    # -- commands -------------------------------------------------------------------------

    def _set_command(self, traj: JointTrajectory) -> PiecewisePolynomial:
        return self._engine.set_command(traj, self._free)

    def _set_segment(self, traj: JointTrajectory, t0: float) -> None:
        self._engine.set_segment(traj, t0, self._free)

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
        poly = command_polynomial(traj.shifted(-float(traj.t[0])))
        times = np.union1d(np.arange(0.0, traj.duration, 0.1), traj.t - traj.t[0])
        return np.array([poly.value(t).ravel() for t in times])

    # -- the service ----------------------------------------------------------------------

    def run(self, start: WorldState, traj: JointTrajectory, *,
            rules: ContactRules = _ANY_OBJECT_NO, settle_s: float = 0.2,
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
        try:  # the free engine again after it, also when the call's deadline stops it
            while True:
                rollout = self._run_once(self._use(asleep), start, traj, rules, settle_s,
                                         wall_time_limit_s)
                if not self._woken:
                    break
                woken += self._woken
                resimulated += rollout.sim_time_s
                asleep = asleep - set(self._woken)
        finally:
            self._engine = self._free
        rollout.wall_time_s = time.perf_counter() - wall_start
        rollout.asleep, rollout.woken = tuple(sorted(asleep)), tuple(woken)
        rollout.resimulated_s = resimulated
        return rollout

    def _run_once(self, engine: Engine, start: WorldState, traj: JointTrajectory,
                  rules: ContactRules, settle_s: float, wall_time_limit_s: float) -> Rollout:
        scene, sim = engine.scene, engine.simulator
        wall_start = time.perf_counter()
        self._set_command(traj)
        context = sim.get_mutable_context()
        context.SetTime(0.0)
        scene.write_state(context, start)
        sim.Initialize()
        t_end = traj.duration + settle_s
        log = RolloutLog(start)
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
            return self._engine.wake(self.sleep_planner, None, start, self.wake_margin_m,
                                     self.sample_period_s)

    def run_closed_loop(self, start: WorldState, first_command: JointTrajectory,
                        step_fn: StepFn, *, rules: ContactRules = _ANY_OBJECT_NO,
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
        try:  # the free engine again after it, also when the call's deadline stops it
            while True:
                rollout = self._closed_loop_once(self._use(asleep), start, first_command,
                                                 step_fn, rules, max_time_s, settle_s,
                                                 wall_time_limit_s)
                if not self._woken or restart is None:
                    break
                woken += self._woken
                resimulated += rollout.sim_time_s
                asleep = asleep - set(self._woken)
                step_fn = restart()
        finally:
            self._engine = self._free
        rollout.wall_time_s = time.perf_counter() - wall_start
        rollout.asleep, rollout.woken = tuple(sorted(asleep)), tuple(woken)
        rollout.resimulated_s = resimulated
        return rollout

    def _closed_loop_once(self, engine: Engine, start: WorldState,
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
        log = RolloutLog(start)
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
            # Every segment was commanded as straight lines between its knots.
            rollout.command = JointTrajectory(np.array(knots_t), np.array(knots_q),
                                              first_command.n_arm, linear=True)
        return rollout

    def _step_to(self, t: float, rules: ContactRules, log: RolloutLog, wall_start: float,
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

    def _monitor(self, t: float, rules: ContactRules, log: RolloutLog, wall_start: float,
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
            self._woken = engine.wake(self.sleep_planner, results, log.start,
                                      self.wake_margin_m, self.sample_period_s)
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
             rules: ContactRules = _NO_CONTACT_COUNTS) -> Rollout:
        """Simulate the robot holding ``start``'s joints (used to check objects are at rest),
        every object free."""
        q = np.concatenate([start.q_arm, start.q_gripper])
        traj = JointTrajectory(np.array([0.0, duration_s]), np.vstack([q, q]),
                               len(start.q_arm))
        return self.run(start, traj, rules=rules, settle_s=0.0, sleeping=False)

