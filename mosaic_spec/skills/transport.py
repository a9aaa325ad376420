"""Transport (connector): carry a held object to a target and release it there.

Physically: from a state in which the gripper holds the object, a
KinematicTrajectoryOptimization motion carries it (the object is welded to the
tool frame in the planning plant, so its collisions count) to a release pose
above the target, the jaws open, the object drops the last few centimetres,
and the arm retreats.

Roles: connector. Targets: a condition (the release point is sampled inside
``params.region``; when the library leaves it out, the region the goal puts the
object in) or a world state (released just above the object's pose in it). Towards a
goal over several objects, the call succeeds when the carried object's part of it
holds (``CompiledCondition.about``). When the library leaves ``object`` out and the goal
places several objects, there is one instance per movable one (``transport[can]``).

Reasons it returns:
    not_applicable: nothing (or something else) is held in the start state.
    ik_failed: no collision-free release or retreat configuration.
    trajopt_failed: no collision-free carrying motion.
    collision: the simulated arm or the carried object hit something.
    disturbed: an object marked ``movable: false`` moved.
    target_missed: after the release the target does not hold (e.g. the plate bounced out).
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.sdk import (
    CommandBuilder,
    CompiledCondition,
    Connector,
    HeldObject,
    Reason,
    RigidTransform,
    SkillResult,
    Target,
    Theta,
    ThetaSpace,
    WorldState,
    pose_to_rigid_transform,
    rigid_transform_to_pose,
    state_distance,
)
from mosaic_spec.skills.declarations import TransportParams, transport_theta_space

if TYPE_CHECKING:
    from mosaic_spec.motion.planner import IkResult

__all__ = ["Transport", "TransportParams"]


class Transport(Connector[TransportParams]):
    """Carry a held object along a collision-free motion and release it at a target."""

    @property
    def obj(self) -> str:
        """The object carried (resolved when the library leaves it out)."""
        return str(self.p.object)

    @property
    def region(self) -> str:
        """The region released into for condition targets (resolved likewise)."""
        return str(self.p.region)

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Height of the release above the region's top, metres."""
        return {"height_m": float(rng.uniform(*self.p.release_above_top_m))}

    def theta_space(self) -> ThetaSpace:
        """The range :meth:`sample_theta` draws from (declared without Drake)."""
        return transport_theta_space(self.p)

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Transport needs the object in the gripper."""
        if start.grasped != self.obj:
            held = start.grasped or "nothing"
            return (Reason.NOT_APPLICABLE,
                    f"transport carries '{self.obj}', but the gripper holds {held}")
        if isinstance(target, WorldState) and not self.p.place_on_states:
            return (Reason.NOT_APPLICABLE,
                    "transport connects to conditions only (params.place_on_states is off)")
        return None

    def _release(self, start: WorldState, target: Target, theta: Theta, held: HeldObject,
                 rng: np.random.Generator, restarts_only: bool = False) -> IkResult:
        """Arm joints at the release: the object level, its centre in the release box (for a
        condition) or at the target's pose (for a state); the rotation about the vertical is
        left to IK, which stays close to the carrying configuration."""
        p, motion = self.p, self.context.motion
        X_TO = pose_to_rigid_transform(held.X_TO)
        if isinstance(target, WorldState):
            X_WO = pose_to_rigid_transform(target.X_WO[self.obj])
            X_WO = RigidTransform(X_WO.rotation(), X_WO.translation() + np.array([0.0, 0.0, 0.02]))
            return motion.ik(start, X_WO @ X_TO.inverse(), rng, held=held)
        box = self.context.scene.geometry.regions[self.region]
        lo = np.append(box.lo[:2] + p.region_margin_m, box.hi[2] + theta["height_m"])
        hi = np.append(np.maximum(lo[:2], box.hi[:2] - p.region_margin_m),
                       box.hi[2] + theta["height_m"] + 0.02)
        seed = None
        if restarts_only:
            seed = start.q_arm + rng.normal(0.0, 0.8, len(start.q_arm))
        return motion.ik_region(start, rng, p_TQ=X_TO.translation(), lo_W=lo, hi_W=hi,
                                axis_T=X_TO.rotation().matrix()[:, 2],
                                axis_W=np.array([0.0, 0.0, 1.0]),
                                angle_tol_rad=0.05, held=held, q_seed=seed)

    def connect(self, start: WorldState, target: Target, theta: Theta,
                rng: np.random.Generator) -> SkillResult:
        """Carry the held object to the target and let go."""
        t0 = time.perf_counter()
        refused = self.precheck(start, target)
        if refused is not None:
            return SkillResult.failure(self.name, refused[0], refused[1], start, theta)
        p, motion = self.p, self.context.motion
        X_WT = motion.tool_pose(start)
        X_TO = X_WT.inverse() @ pose_to_rigid_transform(start.X_WO[self.obj])
        held = HeldObject(self.obj, rigid_transform_to_pose(X_TO))
        release = self._release(start, target, theta, held, rng)
        if release.q_arm is None:
            return SkillResult.failure(self.name, Reason.IK_FAILED, f"release: {release.message}",
                                       start, theta, time.perf_counter() - t0)
        carry = motion.plan(start, release.q_arm, held=held)
        if carry.trajectory is None:
            # A second release configuration, from a random seed, often has an easy path.
            second = self._release(start, target, theta, held, rng, restarts_only=True)
            if second.q_arm is not None:
                release = second
                carry = motion.plan(start, second.q_arm, held=held)
        if carry.trajectory is None or release.q_arm is None:
            return SkillResult.failure(self.name, Reason.TRAJOPT_FAILED,
                                       f"carrying: {carry.message}", start, theta,
                                       time.perf_counter() - t0)
        q_release = release.q_arm
        X_WT_release = motion.tool_pose(start, q_release)
        X_WO_release = rigid_transform_to_pose(X_WT_release @ X_TO)
        dropped = start.with_objects(**{self.obj: X_WO_release}).replace(grasped=None)
        rise = np.array([0.0, 0.0, p.retreat_m])
        X_WT_retreat = RigidTransform(X_WT_release.rotation(), X_WT_release.translation() + rise)
        retreat = motion.cartesian(dropped, q_release, X_WT_retreat, speed_m_s=0.15)
        if retreat.trajectory is None:
            return SkillResult.failure(self.name, Reason.IK_FAILED, f"retreat: {retreat.message}",
                                       start, theta, time.perf_counter() - t0)
        opening = self.context.robot.release_opening_m
        command = (CommandBuilder(start.q_arm, start.q_gripper)
                   .move(carry.trajectory)
                   .hold(0.2)
                   .grip(opening, 0.3)
                   .hold(0.5)
                   .move(retreat.trajectory)
                   .hold(0.2)
                   .build())
        solve_time = time.perf_counter() - t0
        rollout = self.context.rollout(start, command, touching=(self.obj,))
        if not rollout.ok:
            return SkillResult.rollout_failed(self.name, start, theta, solve_time, rollout,
                                              command)
        end = rollout.end
        if isinstance(target, CompiledCondition):
            # Of a goal over several objects, the part about the one carried (its region);
            # the planner tells a part from the whole goal.
            target = target.about(self.obj)
            if not target.holds(end):
                return SkillResult.failure(
                    self.name, Reason.TARGET_MISSED,
                    f"after the release the target '{target.text}' does not hold (distance "
                    f"{target.distance(end):.3f})", start, theta, solve_time, rollout, command)
        else:
            miss = float(np.linalg.norm(end.position(self.obj) - target.position(self.obj)))
            if miss > p.match_tolerance_m or end.grasped != target.grasped:
                return SkillResult.failure(
                    self.name, Reason.TARGET_MISSED,
                    f"'{self.obj}' landed {miss * 100:.1f} cm from the target "
                    f"(distance {state_distance(end, target):.3f})", start, theta, solve_time,
                    rollout, command)
        return SkillResult.success(self.name, start, command, rollout, theta, solve_time)
