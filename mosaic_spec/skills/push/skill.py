"""Push (generator and connector): slide a plate across the table with the closed gripper.

Physically: the jaws close and the tool points straight down, its fingertips 1 cm
above the table top, so the fingers (a 3 x 3 cm square prism) meet the rim of the
2 cm plate. The arm moves (KTO) above a contact point behind the plate as seen
from the target and descends; then a controller names pusher positions at 10 Hz
from the plate's pose: the learned diffusion policy (``policy: diffusion``, the
default, trained by ``mosaic train push``) or the scripted MPC expert that made its
demonstrations (``policy: scripted``). A named point far from the last one is
reached by lifting over the plate. When the plate is within ``stop_tolerance_m`` of
the target, or the step budget is spent, the pusher backs off and lifts. Every push
is one closed-loop physics rollout.

Roles:
    connector: towards the target's plate pose (a world state), or towards the pose
        nearest the plate that satisfies a condition target (sampled on the table).
    generator: towards a target sampled on the table (``theta``); the island is
        where the plate actually ended.

Only straight pushes that are free are tried (``_private.PushSpace``): the target,
the plate's path and the pusher's clear of fixtures and other objects, by
``clearance_m``; sampled targets are drawn until one is. A condition that no pose
on the table satisfies (the goal "in the bin") is refused by the precheck, and
both answers are cached, so the planner spends no call on them.

Assumptions: the object is a flat cylinder lying on a box fixture; the closed jaws
are the pusher (tool +z out of the flange); the plate is axisymmetric, so its yaw
is neither controlled nor checked.

Reasons it returns:
    not_applicable: the plate is held or not lying flat on the fixture, the target
        holds it or is off the fixture, something stands in the straight push (named),
        or no table pose satisfies a condition target.
    ik_failed: no IK for the first contact point, or along the push (out of reach).
    trajopt_failed: no collision-free motion to the first contact point.
    collision: the arm touched something but the plate, or another object moved.
    disturbed: an object marked ``movable: false`` moved.
    object_dropped: the plate fell off the table.
    target_missed: the push ended farther than ``tolerance_m`` from the target
        (connector), or the plate moved less than ``min_progress_m`` (generator).
    timeout: the rollout exceeded its wall-time or simulated-time bound.
"""

from __future__ import annotations

import math
import time

import numpy as np

from mosaic_spec.errors import PluginError
from mosaic_spec.geometry import rotation_from_quat, yaw_of
from mosaic_spec.sdk import (
    CompiledCondition,
    Connector,
    ContactRules,
    Generator,
    Reason,
    Role,
    SkillContext,
    SkillResult,
    Target,
    Theta,
    WorldState,
)
from mosaic_spec.skills.declarations import PushParams
from mosaic_spec.skills.push._private import (
    PushController,
    PushSettings,
    PushSpace,
    target_box,
)
from mosaic_spec.skills.push.executor import PushExecutor

__all__ = ["Push", "PushParams"]

# Draws of a generator target before one with a free straight push is given up on.
_TARGET_DRAWS = 32


class Push(Generator[PushParams], Connector[PushParams]):
    """Push a plate on the table with the closed gripper, by diffusion policy or MPC expert."""

    _executor: PushExecutor | None = None
    _controller: PushController | None = None
    _space: PushSpace | None = None

    def __init__(self, name: str, context: SkillContext, params: PushParams,
                 roles: tuple[Role, ...]) -> None:
        super().__init__(name, context, params, roles)
        self.obj, self.fixture = self.p.object, self.p.fixture  # resolved by the base class
        # Whether some table pose satisfies a condition, by condition and the other
        # objects' poses (1 cm): the planner asks about the goal for every node.
        self._reachable_conditions: dict[tuple[object, ...], bool] = {}

    @property
    def executor(self) -> PushExecutor:
        """The closed-loop executor on this skill's scene (built on first use)."""
        if self._executor is None:
            settings = PushSettings(stop_tolerance_m=self.p.stop_tolerance_m,
                                    max_ticks=self.p.max_ticks)
            self._executor = PushExecutor(self.context, self.obj, self.fixture, settings)
        return self._executor

    @property
    def space(self) -> PushSpace:
        """The free-space test of straight pushes (built on first use)."""
        if self._space is None:
            ex = self.executor
            self._space = PushSpace(self.context.geometry, self.obj, self.fixture,
                                    ex.radius, ex.contact_distance, ex.settings.approach_gap_m,
                                    self.p.clearance_m, self.context.robot.hand.hand_radius_m)
        return self._space

    def controller(self) -> PushController:
        """The policy or the expert; the checkpoint is loaded on first use.

        Raises:
            SpecError: The checkpoint file does not exist (located in the library).
            PluginError: The file is not a push-policy checkpoint.
        """
        if self._controller is None:
            if self.p.policy == "scripted":
                from mosaic_spec.learning.push.expert import ScriptedExpert

                self._controller = ScriptedExpert(
                    contact_distance_m=self.executor.contact_distance)
            else:
                from mosaic_spec.learning.push.policy import DiffusionController, load_policy

                path = self.params_file("checkpoint", what="checkpoint")
                try:
                    policy = load_policy(path)
                except (ValueError, RuntimeError, KeyError, TypeError) as exc:
                    raise PluginError(f"{path}: cannot load the push policy: {exc}") from exc
                self._controller = DiffusionController(policy)
        return self._controller

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """A target on the table as fractions of the target region, and a yaw (the declared
        space, ``push_theta_space``): the first of up to 32 draws whose straight push from
        the task's start is free."""
        start = self.context.start_state()
        theta: Theta = {}
        for _ in range(_TARGET_DRAWS):
            theta = {"u": float(rng.uniform()), "v": float(rng.uniform()),
                     "yaw": float(rng.uniform(-math.pi, math.pi))}
            if self.space.blocked(start, self._generator_goal(theta)[:2]) is None:
                break
        return theta

    def _generator_goal(self, theta: Theta) -> np.ndarray:
        ex = self.executor
        lo, hi = target_box(ex.face, ex.radius, self.p.overhang_edges, self.p.max_overhang_m)
        return np.array([lo[0] + theta["u"] * (hi[0] - lo[0]),
                         lo[1] + theta["v"] * (hi[1] - lo[1]), theta["yaw"]])

    # -- checks ---------------------------------------------------------------------------

    def _resting(self, X: np.ndarray, what: str) -> str | None:
        """Why pose ``X`` is not the plate lying flat on the fixture, or None."""
        ex = self.executor
        cylinder = self.context.geometry.object_body(self.obj).cylinder
        half = 0.5 * cylinder.length if cylinder is not None else 0.0
        tilt = math.degrees(math.acos(float(np.clip(rotation_from_quat(X[3:])[2, 2], -1, 1))))
        if abs(X[2] - half - ex.face.z) > 0.01 or tilt > 10.0:
            return (f"{what} '{self.obj}' is not lying flat on '{self.fixture}' "
                    f"(z = {X[2]:.3f} m, tilt {tilt:.0f} deg)")
        if np.any(X[:2] < ex.face.lo) or np.any(X[:2] > ex.face.hi):
            return f"{what} '{self.obj}' at {np.round(X[:2], 3).tolist()} is off the table"
        return None

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Push needs the plate lying on the table, not held, and a target on the table."""
        obj = self.obj
        if isinstance(target, CompiledCondition):
            target = target.about(obj)  # of a goal over several objects, the plate's part
        if start.grasped is not None:
            return (Reason.NOT_APPLICABLE,
                    f"push needs free hands, but the gripper holds '{start.grasped}'")
        why = self._resting(np.asarray(start.X_WO[obj]), "the start's")
        if why is None and isinstance(target, WorldState):
            if target.grasped is not None:
                why = f"the target holds '{target.grasped}'; a push cannot grasp"
            else:
                why = self._resting(np.asarray(target.X_WO[obj]), "the target's")
            if why is None:
                why = self.space.blocked(start, np.asarray(target.X_WO[obj][:2]))
        elif why is None and isinstance(target, CompiledCondition) \
                and not self._some_pose_satisfies(start, target):
            why = f"no pose of '{obj}' on '{self.fixture}' satisfies '{target.text}'"
        return None if why is None else (Reason.NOT_APPLICABLE, why)

    def _some_pose_satisfies(self, start: WorldState, target: CompiledCondition) -> bool:
        """Whether any plate pose a push can reach (a 24 x 24 grid over the target area,
        the other objects where ``start`` has them) satisfies the condition; cached."""
        obj = self.obj
        key = (target.text, tuple((n, tuple(np.round(X[:3], 2)))
                                  for n, X in sorted(start.X_WO.items()) if n != obj))
        if key not in self._reachable_conditions:
            ex = self.executor
            lo, hi = target_box(ex.face, ex.radius, self.p.overhang_edges,
                                self.p.max_overhang_m)
            X = np.array(start.X_WO[obj], dtype=float)
            found = False
            for x in np.linspace(lo[0], hi[0], 24):
                for y in np.linspace(lo[1], hi[1], 24):
                    X[:2] = (x, y)
                    if target.holds(start.with_objects(**{obj: X})):
                        found = True
                        break
                if found:
                    break
            self._reachable_conditions[key] = found
        return self._reachable_conditions[key]

    def _condition_target(self, start: WorldState, target: CompiledCondition,
                          rng: np.random.Generator) -> np.ndarray | None:
        """The sampled table pose nearest the plate that satisfies a condition target."""
        ex, obj = self.executor, self.obj
        lo, hi = target_box(ex.face, ex.radius, self.p.overhang_edges, self.p.max_overhang_m)
        X = np.array(start.X_WO[obj], dtype=float)
        best, best_d = None, math.inf
        for xy in rng.uniform(lo, hi, size=(256, 2)):
            X[:2] = xy
            if target.holds(start.with_objects(**{obj: X})) \
                    and self.space.blocked(start, xy) is None:
                d = float(np.linalg.norm(xy - start.X_WO[obj][:2]))
                if d < best_d:
                    best, best_d = np.array([xy[0], xy[1], yaw_of(X[3:])]), d
        return best

    # -- the stages -----------------------------------------------------------------------

    def run(self, start: WorldState | None, target: Target | None, theta: Theta,
            rng: np.random.Generator) -> SkillResult:
        """Towards the target's plate pose (a connector's call, prechecked) or the target
        ``theta`` names (a generator's; the island is where the plate ends), in one
        closed-loop rollout: the controller names the motion tick by tick, so this stage
        replaces the motion table, the rollout and the judgement."""
        if target is None:
            return self._generated(start or self.context.start_state(), theta, rng)
        assert start is not None
        if isinstance(target, WorldState):
            X = target.X_WO[self.obj]
            goal = np.array([X[0], X[1], yaw_of(X[3:])])
        else:
            found = self._condition_target(start, target.about(self.obj), rng)
            if found is None:
                return self.refuse(start, theta, (Reason.NOT_APPLICABLE,
                                                  f"no pose of '{self.obj}' on the table "
                                                  f"satisfies '{target.text}'"))
            goal = found
        return self._push(start, goal, theta, rng, connector=True)

    def _generated(self, start: WorldState, theta: Theta,
                   rng: np.random.Generator) -> SkillResult:
        """Push the plate towards the target ``theta`` names; the island is where it ends."""
        goal = self._generator_goal(theta)
        refused = self.precheck(start, target=start)
        if refused is None and np.linalg.norm(goal[:2] - start.X_WO[self.obj][:2]) \
                < 2 * self.p.min_progress_m:
            refused = (Reason.NOT_APPLICABLE,
                       f"the sampled target {np.round(goal[:2], 3).tolist()} is where "
                       f"'{self.obj}' already lies")
        if refused is None and (blocked := self.space.blocked(start, goal[:2])) is not None:
            refused = (Reason.NOT_APPLICABLE, blocked)
        if refused is not None:
            return self.refuse(start, theta, refused)
        return self._push(start, goal, theta, rng, connector=False)

    def _push(self, start: WorldState, goal: np.ndarray, theta: Theta,
              rng: np.random.Generator, *, connector: bool) -> SkillResult:
        t0 = time.perf_counter()
        obj = self.obj
        others = tuple(n for n in start.X_WO if n != obj)
        rules = ContactRules(robot_may_touch=(obj,), objects_must_stay=others)
        out = self.executor.run(start, goal, self.controller(), rng, approach=True,
                                rules=rules)
        solve = out.solve_time_s
        theta = {**theta, "target_x": float(goal[0]), "target_y": float(goal[1]),
                 "target_yaw": float(goal[2])}
        rollout, command = out.rollout, (out.rollout.command if out.rollout else None)
        if rollout is None:
            assert out.reason is not None
            return SkillResult.failure(self.name, out.reason, out.message, start, theta,
                                       time.perf_counter() - t0)
        if not rollout.ok:
            return SkillResult.rollout_failed(self.name, start, theta, solve, rollout,
                                              command)
        if out.reason is not None:
            return SkillResult.failure(self.name, out.reason, out.message, start, theta, solve,
                                       rollout, command)
        end = rollout.end.X_WO[obj]
        error = float(np.linalg.norm(end[:2] - goal[:2]))
        moved = float(np.linalg.norm(end[:2] - start.X_WO[obj][:2]))
        ticks = f"{len(out.actions)} ticks of {self.p.max_ticks}"
        if connector and error > self.p.tolerance_m:
            return SkillResult.failure(
                self.name, Reason.TARGET_MISSED,
                f"'{obj}' ended {error * 100:.1f} cm from the target (tolerance "
                f"{self.p.tolerance_m * 100:.0f} cm) after {ticks}", start, theta, solve,
                rollout, command)
        if not connector and moved < self.p.min_progress_m:
            return SkillResult.failure(
                self.name, Reason.TARGET_MISSED,
                f"'{obj}' moved only {moved * 100:.1f} cm in {ticks}", start, theta, solve,
                rollout, command)
        assert command is not None
        return SkillResult.success(self.name, start, command, rollout, theta, solve)
