"""IK with random restarts, KinematicTrajectoryOptimization, and dense collision checks.

Every query is about a world: the object poses come from a ``WorldState`` and
are welded into a small planning plant (rebuilt when they change, ~20 ms),
so that the plant's positions are exactly the robot's joints. A held object
is welded to the tool frame and carried along. The plants are
:mod:`mosaic_spec.motion._planning_plant`; trajectory optimisation is
:mod:`mosaic_spec.motion._trajopt`; the settings are
:class:`~mosaic_spec.motion.settings.MotionSettings`.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import SnoptSolver, SolverOptions

from mosaic_spec.geometry import FloatArray
from mosaic_spec.motion._clearance import ClearanceChecker
from mosaic_spec.motion._newton_ik import newton_pose_ik
from mosaic_spec.motion._planning_plant import PlanningPlant, PlanningPlantCache
from mosaic_spec.motion._poses import nearest_equivalent, straight_line_poses
from mosaic_spec.motion._timing import time_path
from mosaic_spec.motion._trajopt import solve_kto
from mosaic_spec.motion.settings import MotionSettings
from mosaic_spec.profiling import phase
from mosaic_spec.reasons import Reason
from mosaic_spec.scene.compiler import HeldObject
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["IkResult", "MotionPlanner", "MotionResult", "MotionSettings", "straight_line_poses"]

_log = logging.getLogger(__name__)

_DEFAULT_SETTINGS = MotionSettings()


@dataclass
class IkResult:
    """An IK answer: arm joints or a reason."""

    q_arm: FloatArray | None
    reason: Reason | None = None
    message: str = ""
    solve_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether a configuration was found."""
        return self.q_arm is not None


@dataclass
class MotionResult:
    """A planned arm motion (arm joints only) or a reason."""

    trajectory: JointTrajectory | None
    reason: Reason | None = None
    message: str = ""
    solve_time_s: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether a collision-free motion was found."""
        return self.trajectory is not None


class MotionPlanner:
    """IK and collision-free joint trajectories in the world of a given state.

    Args:
        loaded: The task.
        geometry: Its resolved geometry.
        settings: Tolerances and budgets.
    """

    def __init__(self, loaded: LoadedTask, geometry: TaskGeometry,
                 settings: MotionSettings = _DEFAULT_SETTINGS) -> None:
        self.loaded = loaded
        self.geometry = geometry
        self.settings = settings
        self._plants = PlanningPlantCache(loaded, geometry)

    # -- queries --------------------------------------------------------------------------

    def base_position(self) -> FloatArray:
        """World position of the robot's base, metres."""
        planning = self._plants.any()
        if planning is None:
            planning = self._plants.get(WorldState(np.zeros(0), np.zeros(0),
                                                   dict(self.geometry.X_WO_start)), None)
        frame = planning.plant.GetFrameByName(planning.parts.robot.base_link,
                                              planning.parts.robot_instance)
        return np.asarray(frame.CalcPoseInWorld(planning.plant_context).translation())

    def tool_pose(self, state: WorldState, q_arm: FloatArray | None = None) -> RigidTransform:
        """World pose of the tool (tcp) frame at ``q_arm`` (``state``'s arm by default)."""
        planning = self._plants.get(state, None)
        q = planning.q_full(state.q_arm if q_arm is None else q_arm, state.q_gripper)
        planning.plant.SetPositions(planning.plant_context, q)
        frame = planning.plant.GetFrameByName(planning.parts.robot.tcp_frame,
                                              planning.parts.robot_instance)
        return frame.CalcPoseInWorld(planning.plant_context)

    def clearance(self, state: WorldState, q_arm: FloatArray, held: HeldObject | None = None,
                  max_distance: float = 0.05) -> tuple[float, str]:
        """The smallest signed distance between the robot (or held object) and anything else,
        and which pair it is, at one configuration."""
        checker = ClearanceChecker(self._plants.get(state, held), state.q_gripper)
        return checker.clearance(q_arm, max_distance)

    def check_path(self, state: WorldState, traj: JointTrajectory,
                   held: HeldObject | None = None, samples: int | None = None
                   ) -> tuple[bool, str]:
        """Dense collision check of an arm path: the solver only checks at its samples."""
        n = samples or self.settings.check_samples
        times = np.linspace(traj.t[0], traj.t[-1], n)
        arm = np.column_stack([np.interp(times, traj.t, traj.q[:, j])
                               for j in range(traj.n_arm)])
        checker = ClearanceChecker(self._plants.get(state, held), state.q_gripper)
        for t, q in zip(times, arm, strict=True):
            d, pair = checker.clearance(q, max_distance_m=0.02)
            if d < self.settings.check_distance_m:
                return False, (f"{pair} come within {d * 1000:.1f} mm at t = {t:.2f} s "
                               f"(at least {self.settings.check_distance_m * 1000:.0f} mm needed)")
        return True, ""

    def ik(self, state: WorldState, X_WT: RigidTransform, rng: np.random.Generator, *,
           held: HeldObject | None = None, q_seed: FloatArray | None = None,
           position_tol_m: float = 1e-3, angle_tol_rad: float = 0.02,
           min_distance_m: float | None = None, restarts: int | None = None) -> IkResult:
        """Arm joints that put the tool frame at ``X_WT``, collision-free.

        Args:
            state: The world (object poses, gripper opening).
            X_WT: Target pose of the tool frame.
            rng: Source of restart seeds.
            held: An object carried in the gripper.
            q_seed: First seed, and the configuration the answer stays close to (the
                state's arm when omitted).
            position_tol_m: Allowed position error.
            angle_tol_rad: Allowed orientation error.
            min_distance_m: Clearance; the settings' default when omitted, 0 to ignore.
            restarts: Random restarts after the seeded attempt (the settings' by default).

        A query without clearance and without restarts asks for the solution next to the
        seed (a closed-loop controller's next point, a point along a line): Newton steps
        from the seed answer it in a fraction of a millisecond, and the full IK runs only
        where they do not converge.
        """
        p = X_WT.translation()
        if min_distance_m == 0.0 and restarts == 0:
            t0 = time.perf_counter()
            q_start = state.q_arm if q_seed is None else q_seed
            with phase("ik"):
                q = newton_pose_ik(self._plants.get(state, held), np.asarray(q_start, float),
                                   state.q_gripper, X_WT,
                                   position_tol_m=min(position_tol_m, 3e-4),
                                   angle_tol_rad=min(angle_tol_rad, 5e-3))
            if q is not None:
                return IkResult(q, solve_time_s=time.perf_counter() - t0)
        return self.ik_region(state, rng, p_TQ=np.zeros(3), lo_W=p - position_tol_m,
                              hi_W=p + position_tol_m, R_WT=X_WT.rotation(),
                              angle_tol_rad=angle_tol_rad, held=held, q_seed=q_seed,
                              min_distance_m=min_distance_m, restarts=restarts)

    def ik_region(self, state: WorldState, rng: np.random.Generator, **query: Any) -> IkResult:
        """Arm joints that put a point Q of the tool frame inside a world box, collision-free.

        The orientation is either fixed (``R_WT``, within ``angle_tol_rad``) or only one
        tool axis is aligned with a world direction (``axis_T`` with ``axis_W``), which
        leaves the rotation about it to the solver. The keywords are those of
        :meth:`_ik_region`.
        """
        with phase("ik"):
            return self._ik_region(state, rng, **query)

    def _ik_region(self, state: WorldState, rng: np.random.Generator, *, p_TQ: FloatArray,
                  lo_W: FloatArray, hi_W: FloatArray, R_WT: RotationMatrix | None = None,
                  angle_tol_rad: float = 0.02,
                  axis_T: FloatArray | None = None, axis_W: FloatArray | None = None,
                  held: HeldObject | None = None, q_seed: FloatArray | None = None,
                  min_distance_m: float | None = None, restarts: int | None = None
                  ) -> IkResult:
        """Arm joints that put a point Q of the tool frame inside a world box, collision-free.

        The orientation is either fixed (``R_WT``, within ``angle_tol_rad``) or only one
        tool axis is aligned with a world direction (``axis_T`` with ``axis_W``), which
        leaves the rotation about it to the solver.
        """
        t0 = time.perf_counter()
        planning = self._plants.get(state, held)
        beyond = self._beyond_reach(planning, np.asarray(lo_W, float), np.asarray(hi_W, float),
                                    float(np.linalg.norm(p_TQ)))
        if beyond is not None:
            return IkResult(None, Reason.IK_FAILED, beyond, time.perf_counter() - t0)
        plant = planning.plant
        frame = plant.GetFrameByName(planning.parts.robot.tcp_frame,
                                     planning.parts.robot_instance)
        bound = self.settings.min_distance_m if min_distance_m is None else min_distance_m
        ik = InverseKinematics(plant, planning.plant_context)
        ik.AddPositionConstraint(frame, np.asarray(p_TQ, dtype=float), plant.world_frame(),
                                 np.asarray(lo_W, dtype=float), np.asarray(hi_W, dtype=float))
        if R_WT is not None:
            ik.AddOrientationConstraint(plant.world_frame(), R_WT, frame, RotationMatrix(),
                                        angle_tol_rad)
        elif axis_T is not None and axis_W is not None:
            ik.AddAngleBetweenVectorsConstraint(plant.world_frame(), np.asarray(axis_W, float),
                                                frame, np.asarray(axis_T, float), 0.0,
                                                angle_tol_rad)
        if bound > 0:
            ik.AddMinimumDistanceLowerBoundConstraint(bound, 0.01)
        q_var = ik.q()
        prog = ik.get_mutable_prog()
        arm_idx = planning.arm_indices()
        q_nominal = planning.q_full(state.q_arm if q_seed is None else q_seed, state.q_gripper)
        # The gripper keeps its opening; only the arm moves.
        fixed = np.setdiff1d(np.arange(plant.num_positions()), arm_idx)
        for i in fixed:
            prog.AddBoundingBoxConstraint(q_nominal[i], q_nominal[i], q_var[i])
        prog.AddQuadraticErrorCost(np.eye(len(arm_idx)) * 0.01, q_nominal[arm_idx],
                                   q_var[arm_idx])
        lo, hi = plant.GetPositionLowerLimits()[arm_idx], plant.GetPositionUpperLimits()[arm_idx]
        n_restarts = self.settings.ik_restarts if restarts is None else restarts
        seeds = [q_nominal[arm_idx]]
        seeds += [np.clip(seeds[0] + rng.normal(0, 0.6, len(arm_idx)), lo, hi)
                  for _ in range(n_restarts // 2)]
        seeds += [rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
                  for _ in range(n_restarts - n_restarts // 2)]
        solver = SnoptSolver()
        options = SolverOptions()
        # An infeasible IK can run for a second; a feasible one converges in ~3 ms.
        options.SetOption(solver.solver_id(), "Major iterations limit", 150)
        options.SetOption(solver.solver_id(), "Time limit", 0.25)
        for seed in seeds:
            guess = q_nominal.copy()
            guess[arm_idx] = seed
            result = solver.Solve(prog, guess, options)
            if result.is_success():
                q = nearest_equivalent(result.GetSolution(q_var)[arm_idx], seeds[0], lo, hi)
                return IkResult(q, solve_time_s=time.perf_counter() - t0)
        centre = np.round(0.5 * (np.asarray(lo_W) + np.asarray(hi_W)), 3).tolist()
        return IkResult(None, Reason.IK_FAILED,
                        f"no collision-free IK for the tool at {centre} after {len(seeds)} "
                        "seeds", time.perf_counter() - t0)

    def _beyond_reach(self, planning: PlanningPlant, lo_W: FloatArray, hi_W: FloatArray,
                      offset_m: float) -> str | None:
        """Why a target box is out of the arm's reach, or None: a hopeless IK fails in
        microseconds instead of running every restart (about 0.1 s)."""
        reach = planning.parts.robot.reach_m
        if reach <= 0.0:
            return None
        plant, inst = planning.plant, planning.parts.robot_instance
        shoulder = plant.GetJointByName(planning.parts.robot.arm_joints[0], inst)
        p_WS = shoulder.frame_on_child().CalcPoseInWorld(planning.plant_context).translation()
        nearest = np.clip(p_WS, lo_W, hi_W)
        distance = float(np.linalg.norm(nearest - p_WS)) - offset_m
        # 2 % above the sampled reach, which approaches the true reach from below.
        if distance <= 1.02 * reach:
            return None
        return (f"the tool target {np.round(nearest, 3).tolist()} is {distance:.2f} m from the "
                f"shoulder, beyond the arm's reach of {reach:.2f} m")

    def cartesian(self, state: WorldState, q_start: FloatArray, X_WT_end: RigidTransform, *,
                  held: HeldObject | None = None, steps: int = 8, speed_m_s: float = 0.05,
                  min_distance_m: float = 0.0) -> MotionResult:
        """A straight tool-frame line from the tool pose at ``q_start`` to ``X_WT_end``.

        Each point is reached by Newton steps from the previous one (see
        :mod:`mosaic_spec.motion._newton_ik`), and by the full IK where those do not
        converge or a clearance is asked for; joints may not jump between points. The
        line takes ``length / speed_m_s``, or longer where a joint's velocity limit
        (the settings' share of it) asks for more.
        """
        t0 = time.perf_counter()
        X_start = self.tool_pose(state, q_start)
        poses = straight_line_poses(X_start, X_WT_end, steps)
        rng = np.random.default_rng(0)  # deterministic: restarts are not used along a line
        planning = self._plants.get(state, held)
        q_prev = np.asarray(q_start, dtype=float)
        knots = [q_prev]
        for X in poses:
            q_next = None
            if min_distance_m <= 0.0:
                with phase("ik"):
                    q_next = newton_pose_ik(planning, q_prev, state.q_gripper, X)
            if q_next is None:
                answer = self.ik(state, X, rng, held=held, q_seed=q_prev,
                                 min_distance_m=min_distance_m, restarts=0)
                if answer.q_arm is None:
                    return MotionResult(None, Reason.IK_FAILED,
                                        f"the straight tool path breaks off at "
                                        f"{np.round(X.translation(), 3).tolist()}: "
                                        f"{answer.message}", time.perf_counter() - t0)
                q_next = answer.q_arm
            jump = float(np.max(np.abs(q_next - q_prev)))
            if jump > 0.5:
                return MotionResult(None, Reason.IK_FAILED,
                                    "the straight tool path needs a joint to flip "
                                    f"({jump:.2f} rad in one step)", time.perf_counter() - t0)
            knots.append(q_next)
            q_prev = q_next
        length = float(np.linalg.norm(X_WT_end.translation() - X_start.translation()))
        v_max, _ = self._limits(planning)
        joint_travel = np.sum(np.abs(np.diff(np.array(knots), axis=0)), axis=0)
        # 1.5: the line's knots are eased by the command's interpolation, whose peak speed
        # is about half again its mean.
        duration = max(0.3, length / speed_m_s, 1.5 * float(np.max(joint_travel / v_max)))
        times = np.linspace(0.0, duration, len(knots))
        return MotionResult(JointTrajectory(times, np.array(knots), len(q_prev)),
                            solve_time_s=time.perf_counter() - t0)

    def plan(self, state: WorldState, q_goal: FloatArray, *, held: HeldObject | None = None,
             q_start: FloatArray | None = None, max_duration_s: float = 6.0,
             via: list[FloatArray] | None = None) -> MotionResult:
        """A collision-free arm trajectory from the state's arm (or ``q_start``) to ``q_goal``.

        Tries, in order, joint paths that are cheap to check: through ``via`` when given,
        the straight line, and a detour through a configuration with the tool half-way and
        20 cm higher. The first that keeps its clearance everywhere (checked every
        ``path_step_rad``) is timed by the joint limits. Only when none is clear does
        KinematicTrajectoryOptimization run (with duration and path-length costs and
        minimum-distance constraints), warm-started from those paths, and its result is
        checked densely. Measured on the shipped tasks, the cheap paths serve most calls,
        in tens of milliseconds against about a second for the optimiser.

        Returns:
            An arm-only trajectory (gripper columns are appended by the skill).
        """
        t0 = time.perf_counter()
        q0 = np.asarray(state.q_arm if q_start is None else q_start, dtype=float)
        q1 = np.asarray(q_goal, dtype=float)
        if np.max(np.abs(q1 - q0)) < 1e-4:
            still = JointTrajectory(np.array([0.0, 0.2]), np.vstack([q0, q1]), len(q0))
            return MotionResult(still, solve_time_s=time.perf_counter() - t0)
        planning = self._plants.get(state, held)
        checker = ClearanceChecker(planning, state.q_gripper)
        tried: list[str] = []
        guesses: list[list[FloatArray]] = []
        for name, path in self._candidate_paths(state, q0, q1, held, via):
            with phase("collision"):
                check = checker.path(path, clearance_m=self.settings.min_distance_m,
                                     end_clearance_m=self.settings.check_distance_m,
                                     end_zone_rad=self.settings.end_zone_rad,
                                     step_rad=self.settings.path_step_rad)
            if check.ok:
                _log.debug("motion: the %s joint path is clear (%.1f mm)", name,
                           check.distance_m * 1000)
                traj = time_path(path, *self._limits(planning))
                return MotionResult(traj, solve_time_s=time.perf_counter() - t0)
            # The optimiser starts from via (or the line), then from the lifted detour.
            if name in ("given", "lifted") or (name == "straight" and not via):
                guesses.append(path[1:-1])
            tried.append(f"the {name} path brings {check.pair} within "
                         f"{check.distance_m * 1000:.1f} mm at {check.fraction:.0%} of the way")
        message = "; ".join(tried)
        if not self.settings.kto_fallback:
            return MotionResult(None, Reason.TRAJOPT_FAILED, message, time.perf_counter() - t0)
        for waypoints in guesses:
            with phase("kto"):
                optimised, why = solve_kto(planning, self.settings, state.q_gripper, q0, q1,
                                           waypoints, max_duration_s)
            if optimised is None:
                message = why
                continue
            with phase("collision"):
                ok, why = self.check_path(state, optimised, held)
            if ok:
                return MotionResult(optimised, solve_time_s=time.perf_counter() - t0)
            message = f"the optimised path fails the dense check: {why}"
        return MotionResult(None, Reason.TRAJOPT_FAILED, message, time.perf_counter() - t0)

    def _candidate_paths(self, state: WorldState, q0: FloatArray, q1: FloatArray,
                         held: HeldObject | None, via: list[FloatArray] | None
                         ) -> Iterator[tuple[str, list[FloatArray]]]:
        """Joint paths worth a clearance check, cheapest first; each detour costs an IK.

        Tabletop motions are mostly blocked from below (the table, the object beside the
        target), so the detours go up: over the middle, down onto the goal from above, and
        up from the start, across, and down.
        """
        if via:
            yield "given", [q0, *via, q1]
        yield "straight", [q0, q1]
        lifted = self._lifted_via(state, q0, q1, held)
        if lifted is not None:
            yield "lifted", [q0, lifted, q1]
        above_goal = self._raised(state, q1, held)
        if above_goal is not None:
            yield "down-onto-goal", [q0, above_goal, q1]
            above_start = self._raised(state, q0, held)
            if above_start is not None:
                yield "up-across-down", [q0, above_start, above_goal, q1]

    def _raised(self, state: WorldState, q: FloatArray, held: HeldObject | None,
                rise_m: float = 0.1) -> FloatArray | None:
        """The arm with the tool ``rise_m`` straight above where it is at ``q``, or None."""
        X = self.tool_pose(state, q)
        X_up = RigidTransform(X.rotation(), X.translation() + np.array([0.0, 0.0, rise_m]))
        answer = self.ik(state, X_up, np.random.default_rng(0), held=held, q_seed=q,
                         position_tol_m=0.01, angle_tol_rad=0.1, restarts=0)
        return answer.q_arm

    def _limits(self, planning: PlanningPlant) -> tuple[FloatArray, FloatArray]:
        """Velocity and acceleration limits of the arm joints for timed paths."""
        arm = planning.arm_indices()
        plant = planning.plant
        v = np.asarray(plant.GetVelocityUpperLimits())[arm]
        v = self.settings.velocity_fraction * np.where(np.isfinite(v), v, 1.0)
        a = np.asarray(plant.GetAccelerationUpperLimits())[arm]
        a = np.where(np.isfinite(a), a, self.settings.acceleration_rad_s2)
        return v, a

    def _lifted_via(self, state: WorldState, q0: FloatArray, q1: FloatArray,
                    held: HeldObject | None) -> FloatArray | None:
        """A configuration with the tool half-way and 20 cm higher, in between orientations:
        a warm start for when the straight joint-space guess sweeps through the table."""
        X0, X1 = self.tool_pose(state, q0), self.tool_pose(state, q1)
        (X_mid,) = straight_line_poses(X0, X1, 2)[:1]
        p = X_mid.translation() + np.array([0.0, 0.0, 0.2])
        answer = self.ik(state, RigidTransform(X_mid.rotation(), p), np.random.default_rng(0),
                         held=held, q_seed=0.5 * (q0 + q1), position_tol_m=0.05,
                         angle_tol_rad=0.4, restarts=2)
        return answer.q_arm
