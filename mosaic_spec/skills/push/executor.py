"""The closed-loop push executor: controller positions in, arm commands out.

:class:`PushExecutor` drives a controller in a closed-loop rollout
(``Simulation.run_closed_loop``): warm-started IK with the tool pointing down (the
closed jaws are the pusher, their tips ``tip_height_m`` above the table), a
back-off-lift-move-descend re-approach when a named point is farther than
``jump_m`` from the last one, and a back-off and lift at the end. The expert and
the policy are driven by exactly this code, so demonstrations and the policy's
rollouts differ only in who names the points.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from pydrake.math import RigidTransform

from mosaic_spec.errors import ConfigError
from mosaic_spec.geometry import FloatArray
from mosaic_spec.reasons import Reason
from mosaic_spec.sdk import CommandBuilder, ContactRules, SkillContext
from mosaic_spec.skills.push._private import (
    OBS_DIM,
    PushController,
    PushOutcome,
    PushSettings,
    face_yaw,
    jaw_faces,
    observation,
    tool_down,
    unit,
)
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["PushExecutor"]


class PushExecutor:
    """Drives a :class:`PushController` in closed loop in the skill context's simulation.

    Args:
        context: Scene, simulation and motion services.
        object_name: The plate.
        fixture: The table it lies on.
        settings: Execution settings.
    """

    def __init__(self, context: SkillContext, object_name: str, fixture: str,
                 settings: PushSettings | None = None) -> None:
        self.context, self.object = context, object_name
        self.settings = settings = settings or PushSettings()
        body = context.geometry.object_body(object_name)
        if body.cylinder is None:
            raise ConfigError(f"push needs a cylinder object; '{object_name}' is not one",
                              code="needs_cylinder")
        self.radius = body.cylinder.radius
        self.face = context.geometry.top_faces[fixture]
        jaw = context.robot.jaw  # the closed jaws are the pusher
        self.tip_offset, self.half_width = jaw.tip_m, max(jaw.half_width_m,
                                                          jaw.half_thickness_m)
        self.contact_distance = self.radius + self.half_width
        self._faces = jaw_faces(jaw.half_width_m, jaw.half_thickness_m)
        self.push_z = self.face.z + settings.tip_height_m + self.tip_offset
        self._nominal: FloatArray | None = None

    # -- geometry -------------------------------------------------------------------------

    def pusher_xy(self, q_arm: FloatArray) -> FloatArray:
        """World x-y of the fingertip centre at arm joints ``q_arm``."""
        X_WT = self.context.tool_pose_at(q_arm)
        p = X_WT.translation() + self.tip_offset * X_WT.rotation().matrix()[:, 2]
        return np.asarray(p[:2])

    def face_yaw(self, pusher_xy: FloatArray, plate_xy: FloatArray, near: float) -> float:
        """The tool yaw nearest ``near`` that turns the jaws' pushing face to the plate
        (:func:`face_yaw`, with the symmetry of these jaws)."""
        return face_yaw(pusher_xy, plate_xy, near, period_rad=self._faces[0],
                        offset_rad=self._faces[1])

    def pre_contact(self, plate_xy: FloatArray, target_xy: FloatArray) -> FloatArray:
        """The first contact point: behind the plate, as seen from the target."""
        u = unit(target_xy - plate_xy)
        return plate_xy - (self.contact_distance + self.settings.approach_gap_m) * u

    # -- inverse kinematics ---------------------------------------------------------------

    def _ik(self, world: WorldState, xy: FloatArray, z: float, yaw: float, q_seed: FloatArray,
            rng: np.random.Generator, *, collision_free: bool = False) -> FloatArray | None:
        p_WT: Any = np.array([xy[0], xy[1], z], dtype=float)  # pydrake's stubs want float64[]
        X = RigidTransform(tool_down(yaw), p_WT)
        if collision_free:
            answer = self.context.ik(world, X, rng, q_seed=q_seed)
        else:
            answer = self.context.ik(world, X, rng, q_seed=q_seed, min_distance_m=0.0,
                                     restarts=0, position_tol_m=3e-4)
        return answer.q_arm

    def nominal(self, world: WorldState, rng: np.random.Generator) -> FloatArray:
        """An elbow-up arm configuration with the tool down above the table centre (IK seed).

        It is computed once, in the task's start state and with a generator of its own:
        built from the first caller's world and generator, it made every later push of the
        process depend on which push came first, so that two workers, which see the calls
        in different orders, gave different results for the same call.
        """
        if self._nominal is None:
            centre = 0.5 * (self.face.lo + self.face.hi)
            start = self.context.start_state()
            q = self._ik(start, centre, self.push_z + 0.1, 0.0, np.asarray(start.q_arm),
                         np.random.default_rng(0), collision_free=True)
            if q is None:
                raise ConfigError("no IK for the tool above the table centre",
                                  code="fixture_unreachable")
            self._nominal = q
        return self._nominal

    def _path(self, world: WorldState, q0: FloatArray, points: Sequence[FloatArray],
              yaws: Sequence[float], times: Sequence[float], rng: np.random.Generator
              ) -> JointTrajectory | str:
        """IK along tool points (x, y, z) from ``q0``; arm plus closed jaws, or why not."""
        knots = [q0]
        for p, yaw in zip(points, yaws, strict=True):
            q = self._ik(world, p[:2], float(p[2]), yaw, knots[-1], rng)
            if q is None or np.max(np.abs(q - knots[-1])) > 0.6:
                return f"no smooth IK for the tool at {np.round(p, 3).tolist()}"
            knots.append(q)
        q_full = np.hstack([np.array(knots), np.zeros((len(knots), len(world.q_gripper)))])
        return JointTrajectory(np.array([0.0, *times]), q_full, len(q0))

    def _move(self, world: WorldState, q0: FloatArray, legs: Sequence[tuple[FloatArray, float]],
              start_xyz: FloatArray, yaw0: float, yaw1: float, rng: np.random.Generator
              ) -> JointTrajectory | str:
        """Straight legs through ``(point, duration)`` with eased timing, knots every 50 ms."""
        points, times, yaws = [], [], []
        here, t = np.asarray(start_xyz, dtype=float), 0.0
        total = sum(d for _, d in legs)
        for goal, duration in legs:
            n = max(2, math.ceil(duration / 0.05))
            for k in range(1, n + 1):
                s = k / n
                ease = s * s * (3 - 2 * s)
                points.append(here + ease * (goal - here))
                times.append(t + s * duration)
                yaws.append(yaw0 + (yaw1 - yaw0) * min(1.0, (t + s * duration) / total))
            here, t = np.asarray(goal, dtype=float), t + duration
        return self._path(world, q0, points, yaws, times, rng)

    # -- the closed loop ------------------------------------------------------------------

    def run(self, start: WorldState, target: FloatArray, controller: PushController,
            rng: np.random.Generator, *, approach: bool = True,
            rules: ContactRules | None = None,
            pusher_start: FloatArray | None = None) -> PushOutcome:
        """Push the plate from ``start`` towards ``target`` (``[x, y, yaw]``).

        Args:
            start: The world. With ``approach`` the arm starts wherever it is and moves
                to the first contact point (KTO, then a straight descent); without, the
                arm is put there directly (demonstrations).
            target: Target plate pose in the plane.
            controller: Who names the pusher positions.
            rng: Source of IK restarts and of the controller's randomness.
            approach: Plan the approach instead of starting at the first contact point.
            rules: Contact rules; the robot may touch the plate only, by default.
            pusher_start: Where the pusher starts instead of the first contact point
                (demonstrations that begin out of place, so that recoveries are in the data).

        Returns:
            The outcome; ``reason`` is set when the push could not be executed.
        """
        t_start = time.perf_counter()
        st, obj = self.settings, self.object
        world = start.replace(q_gripper=np.zeros(len(start.q_gripper)))
        plate_xy = np.asarray(start.X_WO[obj][:2])
        target = np.asarray(target, dtype=float)
        pre = (self.pre_contact(plate_xy, target[:2]) if pusher_start is None
               else np.asarray(pusher_start, dtype=float))
        yaw = self.face_yaw(pre, plate_xy, 0.0)
        nominal = self.nominal(world, rng)
        if approach:
            above = np.array([pre[0], pre[1], self.push_z + st.lift_m])
            q_above = self._ik(world, above[:2], float(above[2]), yaw, nominal, rng,
                               collision_free=True)
            if q_above is None:
                return self._failed(start, target, Reason.IK_FAILED,
                                    f"no collision-free IK above the first contact point "
                                    f"{np.round(pre, 3).tolist()}", t_start)
            reach = self.context.plan(world, q_above)
            if reach.trajectory is None:
                return self._failed(start, target, Reason.TRAJOPT_FAILED,
                                    f"to the first contact point: {reach.message}", t_start)
            descend = self._move(world, q_above, [(np.array([*pre, self.push_z]), 0.4)],
                                 above, yaw, yaw, rng)
            if isinstance(descend, str):
                return self._failed(start, target, Reason.IK_FAILED, descend, t_start)
            n_arm = len(start.q_arm)
            first = (CommandBuilder(start.q_arm, start.q_gripper).grip(0.0, 0.3)
                     .move(reach.trajectory)
                     .move(JointTrajectory(descend.t, descend.q[:, :n_arm], n_arm)).build())
            q_last = descend.q[-1, : len(start.q_arm)]
        else:
            q_pre = self._ik(world, pre, self.push_z, yaw, nominal, rng)
            if q_pre is None:
                return self._failed(start, target, Reason.IK_FAILED,
                                    f"no IK at the first contact point {np.round(pre, 3)}",
                                    t_start)
            start = world.replace(q_arm=q_pre)
            q_full = np.concatenate([q_pre, np.zeros(len(start.q_gripper))])
            first = JointTrajectory(np.array([0.0, 0.3]), np.vstack([q_full, q_full]),
                                    len(q_pre))
            q_last = q_pre
        # A fresh loop and controller from the same generator state: what the simulation
        # restarts with when it wakes a sleeping object (Simulation.run_closed_loop).
        rng_state, loops = rng.bit_generator.state, []

        def fresh() -> Any:
            rng.bit_generator.state = rng_state
            loops.append(_Loop(self, world, target, controller, rng, q_last, pre, yaw))
            controller.reset(rng)
            return loops[-1].step

        step = fresh()
        solve = time.perf_counter() - t_start
        rollout = self.context.sim.run_closed_loop(
            start, first, step, rules=rules or ContactRules(robot_may_touch=(obj,)),
            max_time_s=first.duration + st.max_ticks * st.control_period_s * 3 + 30.0,
            restart=fresh)
        loop = loops[-1]
        return PushOutcome(start, target, rollout, loop.reason, loop.message,
                           np.array(loop.observations).reshape(-1, OBS_DIM),
                           np.array(loop.actions).reshape(-1, 2), loop.reapproaches,
                           loop.inference_s, solve + loop.solve_s)

    def _failed(self, start: WorldState, target: FloatArray, reason: Reason, message: str,
                t_start: float) -> PushOutcome:
        return PushOutcome(start, target, None, reason, message,
                           solve_time_s=time.perf_counter() - t_start)


class _Loop:
    """The step function of one closed-loop push, and what it records."""

    def __init__(self, ex: PushExecutor, world: WorldState, target: FloatArray,
                 controller: PushController, rng: np.random.Generator, q_last: FloatArray,
                 xy_last: FloatArray, yaw_last: float) -> None:
        self.ex, self.world, self.target, self.controller, self.rng = (
            ex, world, target, controller, rng)
        self.q_last, self.xy_last, self.yaw_last = q_last, xy_last, yaw_last
        self.queue: list[FloatArray] = []
        self.observations: list[FloatArray] = []
        self.actions: list[FloatArray] = []
        self.inference_s: list[float] = []
        self.solve_s = 0.0
        self.reapproaches = 0
        self.reason: Reason | None = None
        self.message = ""
        self.done = False

    def step(self, t: float, state: WorldState) -> JointTrajectory | None:
        """The next tick's segment (see ``Simulation.run_closed_loop``), or None when done."""
        if self.done:
            return None
        ex, st = self.ex, self.ex.settings
        plate = state.X_WO[ex.object]
        obs = observation(plate, self.target, ex.pusher_xy(state.q_arm))
        history = np.vstack([self.observations[-1] if self.observations else obs, obs])
        if (np.linalg.norm(plate[:2] - self.target[:2]) < st.stop_tolerance_m
                or len(self.actions) >= st.max_ticks):
            return self._retreat(plate)
        if not self.queue:
            t0 = time.perf_counter()
            self.queue = [np.asarray(p, dtype=float) for p in self.controller.act(history)]
            self.inference_s.append(time.perf_counter() - t0)
        point = self.queue.pop(0)
        self.observations.append(obs)
        self.actions.append(point)
        t0 = time.perf_counter()
        segment = self._reach(point, plate)
        self.solve_s += time.perf_counter() - t0
        if isinstance(segment, str):
            self.reason, self.message = Reason.IK_FAILED, segment
            return self._retreat(plate)
        return segment

    def _reach(self, point: FloatArray, plate: FloatArray) -> JointTrajectory | str:
        ex, st = self.ex, self.ex.settings
        step = point - self.xy_last
        plate_xy = np.asarray(plate[:2])
        if np.linalg.norm(step) > st.jump_m:
            # A re-approach ends at the approach gap from the rim, at the angle named: a
            # policy between two modes named points on the plate, and the fingers landed on it.
            point = plate_xy + (ex.contact_distance + st.approach_gap_m) * unit(point - plate_xy)
            self.queue.clear()
            self.reapproaches += 1
            yaw = self.ex.face_yaw(point, plate_xy, 0.0)
            z_up = ex.push_z + st.lift_m
            # Back off before lifting: lifting off a pressed rim tipped an overhanging plate.
            back = self.xy_last + st.backoff_m * unit(self.xy_last - plate_xy)
            distance = float(np.linalg.norm(point - back))
            legs = [(np.array([*back, ex.push_z]), 0.15), (np.array([*back, z_up]), 0.3),
                    (np.array([*point, z_up]), 0.2 + distance / st.transit_speed_m_s),
                    (np.array([*point, ex.push_z]), 0.4)]
            segment = ex._move(self.world, self.q_last, legs,
                               np.array([*self.xy_last, ex.push_z]), self.yaw_last, yaw,
                               self.rng)
            xy = point
        else:
            length = float(np.linalg.norm(step))
            xy = self.xy_last + step * min(1.0, st.max_step_m / max(length, 1e-12))
            yaw = self.ex.face_yaw(xy, plate_xy, self.yaw_last)
            segment = ex._path(self.world, self.q_last, [np.array([*xy, ex.push_z])], [yaw],
                               [st.control_period_s], self.rng)
        if not isinstance(segment, str):
            self.q_last, self.xy_last, self.yaw_last = segment.q[-1, : len(self.q_last)], xy, yaw
        return segment

    def _retreat(self, plate: FloatArray) -> JointTrajectory | None:
        self.done = True
        ex, st = self.ex, self.ex.settings
        away = unit(self.xy_last - np.asarray(plate[:2]))
        back = np.array([*(self.xy_last + st.backoff_m * away), ex.push_z])
        legs = [(back, 0.2), (back + np.array([0.0, 0.0, st.retreat_lift_m]), 0.5)]
        segment = ex._move(self.world, self.q_last, legs,
                           np.array([*self.xy_last, ex.push_z]), self.yaw_last,
                           self.yaw_last, self.rng)
        if isinstance(segment, str):
            self.reason = self.reason or Reason.IK_FAILED
            self.message = self.message or f"retreat: {segment}"
            return None
        return segment
