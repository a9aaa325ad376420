"""Rearrange (connector): move other objects out of the way, by pick and place from above.

Physically: for each movable object that must move, the gripper comes down
over it with the tool pointing down and the jaws open wider than the object,
closes, lifts it, carries it to its new pose, sets it down and lets go.
Objects that are not being moved must stay where they are.

Roles: connector. Targets: a world state (every movable object, except those in
``params.exclude``, is moved to its pose there) or a condition (the objects in
``params.objects`` are moved to sampled spots in ``params.parking_region``
until the condition holds).

Assumptions: the moved objects are upright cylinders or boxes narrower than the
open gripper (10 cm), standing on a fixture.

Reasons it returns:
    not_applicable: nothing needs to move, or an object is too wide or not movable.
    ik_failed: no collision-free configuration above, at, or over the new spot.
    trajopt_failed: no collision-free motion between them.
    collision: the simulated arm touched something else, or disturbed a still object.
    object_dropped: the object slipped from the gripper on the way.
    target_missed: an object did not end within tolerance of its new pose.
"""

from __future__ import annotations

import time
from typing import ClassVar

import numpy as np
from pydantic import Field
from pydrake.math import RigidTransform, RotationMatrix

from mosaic_spec.reasons import Reason
from mosaic_spec.registry import SKILLS
from mosaic_spec.scene.compiler import HeldObject, pose_to_rigid_transform, rigid_transform_to_pose
from mosaic_spec.sim.rollout import ContactRules
from mosaic_spec.skills.base import (
    Connector,
    Role,
    SkillParams,
    SkillResult,
    Target,
    Theta,
    ThetaRange,
    ThetaSpace,
)
from mosaic_spec.skills.command_builder import CommandBuilder
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState

__all__ = ["Rearrange", "RearrangeParams"]


class RearrangeParams(SkillParams):
    """Parameters of ``rearrange``."""

    exclude: tuple[str, ...] = ("plate",)
    """Objects this skill never moves (other skills handle them)."""
    objects: tuple[str, ...] = ()
    """For a condition target: the objects to move (all movable, not excluded, if empty)."""
    parking_region: str | None = None
    """For a condition target: region where moved objects are put down."""
    position_tol_m: float = Field(0.03, gt=0)
    """An object within this distance of its new pose counts as placed, metres."""
    lift_m: float = Field(0.1, gt=0)
    """Height objects are lifted while carried, metres."""
    grip_height_m: float = Field(0.02, ge=0)
    """Height of the tool centre above the object's centre when grasping, metres."""


@SKILLS.register("rearrange")
class Rearrange(Connector[RearrangeParams]):
    """Move movable objects to new poses by top-down pick and place."""

    Params: ClassVar[type[SkillParams]] = RearrangeParams
    supported_roles: ClassVar[tuple[Role, ...]] = ("connector",)

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Where in the parking region an object goes (fractions), for condition targets."""
        return {"u": float(rng.uniform()), "v": float(rng.uniform()),
                "yaw": float(rng.uniform(-np.pi / 2, np.pi / 2))}

    def theta_space(self) -> ThetaSpace:
        """The ranges :meth:`sample_theta` draws from."""
        return {"u": ThetaRange(0.0, 1.0), "v": ThetaRange(0.0, 1.0),
                "yaw": ThetaRange(-np.pi / 2, np.pi / 2)}

    def _movable(self) -> list[str]:
        objects = self.context.scene.loaded.task.scene.objects
        return [n for n, o in objects.items() if o.movable and n not in self.p.exclude]

    def _goals(self, start: WorldState, target: Target, theta: Theta) -> dict[str, np.ndarray]:
        if isinstance(target, WorldState):
            return {n: target.X_WO[n] for n in self._movable()
                    if np.linalg.norm(target.position(n) - start.position(n))
                    > self.p.position_tol_m}
        names = self.p.objects or self._movable()
        if self.p.parking_region is None:
            return {}
        box = self.context.scene.geometry.regions[self.p.parking_region]
        goals = {}
        for k, name in enumerate(names):
            X = start.X_WO[name].copy()
            u = (theta["u"] + 0.37 * k) % 1.0
            X[:2] = box.lo[:2] + np.array([u, theta["v"]]) * (box.hi[:2] - box.lo[:2])
            goals[name] = X
        return goals

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Nothing to do, or a target that asks to move an excluded object."""
        if start.grasped is not None:
            return Reason.NOT_APPLICABLE, f"the gripper is holding '{start.grasped}'"
        if not isinstance(target, WorldState) and self.p.parking_region is None:
            return (Reason.NOT_APPLICABLE,
                    "a condition target needs params.parking_region to put objects in")
        if isinstance(target, WorldState):
            fixed = [n for n in start.X_WO if n not in self._movable()
                     and np.linalg.norm(target.position(n) - start.position(n))
                     > self.p.position_tol_m]
            if fixed:
                return (Reason.NOT_APPLICABLE,
                        f"the target moves {', '.join(fixed)}, which rearrange does not move")
            if not self._goals(start, target, {}):
                return Reason.NOT_APPLICABLE, "no movable object differs from the target"
        return None

    def _top_grasp(self, X_WO: np.ndarray, yaw: float) -> RigidTransform:
        R = RotationMatrix.MakeZRotation(yaw) @ RotationMatrix.MakeXRotation(np.pi)
        return RigidTransform(R, X_WO[:3] + np.array([0.0, 0.0, self.p.grip_height_m]))

    def _move_one(self, builder: CommandBuilder, state: WorldState, name: str,
                  goal: np.ndarray, yaw: float, rng: np.random.Generator) -> str | None:
        """Append pick-and-place of one object; returns why not, or None."""
        motion, p = self.context.motion, self.p
        opened = state.replace(q_gripper=np.full(len(state.q_gripper), 0.05),
                               q_arm=builder.q_arm)
        X_grasp = self._top_grasp(state.X_WO[name], yaw)
        up = np.array([0.0, 0.0, p.lift_m])
        X_above = RigidTransform(X_grasp.rotation(), X_grasp.translation() + up)
        above = motion.ik(opened, X_above, rng)
        if above.q_arm is None:
            return f"above '{name}': {above.message}"
        reach = motion.plan(opened, above.q_arm)
        if reach.trajectory is None:
            return f"to '{name}': {reach.message}"
        down = motion.cartesian(opened, above.q_arm, X_grasp)
        if down.trajectory is None:
            return f"down to '{name}': {down.message}"
        q_grasp = down.trajectory.q[-1]
        X_place = self._top_grasp(goal, yaw)
        X_place_above = RigidTransform(X_place.rotation(), X_place.translation() + up)
        # While carried, the object is welded to the tool so that its collisions count.
        X_TO = X_grasp.inverse() @ pose_to_rigid_transform(state.X_WO[name])
        held = HeldObject(name, rigid_transform_to_pose(X_TO))
        carrying = opened.replace(grasped=name)
        moved = opened.with_objects(**{name: goal})
        lift = motion.cartesian(carrying, q_grasp, X_above, held=held)
        place_above = motion.ik(carrying, X_place_above, rng, q_seed=above.q_arm, held=held)
        if lift.trajectory is None or place_above.q_arm is None:
            return f"lifting or over the new spot of '{name}': {place_above.message}"
        carry = motion.plan(carrying, place_above.q_arm, q_start=above.q_arm, held=held)
        if carry.trajectory is None:
            return f"carrying '{name}': {carry.message}"
        lower = motion.cartesian(carrying, place_above.q_arm, X_place, held=held)
        if lower.trajectory is None:
            return f"setting '{name}' down: {lower.message}"
        leave = motion.cartesian(moved, lower.trajectory.q[-1], X_place_above)
        if leave.trajectory is None:
            return f"leaving '{name}': {leave.message}"
        (builder.grip(0.05, 0.3).move(reach.trajectory).move(down.trajectory)
         .grip(0.0, 0.4).hold(0.3).move(lift.trajectory).move(carry.trajectory)
         .move(lower.trajectory).grip(0.05, 0.4).hold(0.2).move(leave.trajectory))
        return None

    def connect(self, start: WorldState, target: Target, theta: Theta,
                rng: np.random.Generator) -> SkillResult:
        """Pick and place every object that must move, in one simulated rollout."""
        t0 = time.perf_counter()
        refused = self.precheck(start, target)
        if refused is not None:
            return SkillResult.failure(self.name, refused[0], refused[1], start, theta)
        goals = self._goals(start, target, theta)
        if not goals:
            return SkillResult.failure(self.name, Reason.NOT_APPLICABLE,
                                       "no parking region to move objects to", start, theta)
        builder = CommandBuilder(start.q_arm, start.q_gripper)
        state = start
        for name, goal in goals.items():
            why = self._move_one(builder, state, name, goal, theta.get("yaw", 0.0), rng)
            if why is not None:
                reason = Reason.TRAJOPT_FAILED if "optimis" in why or "Optim" in why \
                    else Reason.IK_FAILED
                return SkillResult.failure(self.name, reason, why, start, theta,
                                           time.perf_counter() - t0)
            state = state.with_objects(**{name: goal})
        command = builder.hold(0.3).build()
        solve_time = time.perf_counter() - t0
        still = [n for n in start.X_WO if n not in goals]
        rollout = self.context.sim.run(
            start, command, rules=ContactRules(robot_may_touch=tuple(goals),
                                               objects_must_stay=tuple(still)))
        if not rollout.ok:
            return SkillResult.rollout_failed(self.name, start, theta, solve_time, rollout,
                                              command)
        end = rollout.end
        for name, goal in goals.items():
            miss = float(np.linalg.norm(end.position(name) - goal[:3]))
            if miss > self.p.position_tol_m:
                return SkillResult.failure(self.name, Reason.TARGET_MISSED,
                                           f"'{name}' ended {miss * 100:.1f} cm from its new "
                                           "pose", start, theta, solve_time, rollout, command)
        if isinstance(target, CompiledCondition) and not target.holds(end):
            return SkillResult.failure(self.name, Reason.TARGET_MISSED,
                                       f"the target '{target.text}' does not hold",
                                       start, theta, solve_time, rollout, command)
        return SkillResult.success(self.name, start, command, rollout, theta, solve_time)
