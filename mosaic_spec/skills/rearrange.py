"""Rearrange (generator and connector): move other objects out of the way, by pick and place.

Physically: for each movable object that must move, the gripper comes down
over it with the tool pointing down and the jaws open wider than the object,
closes, lifts it, carries it to its new pose, sets it down and lets go.
Objects that are not being moved must stay where they are.

Roles:
    generator: proposes a *cleared* world: one of the objects it may move (theta's
        ``object``) is put down at a free spot, in ``params.parking_region`` or else
        anywhere on the fixture it stands on, clear of everything by
        ``clearance_m``. From ``state=None`` it starts at the task's start, so its
        island joins the start directly; the planner then connects from the cleared
        world to islands that need it (an edge pick behind a can). In a scene with
        nothing it may move the generator role is switched off (and logged).
    connector: targets a world state (every movable object, except those in
        ``params.exclude``, is moved to its pose there; a target that would take an
        object out of the region the goal puts it in is refused) or a condition. Towards
        a condition that puts objects it may move into regions (a goal over several
        objects: "the can in the bin"), one of them per call (theta's ``object``) is put
        into its region: set down on the face under it, or dropped into a container over
        its rim (``_placing``); the call succeeds when that object's part of the
        condition holds. Towards any other condition the objects in ``params.objects``
        are moved to sampled spots in ``params.parking_region`` until it holds.

Assumptions: the moved objects are upright cylinders or boxes narrower than the
open gripper (10 cm), standing on a fixture.

Reasons it returns:
    not_applicable: nothing needs to move, an object is too wide or not movable, there
        is no free spot to put it, or a target would take an object out of its goal
        region.
    ik_failed: no collision-free configuration above, at, or over the new spot.
    trajopt_failed: no collision-free motion between them.
    collision: the simulated arm touched something else, or disturbed a still object.
    disturbed: an object marked ``movable: false`` moved.
    object_dropped: the object slipped from the gripper on the way.
    target_missed: an object did not end within tolerance of its new pose.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from mosaic_spec.sdk import (
    CommandBuilder,
    CompiledCondition,
    Connector,
    Failure,
    Generator,
    HeldObject,
    Motion,
    Reason,
    RigidTransform,
    Role,
    RotationMatrix,
    SkillContext,
    Target,
    Theta,
    ThetaRange,
    ThetaSpace,
    WorldState,
    pose_to_rigid_transform,
    rigid_transform_to_pose,
)
from mosaic_spec.skills._placing import in_container, region_placement
from mosaic_spec.skills.declarations import RearrangeParams
from mosaic_spec.spec.compile_conditions import compile_condition
from mosaic_spec.spec.free_space import footprints_on, free_spot, plan_radius
from mosaic_spec.spec.skill_refs import goal_regions

__all__ = ["Rearrange", "RearrangeParams"]

_log = logging.getLogger(__name__)


@dataclass(frozen=True)
class _Placing:
    """What a call's judgement checks: where each moved object must end, or, for a drop into
    a container, the condition that must hold instead.

    Attributes:
        goals: The new pose of every object moved, by name (7-vectors).
        target: The condition that must hold at the end, if any (a part of the goal).
        drop_into: The container an object was dropped into, if any.
    """

    goals: dict[str, np.ndarray]
    target: CompiledCondition | None
    drop_into: str | None


def _reason(reason: Reason | None) -> Reason:
    """A motion query's reason (set whenever it fails; IK failed when it is not)."""
    return reason or Reason.IK_FAILED


class Rearrange(Generator[RearrangeParams], Connector[RearrangeParams]):
    """Move movable objects to new poses by top-down pick and place."""

    def __init__(self, name: str, context: SkillContext, params: RearrangeParams,
                 roles: tuple[Role, ...]) -> None:
        super().__init__(name, context, params, roles)
        if "generator" in roles and not self._candidates_of(context, self.p):
            _log.info("skill '%s': no object it may move in this scene; generator role off",
                      name)
            self.roles = tuple(r for r in roles if r != "generator")
        # The goal's part about each object it may move that the goal puts in a region:
        # what a call towards the goal must achieve, and what a call must not undo. Empty
        # for a goal that places none of them (scenarios (a)-(d)).
        geometry = context.geometry
        placed = [n for n in self._movable() if goal_regions(geometry.task, n)]
        goal = compile_condition(geometry.task.goal, geometry) if placed else None
        self._goal_parts = {n: goal.about(n) for n in placed} if goal is not None else {}

    @staticmethod
    def _candidates_of(context: SkillContext, params: RearrangeParams) -> list[str]:
        """The objects it may move: those its params allow that its top grasp fits (a plate
        the goal does not name is not excluded, and is still too wide for the jaws)."""
        geometry = context.geometry
        return [n for n in params.acts_on(geometry) if params.object_fits(geometry, n) is None]

    def _movable(self) -> list[str]:
        return self._candidates_of(self.context, self.p)

    def _clearance(self, name: str) -> float:
        """Least gap around ``name`` where it is put down, metres: the params' own, or how
        far the open jaws reach past its side (stroke plus a jaw's thickness, less its
        footprint radius), plus 1 cm, and never less than 1 cm."""
        if self.p.clearance_m is not None:
            return self.p.clearance_m
        robot = self.context.robot
        past_side = (robot.stroke_m + robot.jaw.half_thickness_m
                     - plan_radius(self.context.geometry, name))
        return max(0.0, past_side) + 0.01

    def sample_theta(self, rng: np.random.Generator) -> Theta:
        """Which object the generator moves, where it goes (fractions of the free area or
        the parking region), and the grasp's yaw."""
        names = self._movable()
        theta = {"object": float(rng.integers(max(1, len(names)))), "u": 0.5, "v": 0.5,
                 "yaw": float(rng.uniform(-np.pi / 2, np.pi / 2))}
        # Of 16 candidate spots, draw one with weight min(g, 0.1 m)^2 * min(d, 0.2 m)^2:
        # g the gap to the objects the goal names (other skills need room around them),
        # d the distance from where the object stands (it is moved to free that space).
        # Measured on scenario (d): preferring spots merely far away put the can right
        # behind the plate, where the pusher must go (13 cleared worlds of one solve
        # admitted almost no push); spots near its old place still blocked the edge.
        start = self.context.start_state()
        candidates = rng.uniform(size=(16, 2))
        weights = np.ones(len(candidates))
        if names:
            name = names[int(theta["object"]) % len(names)]
            for k, (u, v) in enumerate(candidates):
                spot = self.cleared_pose(start, name, {"u": float(u), "v": float(v)})
                weights[k] = 0.0 if isinstance(spot, str) else self._openness(start, name, spot)
        if weights.sum() <= 0:
            weights[:] = 1.0
        u, v = candidates[int(rng.choice(len(candidates), p=weights / weights.sum()))]
        return {**theta, "u": float(u), "v": float(v)}

    def _openness(self, state: WorldState, name: str, X: np.ndarray) -> float:
        """The weight of putting ``name`` down at pose ``X`` (see :meth:`sample_theta`)."""
        geometry = self.context.geometry
        fixture = self.context.support_of(name)
        if fixture is None:
            return 0.0
        goal_objects = {n: state.X_WO[n] for n in self.p.exclude or () if n in state.X_WO}
        near = footprints_on(geometry, fixture, goal_objects)
        gap = min((f.distance(X[:2]) for f in near), default=1.0) - plan_radius(geometry, name)
        moved = float(np.linalg.norm(X[:2] - state.X_WO[name][:2]))
        return float(min(max(gap, 0.0), 0.1) ** 2 * min(moved, 0.2) ** 2)

    def theta_space(self) -> ThetaSpace:
        """The ranges :meth:`sample_theta` draws from."""
        n = max(1, len(self._movable()))
        return {"object": ThetaRange(0.0, float(n - 1), integer=True),
                "u": ThetaRange(0.0, 1.0), "v": ThetaRange(0.0, 1.0),
                "yaw": ThetaRange(-np.pi / 2, np.pi / 2)}

    def _goals(self, start: WorldState, target: Target, theta: Theta) -> dict[str, np.ndarray]:
        if isinstance(target, WorldState):
            return {n: target.X_WO[n] for n in self._movable()
                    if np.linalg.norm(target.position(n) - start.position(n))
                    > self.p.position_tol_m}
        names = self.p.objects or self._movable()
        if self.p.parking_region is None:
            return {}
        box = self.context.geometry.regions[self.p.parking_region]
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
        if not isinstance(target, WorldState) and self._to_place(start, target):
            return None
        if not isinstance(target, WorldState) and self.p.parking_region is None:
            return (Reason.NOT_APPLICABLE,
                    "a condition target needs params.parking_region to put objects in")
        if isinstance(target, WorldState):
            undone = [n for n, part in self._goal_parts.items()
                      if part.holds(start) and not part.holds(target)]
            if undone:
                return (Reason.NOT_APPLICABLE, f"the target takes {', '.join(undone)} out of "
                                               "where the goal puts it")
            fixed = [n for n in start.X_WO if n not in self._movable()
                     and np.linalg.norm(target.position(n) - start.position(n))
                     > self.p.position_tol_m]
            if fixed:
                return (Reason.NOT_APPLICABLE,
                        f"the target moves {', '.join(fixed)}, which rearrange does not move")
            if not self._goals(start, target, {}):
                return Reason.NOT_APPLICABLE, "no movable object differs from the target"
        return None

    def _to_place(self, start: WorldState, target: CompiledCondition) -> list[str]:
        """The objects it may move that ``target`` puts in a region and that are not there
        in ``start``, in scene order."""
        return [n for n in self._goal_parts
                if n in target.places and not target.about(n).holds(start)]

    def cleared_pose(self, state: WorldState, name: str, theta: Theta) -> np.ndarray | str:
        """Where the generator puts ``name`` down: a free spot at fractions (u, v) of the
        parking region or of its fixture's face; or why there is none."""
        geometry = self.context.geometry
        fixture = self.context.support_of(name)
        if fixture is None:
            return f"'{name}' stands on no fixture"
        X = np.array(state.X_WO[name], dtype=float)
        reach = plan_radius(geometry, name)
        lo = hi = None
        if self.p.parking_region is not None:
            box = geometry.regions[self.p.parking_region]
            lo, hi = box.lo[:2] + reach, box.hi[:2] - reach
        others = footprints_on(geometry, fixture, state.X_WO, exclude=(name,))
        spot = free_spot(geometry.top_faces[fixture], others, reach + self._clearance(name),
                         np.array([theta.get("u", 0.5), theta.get("v", 0.5)]), lo=lo, hi=hi)
        if spot is None:
            where = self.p.parking_region or f"'{fixture}'"
            return f"no free spot in {where} for '{name}'"
        X[:2] = spot
        return X

    # -- the stages -----------------------------------------------------------------------

    def motion(self, start: WorldState | None, target: Target | None, theta: Theta,
               rng: np.random.Generator) -> Motion | Failure:
        """The pick and place of every object that must move, as one command: for the
        generator one object (theta's ``object``) to a free spot, a cleared world; for the
        connector each object the target asks to move."""
        if target is None:
            return self._clearing(start or self.context.start_state(), theta, rng)
        assert start is not None
        if isinstance(target, CompiledCondition) and (pending := self._to_place(start, target)):
            name = pending[int(theta.get("object", 0.0)) % len(pending)]
            geometry = self.context.geometry
            placed = region_placement(geometry, start, name, goal_regions(geometry.task, name)[0],
                                      np.array([theta.get("u", 0.5), theta.get("v", 0.5)]),
                                      clearance_m=self._clearance(name),
                                      drop_clearance_m=self.p.drop_clearance_m)
            if isinstance(placed, str):
                return Failure(Reason.NOT_APPLICABLE, placed)
            theta = {**theta, "target_x": float(placed.X_WO[0]),
                     "target_y": float(placed.X_WO[1])}
            return self._moves(start, {name: placed.X_WO}, target.about(name), theta, rng,
                               drop_into=placed.fixture if placed.drop else None)
        goals = self._goals(start, target, theta)
        if not goals:
            return Failure(Reason.NOT_APPLICABLE, "no parking region to move objects to")
        return self._moves(start, goals, target if isinstance(target, CompiledCondition)
                           else None, theta, rng)

    def _clearing(self, start: WorldState, theta: Theta, rng: np.random.Generator
                  ) -> Motion | Failure:
        """The generator's motion: one object (theta's ``object``) to a free spot."""
        names = self._movable()
        if not names:
            return Failure(Reason.NOT_APPLICABLE, "no object that rearrange may move")
        if start.grasped is not None:
            return Failure(Reason.NOT_APPLICABLE, f"the gripper is holding '{start.grasped}'")
        name = names[int(theta.get("object", 0.0)) % len(names)]
        goal = self.cleared_pose(start, name, theta)
        if isinstance(goal, str):
            return Failure(Reason.NOT_APPLICABLE, goal)
        theta = {**theta, "target_x": float(goal[0]), "target_y": float(goal[1])}
        return self._moves(start, {name: goal}, None, theta, rng)

    def _top_grasp(self, X_WO: np.ndarray, yaw: float) -> RigidTransform:
        R = RotationMatrix.MakeZRotation(yaw) @ RotationMatrix.MakeXRotation(np.pi)
        return RigidTransform(R, X_WO[:3] + np.array([0.0, 0.0, self.p.grip_height_m]))

    def _move_one(self, builder: CommandBuilder, state: WorldState, name: str,
                  goal: np.ndarray, yaw: float, rng: np.random.Generator
                  ) -> tuple[Reason, str] | None:
        """Append pick-and-place of one object; returns why not (the motion query's own
        reason and message), or None."""
        motion, p = self.context, self.p
        # The jaws open as wide as the robot model's stroke allows.
        stroke = self.context.robot.stroke_m
        opened = state.replace(q_gripper=np.full(len(state.q_gripper), stroke),
                               q_arm=builder.q_arm)
        X_grasp = self._top_grasp(state.X_WO[name], yaw)
        up = np.array([0.0, 0.0, p.lift_m])
        X_above = RigidTransform(X_grasp.rotation(), X_grasp.translation() + up)
        above = motion.ik(opened, X_above, rng)
        if above.q_arm is None:
            return _reason(above.reason), f"above '{name}': {above.message}"
        reach = motion.plan(opened, above.q_arm)
        if reach.trajectory is None:
            return _reason(reach.reason), f"to '{name}': {reach.message}"
        # Straight moves at 10 cm/s in free space and while carrying, 6 cm/s while setting the
        # object down (it lands at that speed), 15 cm/s away: at the former 5 cm/s for
        # every move, these four took 8 of a call's 12 simulated seconds.
        down = motion.straight(opened, above.q_arm, X_grasp, speed_m_s=0.1)
        if down.trajectory is None:
            return _reason(down.reason), f"down to '{name}': {down.message}"
        q_grasp = down.trajectory.q[-1]
        X_place = self._top_grasp(goal, yaw)
        X_place_above = RigidTransform(X_place.rotation(), X_place.translation() + up)
        # While carried, the object is welded to the tool so that its collisions count.
        X_TO = X_grasp.inverse() @ pose_to_rigid_transform(state.X_WO[name])
        held = HeldObject(name, rigid_transform_to_pose(X_TO))
        carrying = opened.replace(grasped=name)
        moved = opened.with_objects(**{name: goal})
        lift = motion.straight(carrying, q_grasp, X_above, held=held, speed_m_s=0.1)
        place_above = motion.ik(carrying, X_place_above, rng, q_seed=above.q_arm, held=held)
        if lift.trajectory is None or place_above.q_arm is None:
            failed = lift if lift.trajectory is None else place_above
            return (_reason(failed.reason),
                    f"lifting or over the new spot of '{name}': {place_above.message}")
        carry = motion.plan(carrying, place_above.q_arm, q_start=above.q_arm, held=held)
        if carry.trajectory is None:
            return _reason(carry.reason), f"carrying '{name}': {carry.message}"
        lower = motion.straight(carrying, place_above.q_arm, X_place, held=held,
                                speed_m_s=0.06)
        if lower.trajectory is None:
            return _reason(lower.reason), f"setting '{name}' down: {lower.message}"
        leave = motion.straight(moved, lower.trajectory.q[-1], X_place_above, speed_m_s=0.15)
        if leave.trajectory is None:
            return _reason(leave.reason), f"leaving '{name}': {leave.message}"
        (builder.grip(stroke, 0.3).move(reach.trajectory).move(down.trajectory)
         .grip(0.0, 0.4).hold(0.3).move(lift.trajectory).move(carry.trajectory)
         .move(lower.trajectory).grip(stroke, 0.4).hold(0.2).move(leave.trajectory))
        return None

    def _moves(self, start: WorldState, goals: dict[str, np.ndarray],
               target: CompiledCondition | None, theta: Theta, rng: np.random.Generator,
               drop_into: str | None = None) -> Motion | Failure:
        """Pick and place every object of ``goals``, one command for one rollout. With
        ``drop_into`` (a container), the one object is released above it and falls: then
        the target (its part of the goal) is what must hold, not a pose, and what already
        lies in the container may be nudged by it (the planner checks that it stays where
        the goal wants it)."""
        t0 = time.perf_counter()
        builder = CommandBuilder(start.q_arm, start.q_gripper)
        state = start
        for name, goal in goals.items():
            failed = self._move_one(builder, state, name, goal, theta.get("yaw", 0.0), rng)
            if failed is not None:
                reason, why = failed
                return Failure(reason, why, time.perf_counter() - t0, theta)
            state = state.with_objects(**{name: goal})
        command = builder.hold(0.3).build()
        still = [n for n in start.X_WO if n not in goals]
        if drop_into is not None:
            geometry = self.context.geometry
            still = [n for n in still if not in_container(geometry, drop_into, start, n)]
        return Motion(command, time.perf_counter() - t0, touching=tuple(goals),
                      still=tuple(still), theta=theta,
                      expect=_Placing(goals, target, drop_into))

    def judge(self, start: WorldState, target: Target | None, motion: Motion,
              end: WorldState) -> tuple[Reason, str] | None:
        """Every object within ``position_tol_m`` of its new pose (unless dropped into a
        container), and the condition the call served holds."""
        placing: _Placing = motion.expect
        for name, goal in ({} if placing.drop_into else placing.goals).items():
            miss = float(np.linalg.norm(end.position(name) - goal[:3]))
            if miss > self.p.position_tol_m:
                return (Reason.TARGET_MISSED,
                        f"'{name}' ended {miss * 100:.1f} cm from its new pose")
        if placing.target is not None and not placing.target.holds(end):
            return Reason.TARGET_MISSED, f"the target '{placing.target.text}' does not hold"
        return None
