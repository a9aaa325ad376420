"""Slide (connector): push a flat box across a table with the open jaws, in straight legs.

Physically: the tool points down with both jaws open and their closing axis along one
face of the box, so the two fingertips touch that face at two points low on its side.
The arm moves them in a straight line along the face's normal and the box slides
ahead of them; at the end the fingers pull back and lift. A box cannot be pinched
(its faces are wider than the jaws open) nor pushed by a round-plate pusher, so this
is how it crosses the table. A target off both of the box's axes is reached in legs,
one axis after the other. Each leg is planned from where the box really is after the
one before (read off that leg's rollout), so a box a push turned a little is pushed
along its new axes, and a leg that fell short is corrected by the next.

Roles: connector. To a condition the target is a point of ``params.region``, drawn by
theta's ``u`` and ``v``; to a world state, the box's position in it.

Assumptions: the box lies flat on a level fixture, its faces wider than the spread
fingers (twice ``jaw_opening_m`` plus the jaws' thickness); the tool frame has +z
along the approach and +y along the jaw axis.

Reasons it returns:
    not_applicable: the box is held, or the target holds it; the target lies off the
        fixture, or the region is not at the height of a box lying on it; something
        stands on a leg's path.
    ik_failed: no arm configuration above a leg's start, or a straight move breaks off.
    trajopt_failed: no collision-free motion to a leg's start.
    collision: the arm touched something other than the box (the table, another object).
    disturbed: an object marked ``movable: false`` moved.
    target_missed: after ``max_legs`` legs the box is not at its target.
"""

from __future__ import annotations

import math
import time

import numpy as np

from mosaic_slide.declarations import SlideParams
from mosaic_spec.sdk import (
    CompiledCondition,
    Connector,
    Failure,
    Free,
    Grip,
    Hold,
    JointTrajectory,
    Reason,
    RigidTransform,
    Role,
    Rollout,
    SkillContext,
    SkillResult,
    Step,
    Straight,
    Target,
    Theta,
    WorldState,
    compose,
    tool_down,
    yaw_of,
)

__all__ = ["Slide"]


class Slide(Connector[SlideParams]):
    """Slide a flat box across a table with the open jaws, in straight legs."""

    def __init__(self, name: str, context: SkillContext, params: SlideParams,
                 roles: tuple[Role, ...]) -> None:
        super().__init__(name, context, params, roles)
        p = self.p
        self.obj, self.fixture = p.object, p.fixture
        size = context.geometry.object_body(self.obj).box
        assert size is not None  # the params' SceneRef asks for a box, checked by validate
        self.half = np.array(size, dtype=float) / 2.0
        self.face = context.geometry.top_faces[self.fixture]
        jaw = context.robot.jaw
        self.finger_half = jaw.half_width_m  # the fingers' extent along the push
        # The tool frame's height that puts the fingertips `tip_height_m` above the table.
        self.push_z = self.face.z + p.tip_height_m + jaw.tip_m
        self.above_z = self.face.z + 2.0 * self.half[2] + p.clearance_m + jaw.tip_m

    # -- where to ------------------------------------------------------------------------

    def target_xy(self, target: Target, theta: Theta) -> np.ndarray:
        """The box centre's target in the plane, metres: a region point or a state's box."""
        if isinstance(target, WorldState):
            return np.asarray(target.position(self.obj)[:2], dtype=float)
        box = self.context.geometry.regions[self.p.region]
        margin = self.p.region_margin_m
        lo, hi = box.lo[:2] + margin, box.hi[:2] - margin
        uv = np.array([theta.get("u", 0.5), theta.get("v", 0.5)])
        return np.where(hi > lo, lo + uv * (hi - lo), 0.5 * (box.lo[:2] + box.hi[:2]))

    def precheck(self, start: WorldState, target: Target) -> tuple[Reason, str] | None:
        """Refuse a held box, a target that holds it, and a region a box on the table
        cannot be in."""
        if start.grasped == self.obj:
            return Reason.NOT_APPLICABLE, f"'{self.obj}' is held; slide moves it on the table"
        if isinstance(target, WorldState):
            if target.grasped is not None:
                return Reason.NOT_APPLICABLE, f"the target holds '{target.grasped}'"
        else:
            box = self.context.geometry.regions[self.p.region]
            z = self.face.z + self.half[2]
            if not box.lo[2] <= z <= box.hi[2]:
                return Reason.NOT_APPLICABLE, (
                    f"region '{self.p.region}' spans z {box.lo[2]:.3f}..{box.hi[2]:.3f} m; a "
                    f"box lying on '{self.fixture}' has its centre at z = {z:.3f} m")
        return None

    def _off_fixture(self, xy: np.ndarray) -> str | None:
        """Why the box centre cannot end at ``xy`` (off the fixture's face), or None."""
        inset = float(np.min(self.half[:2]))
        if np.all(xy >= self.face.lo + inset) and np.all(xy <= self.face.hi - inset):
            return None
        return (f"the target {np.round(xy, 3).tolist()} leaves less than {inset:.2f} m of "
                f"'{self.obj}' on '{self.fixture}'")

    def _blocker(self, world: WorldState, a: np.ndarray, b: np.ndarray) -> str | None:
        """What stands in the box's way from ``a`` to ``b`` (or the fingers' behind it)."""
        reach = float(np.hypot(*self.half[:2])) + self.finger_half + self.p.approach_gap_m
        for footprint in self.context.footprints(self.fixture, world.X_WO, exclude=(self.obj,)):
            if footprint.segment_distance(a, b) < reach:
                return (f"'{footprint.name}' stands in the way of '{self.obj}' from "
                        f"{np.round(a, 3).tolist()} to {np.round(b, 3).tolist()}")
        return None

    # -- one leg ---------------------------------------------------------------------------

    def leg(self, world: WorldState, to_go: np.ndarray, x_first: bool, first: bool
            ) -> tuple[np.ndarray, float, float]:
        """The next leg: push direction (unit, world x-y), distance and the box's half
        extent along it. The first leg takes the axis theta names (unless there is
        nothing to do along it); later ones the axis with more to go."""
        yaw = yaw_of(world.X_WO[self.obj][3:])
        axes = [np.array([math.cos(yaw), math.sin(yaw)]),
                np.array([-math.sin(yaw), math.cos(yaw)])]
        along = [float(to_go @ a) for a in axes]
        k = int(abs(along[1]) > abs(along[0]))
        if first and abs(along[0 if x_first else 1]) >= self.p.tolerance_m:
            k = 0 if x_first else 1
        return np.sign(along[k]) * axes[k], abs(along[k]), float(self.half[k])

    def leg_steps(self, world: WorldState, u: np.ndarray, distance: float,
                  half_extent: float) -> list[Step]:
        """The motion table of one leg: over the face, down, push, back off, up."""
        p = self.p
        centre = np.asarray(world.position(self.obj)[:2], dtype=float)
        behind = centre - (half_extent + self.finger_half + p.approach_gap_m) * u
        end = behind + (distance + p.approach_gap_m) * u
        back = end - p.backoff_m * u
        # Of the two tool yaws that put the jaw axis across the push, the one nearer the
        # wrist's present yaw: the other would turn the wrist half a turn for nothing.
        X_now = self.context.tool_pose(world).rotation().matrix()
        now = math.atan2(X_now[1, 0], X_now[0, 0])
        yaw = math.atan2(u[1], u[0])
        if abs(math.remainder(yaw - now, 2 * math.pi)) > math.pi / 2:
            yaw += math.pi
        R = tool_down(yaw)

        def at(xy: np.ndarray, z: float) -> RigidTransform:
            return RigidTransform(R, np.array([xy[0], xy[1], z]))

        return [Grip(p.jaw_opening_m, 0.3),
                Free(f"above the {np.round(centre, 3).tolist()} box's face", at(behind,
                                                                                 self.above_z)),
                Straight("down beside the face", at(behind, self.push_z), speed_m_s=0.1),
                Straight("push", at(end, self.push_z), speed_m_s=p.speed_m_s),
                Straight("back off", at(back, self.push_z), speed_m_s=0.05),
                Straight("up", at(back, self.above_z), speed_m_s=0.1),
                Hold(0.3)]

    # -- the call --------------------------------------------------------------------------

    def run(self, start: WorldState | None, target: Target | None, theta: Theta,
            rng: np.random.Generator) -> SkillResult:
        """Slide the box to the target in straight legs, each planned from where it is:
        ``connect`` has run the precheck; each leg is a motion table and a rollout, and the
        judgement looks at the last one's end."""
        assert start is not None and target is not None  # a connector's call
        goal_xy = self.target_xy(target, theta)
        off = self._off_fixture(goal_xy)
        if off is not None:
            return self.refuse(start, theta, (Reason.NOT_APPLICABLE, off))
        commands: list[JointTrajectory] = []
        rollouts: list[Rollout] = []
        solve_time, world = 0.0, start

        def result(reason: Reason | None = None, message: str = "") -> SkillResult:
            return SkillResult.from_rollouts(skill=self.name, start=start, theta=theta,
                                             commands=commands, rollouts=rollouts,
                                             solve_time_s=solve_time, reason=reason,
                                             message=message)

        for k in range(self.p.max_legs):
            here = np.asarray(world.position(self.obj)[:2], dtype=float)
            to_go = goal_xy - here
            if np.linalg.norm(to_go) <= self.p.tolerance_m:
                break
            u, distance, half_extent = self.leg(world, to_go, theta.get("x_first", 1) >= 0.5,
                                                first=k == 0)
            blocked = self._blocker(world, here, here + distance * u)
            if blocked is not None:
                return result(Reason.NOT_APPLICABLE, blocked)
            t0 = time.perf_counter()
            plan = compose(self.context, world,
                           self.leg_steps(world, u, distance, half_extent), rng)
            solve_time += time.perf_counter() - t0
            if isinstance(plan, Failure):
                return result(plan.reason, f"leg {k + 1}: {plan.message}")
            rollout = self.context.rollout(world, plan.command, touching=(self.obj,))
            commands.append(plan.command)
            rollouts.append(rollout)
            if not rollout.ok:
                assert rollout.reason is not None
                return result(rollout.reason, f"leg {k + 1}: {rollout.message}")
            world = rollout.end
        if not commands:
            return self.refuse(start, theta, (Reason.NOT_APPLICABLE,
                                              f"'{self.obj}' is already within "
                                              f"{self.p.tolerance_m * 100:.1f} cm of its target"))
        verdict = self._missed(target, world, goal_xy, len(commands))
        return result(*verdict) if verdict is not None else result()

    def _missed(self, target: Target, end: WorldState, goal_xy: np.ndarray, legs: int
                ) -> tuple[Reason, str] | None:
        """The judgement: None when the box ended where asked (the condition holds, or it is
        within ``tolerance_m`` of the state's box); ``target_missed`` with the numbers
        otherwise."""
        miss = float(np.linalg.norm(np.asarray(end.position(self.obj)[:2]) - goal_xy))
        if isinstance(target, CompiledCondition):
            if not target.holds(end):
                return (Reason.TARGET_MISSED,
                        f"after {legs} legs '{target.text}' does not hold: the box is "
                        f"{miss * 100:.1f} cm from its target (distance "
                        f"{target.distance(end):.3f})")
        elif miss > 2.0 * self.p.tolerance_m:
            return (Reason.TARGET_MISSED,
                    f"after {legs} legs '{self.obj}' is {miss * 100:.1f} cm from the target "
                    "state's")
        return None
