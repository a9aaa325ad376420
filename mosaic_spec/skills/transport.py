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

from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.sdk import (
    CompiledCondition,
    Connector,
    Detach,
    Failure,
    Free,
    HeldObject,
    Hold,
    Motion,
    Reason,
    Release,
    RigidTransform,
    Step,
    Straight,
    Target,
    Theta,
    WorldState,
    pose_to_rigid_transform,
    rigid_transform_to_pose,
    state_distance,
)
from mosaic_spec.skills.declarations import TransportParams

if TYPE_CHECKING:
    from mosaic_spec.sdk import IkResult

__all__ = ["Transport", "TransportParams"]


class Transport(Connector[TransportParams]):
    """Carry a held object along a collision-free motion and release it at a target.

    Its parameter space is the declaration's (the release height), and ``sample_theta``
    draws it uniformly: the defaults of the base class.
    """

    @property
    def obj(self) -> str:
        """The object carried (resolved when the library leaves it out)."""
        return self.p.object

    @property
    def region(self) -> str:
        """The region released into for condition targets (resolved likewise)."""
        return self.p.region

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
        p = self.p
        X_TO = pose_to_rigid_transform(held.X_TO)
        if isinstance(target, WorldState):
            X_WO = pose_to_rigid_transform(target.X_WO[self.obj])
            X_WO = RigidTransform(X_WO.rotation(), X_WO.translation() + np.array([0.0, 0.0, 0.02]))
            return self.context.ik(start, X_WO @ X_TO.inverse(), rng, held=held)
        box = self.context.geometry.regions[self.region]
        lo = np.append(box.lo[:2] + p.region_margin_m, box.hi[2] + theta["height_m"])
        hi = np.append(np.maximum(lo[:2], box.hi[:2] - p.region_margin_m),
                       box.hi[2] + theta["height_m"] + 0.02)
        seed = None
        if restarts_only:
            seed = start.q_arm + rng.normal(0.0, 0.8, len(start.q_arm))
        return self.context.ik_in_box(start, rng, p_TQ=X_TO.translation(), lo_W=lo, hi_W=hi,
                                      axis_T=X_TO.rotation().matrix()[:, 2],
                                      axis_W=np.array([0.0, 0.0, 1.0]),
                                      angle_tol_rad=0.05, held=held, q_seed=seed)

    def _steps(self, start: WorldState, q_release: np.ndarray,
               X_TO: RigidTransform) -> list[Step]:
        """The motion table from the release configuration: carry there, open, retreat up."""
        X_WT_release = self.context.tool_pose(start, q_release)
        rise = np.array([0.0, 0.0, self.p.retreat_m])
        X_WT_retreat = RigidTransform(X_WT_release.rotation(), X_WT_release.translation() + rise)
        return [Free("carrying", q_arm=q_release),
                Hold(0.2),
                Release(self.context.robot.release_opening_m, 0.3),
                Hold(0.5),
                Detach(rigid_transform_to_pose(X_WT_release @ X_TO)),
                Straight("retreat", X_WT_retreat, speed_m_s=0.15),
                Hold(0.2)]

    # -- the stages -----------------------------------------------------------------------

    def motion(self, start: WorldState | None, target: Target | None, theta: Theta,
               rng: np.random.Generator) -> Motion | Failure:
        """The release configuration by IK, then the table: carry, open, retreat."""
        assert start is not None and target is not None  # a connector's call
        X_TO = self.context.tool_pose(start).inverse() @ pose_to_rigid_transform(
            start.X_WO[self.obj])
        held = HeldObject(self.obj, rigid_transform_to_pose(X_TO))
        release = self._release(start, target, theta, held, rng)
        if release.q_arm is None:
            return Failure(Reason.IK_FAILED, f"release: {release.message}")
        planned = Motion.compose(self.context, start, self._steps(start, release.q_arm, X_TO),
                                 rng, touching=(self.obj,))
        if isinstance(planned, Failure) and planned.reason is Reason.TRAJOPT_FAILED:
            # No carrying motion: a second release configuration, from a random seed, often
            # has an easy path.
            second = self._release(start, target, theta, held, rng, restarts_only=True)
            if second.q_arm is not None:
                planned = Motion.compose(self.context, start,
                                         self._steps(start, second.q_arm, X_TO), rng,
                                         touching=(self.obj,))
        return planned

    def judge(self, start: WorldState, target: Target | None, motion: Motion,
              end: WorldState) -> tuple[Reason, str] | None:
        """The carried object's part of a condition holds, or it landed at the state's pose."""
        if isinstance(target, CompiledCondition):
            # Of a goal over several objects, the part about the one carried (its region);
            # the planner tells a part from the whole goal.
            part = target.about(self.obj)
            if not part.holds(end):
                return (Reason.TARGET_MISSED, f"after the release the target '{part.text}' "
                                              f"does not hold (distance {part.distance(end):.3f})")
        elif isinstance(target, WorldState):
            miss = float(np.linalg.norm(end.position(self.obj) - target.position(self.obj)))
            if miss > self.p.match_tolerance_m or end.grasped != target.grasped:
                return (Reason.TARGET_MISSED,
                        f"'{self.obj}' landed {miss * 100:.1f} cm from the target "
                        f"(distance {state_distance(end, target):.3f})")
        return None
