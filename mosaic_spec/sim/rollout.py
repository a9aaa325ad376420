"""The rollout service: simulate a commanded joint trajectory in Drake and judge what happened.

One :class:`Simulation` per compiled scene and process. It owns a Drake
``Simulator`` whose context is reset for every rollout, and it reports
unwanted contact, dropped objects, divergence and wall-time overruns as a
failed :class:`Rollout`, never as an exception.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Collection
from dataclasses import dataclass, field

import numpy as np
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.trajectories import PiecewisePolynomial

from mosaic_spec.geometry import FloatArray
from mosaic_spec.reasons import Reason
from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["ContactRules", "Rollout", "Simulation", "command_polynomial"]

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
    """

    robot_may_touch: Collection[str] = ()
    robot_may_touch_fixtures: Collection[str] = ()
    force_threshold_n: float = 2.0
    objects_must_stay: Collection[str] = ()
    stay_tolerance_m: float = 0.01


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
    """

    ok: bool
    reason: Reason | None
    message: str
    times: FloatArray
    states: list[WorldState]
    sim_time_s: float
    wall_time_s: float
    max_contact_force: dict[tuple[str, str], float] = field(default_factory=dict)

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

    Shape-preserving interpolation does not overshoot during holds
    (drake-notes pitfall 6), which matters while jaws squeeze a plate.
    """
    if len(traj.t) == 2:
        return PiecewisePolynomial.FirstOrderHold(traj.t, traj.q.T)
    return PiecewisePolynomial.CubicShapePreserving(traj.t, traj.q.T,
                                                    zero_end_point_derivatives=True)


class Simulation:
    """Simulates commanded robot trajectories on a compiled scene.

    Args:
        scene: The compiled scene; its diagram is reused for every rollout.
        sample_period_s: How often monitors run and states are recorded.
    """

    def __init__(self, scene: CompiledScene, sample_period_s: float = 0.05) -> None:
        self.scene = scene
        self.sample_period_s = sample_period_s
        self._simulator = Simulator(scene.diagram)
        self._simulator.set_publish_every_time_step(False)
        self._scratch = scene.plant.CreateDefaultContext()
        plant = scene.plant
        inst = scene.parts.robot_instance
        self._jaw_bodies = {
            plant.GetJointByName(j, inst).child_body().index() for j in scene.robot.gripper_joints
        }
        self._robot_bodies = set(plant.GetBodyIndices(inst))
        self._body_owner: dict[BodyIndex, str] = {
            rb.index(): name for name, rb in scene.parts.object_bodies.items()
        }
        self._floor_z = min((f.z for f in scene.geometry.top_faces.values()), default=0.0) - 0.05

    # -- commands -------------------------------------------------------------------------

    def _feedforward(self, poly: PiecewisePolynomial, duration: float) -> PiecewisePolynomial:
        """Gravity compensation -B^T g(q_d) along the command, in actuator order."""
        plant, ctx, scene = self.scene.plant, self._scratch, self.scene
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
        scene = self.scene
        t0 = float(traj.t[0])
        knots = JointTrajectory(traj.t - t0, traj.q, traj.n_arm)
        poly = command_polynomial(knots)
        order = scene.actuator_order
        reordered = command_polynomial(JointTrajectory(knots.t, knots.q[:, order], traj.n_arm))
        scene.desired_state_source.UpdateTrajectory(reordered)
        scene.feedforward_source.UpdateTrajectory(self._feedforward(poly, knots.duration))
        return poly

    # -- monitors -------------------------------------------------------------------------

    def _contacts(self, results: ContactResults) -> list[tuple[str, str, float]]:
        owner = self.scene.parts.geometry_owner
        out = []
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            pair = info.point_pair()
            a, b = owner.get(pair.id_A, "?"), owner.get(pair.id_B, "?")
            out.append((a, b, float(np.linalg.norm(info.contact_force()))))
        return out

    def held_object(self, results: ContactResults) -> str | None:
        """The object touched by every jaw, if any (the definition of 'grasped')."""
        touching: dict[str, set[BodyIndex]] = {}
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            a, b = info.bodyA_index(), info.bodyB_index()
            for jaw, other in ((a, b), (b, a)):
                if jaw in self._jaw_bodies and other in self._body_owner:
                    touching.setdefault(self._body_owner[other], set()).add(jaw)
        for name, jaws in touching.items():
            if jaws == self._jaw_bodies:
                return name
        return None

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
        for name in rules.objects_must_stay:
            moved = float(np.linalg.norm(state.position(name) - start.position(name)))
            if moved > rules.stay_tolerance_m:
                return (Reason.COLLISION,
                        f"object '{name}' was disturbed: it moved {moved * 1000:.0f} mm")
        for name, X in state.X_WO.items():
            if X[2] < self._floor_z:
                return Reason.OBJECT_DROPPED, f"object '{name}' fell to z = {X[2]:.2f} m"
        return None

    # -- the service ----------------------------------------------------------------------

    def run(self, start: WorldState, traj: JointTrajectory, *,
            rules: ContactRules = ContactRules(), settle_s: float = 0.2,
            wall_time_limit_s: float = 60.0) -> Rollout:
        """Simulate ``traj`` from ``start`` (then hold its last command for ``settle_s``).

        Args:
            start: The world at t = 0. The robot starts at rest at ``start``'s joints.
            traj: The commanded trajectory; its first knot should match ``start``'s joints.
            rules: Which contacts are tolerated.
            settle_s: Extra simulated time holding the final command, so objects come to rest.
            wall_time_limit_s: Stop with ``Reason.TIMEOUT`` beyond this wall time.

        Returns:
            The rollout; ``ok`` is False when a monitor fired, with the reason and message.
        """
        scene, sim = self.scene, self._simulator
        wall_start = time.perf_counter()
        self._set_command(traj)
        context = sim.get_mutable_context()
        context.SetTime(0.0)
        scene.write_state(context, start)
        sim.Initialize()
        plant_ctx = scene.plant_context(context)
        port = scene.plant.get_contact_results_output_port()
        t_end = traj.duration + settle_s
        times: list[float] = [0.0]
        states: list[WorldState] = [start]
        peak: dict[tuple[str, str], float] = {}
        failure: tuple[Reason, str] | None = None
        t = 0.0
        while t < t_end - 1e-9:
            t = min(t_end, t + self.sample_period_s)
            try:
                sim.AdvanceTo(t)
            except RuntimeError as exc:
                failure = (Reason.SIM_DIVERGED, f"Drake stopped at t = {t:.2f} s: {exc}")
                break
            q = scene.plant.GetPositions(plant_ctx)
            if not np.all(np.isfinite(q)):
                failure = (Reason.SIM_DIVERGED, f"non-finite positions at t = {t:.2f} s")
                break
            results = port.Eval(plant_ctx)
            state = scene.read_state(context, grasped=self.held_object(results))
            times.append(t)
            states.append(state)
            failure = self._check(rules, self._contacts(results), state, start, peak)
            if failure is not None:
                break
            if time.perf_counter() - wall_start > wall_time_limit_s:
                failure = (Reason.TIMEOUT,
                           f"simulating took over {wall_time_limit_s:.0f} s of wall time "
                           f"(reached t = {t:.2f} of {t_end:.2f} s)")
                break
        wall = time.perf_counter() - wall_start
        ok = failure is None
        return Rollout(ok, None if ok else failure[0], "" if ok else failure[1],
                       np.asarray(times), states, times[-1], wall, peak)

    def hold(self, start: WorldState, duration_s: float,
             rules: ContactRules = ContactRules(force_threshold_n=float("inf"))) -> Rollout:
        """Simulate the robot holding ``start``'s joints (used to check objects are at rest)."""
        q = np.concatenate([start.q_arm, start.q_gripper])
        traj = JointTrajectory(np.array([0.0, duration_s]), np.vstack([q, q]),
                               len(start.q_arm))
        return self.run(start, traj, rules=rules, settle_s=0.0)
