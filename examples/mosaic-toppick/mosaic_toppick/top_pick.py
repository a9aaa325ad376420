"""Top pick (generator): grasp a small box or an upright can from above, and lift it.

Physically: the tool points down over the object with both jaws wide open and their
closing axis across the object's narrow side, comes straight down until the tool point
is a little below the object's top, closes the jaws on its sides and lifts it straight
up. The object ends held, clear of the table, where a connector that carries held
objects (the built-in ``transport``) takes it on. How deep the jaws go and how long they
take to close, per shape kind, is read from the grasp table (``params.grasps``).

Roles: generator. Called without a state it proposes an island: the task's start, with
every movable object that stands where the open jaws come down moved clear of them (to a
free spot of the table drawn by theta's ``u`` and ``v``), and the pick from there. When
nothing is in the way the island is the start itself, so it joins the start directly.
Called with a state it picks the object where it stands in that state.

Assumptions: the object stands upright on a level fixture, no wider across its narrow
side than the open jaws; the tool frame has +z along the approach and +y along the
jaws' closing axis.

Reasons it returns:
    not_applicable: the gripper holds something; the object does not stand on the
        fixture; a fixture or an immovable object stands where the jaws come down, or a
        movable one has no free spot to go to.
    ik_failed: no collision-free arm configuration above the object, or the straight
        descent or lift breaks off.
    trajopt_failed: no collision-free motion to above the object.
    collision: the simulated arm touched something other than the object.
    disturbed: an object marked ``movable: false`` moved.
    object_dropped: after the lift the object is not held.
    target_missed: the object is held but was not lifted clear of the table.
"""

from __future__ import annotations

import math

import numpy as np

from mosaic_spec.sdk import (
    Failure,
    Footprint,
    Free,
    Generator,
    Grasp,
    Grip,
    Hold,
    Motion,
    Reason,
    RigidTransform,
    Role,
    SkillContext,
    Step,
    Straight,
    Target,
    Theta,
    WorldState,
    tool_down,
    yaw_of,
)
from mosaic_toppick.declarations import TopPickParams, grip_width
from mosaic_toppick.grasps import read_grasp_table

__all__ = ["TopPick"]


class TopPick(Generator[TopPickParams]):
    """Grasp a small box or an upright can from above, and lift it."""

    def __init__(self, name: str, context: SkillContext, params: TopPickParams,
                 roles: tuple[Role, ...]) -> None:
        super().__init__(name, context, params, roles)
        p = self.p
        self.obj, self.fixture = p.object, p.fixture
        geometry = context.geometry
        body = geometry.object_body(self.obj)
        self.width, self.height = grip_width(geometry, self.obj)
        self.box = None if body.box is None else np.array(body.box, dtype=float)
        # The checkpoint: `mosaic validate` has read it already (the declaration's
        # check_checkpoint); params_file finds it as the library names it.
        self.grasp = read_grasp_table(self.params_file("grasps", "grasp table"))[body.shape_kind]
        self.face = geometry.top_faces[self.fixture]
        # Where the open jaws come down: a disk about the object's centre as wide as the
        # opened jaws and their thickness, and the clearance.
        jaw = context.robot.jaw
        self.reach = p.jaw_open_m + 2.0 * jaw.half_thickness_m + p.clearance_m
        self.tip_m = jaw.tip_m

    # -- where the pick starts -------------------------------------------------------------

    def island(self, theta: Theta, rng: np.random.Generator) -> WorldState | str:
        """The task's start with every movable object in the jaws' way moved to a free
        spot (fractions ``u``, ``v`` of the table); or why there is no such island."""
        state = self.context.start_state()
        centre = state.position(self.obj)[:2]
        for footprint in self.context.footprints(self.fixture, state.X_WO, exclude=(self.obj,)):
            if footprint.distance(centre) >= self.reach:
                continue
            if not footprint.movable:
                return f"'{footprint.name}' stands where the jaws come down on '{self.obj}'"
            uv = np.array([theta.get("u", 0.5), theta.get("v", 0.5)])
            spot = self.context.free_spot(self.fixture, footprint.name, state,
                                          self.p.clearance_m, uv,
                                          keep_clear=self._jaws_zone(state))
            if spot is None:
                return f"no free spot on '{self.fixture}' to move '{footprint.name}' to"
            X = np.array(state.X_WO[footprint.name], dtype=float)
            X[:2] = spot
            state = state.with_objects(**{footprint.name: X})
        return state

    def _jaws_zone(self, state: WorldState) -> list[Footprint]:
        """The disk the open jaws come down in, as an outline a moved object keeps clear
        of (``free_spot`` adds the moved object's own radius and the clearance)."""
        angles = np.linspace(0.0, 2.0 * math.pi, 16, endpoint=False)
        hull = state.position(self.obj)[:2] + self.reach * np.column_stack(
            [np.cos(angles), np.sin(angles)])
        return [Footprint("the open jaws", hull, is_fixture=False, movable=False)]

    def refusal(self, state: WorldState) -> str | None:
        """Why the object cannot be picked where it stands in ``state``, or None."""
        if state.grasped is not None:
            return f"the gripper holds '{state.grasped}'"
        X = state.X_WO[self.obj]
        bottom = self.context.geometry.lowest_z(self.obj, X)
        on_face = np.all(X[:2] >= self.face.lo) and np.all(X[:2] <= self.face.hi)
        if not on_face or abs(bottom - self.face.z) > 0.01:
            return (f"'{self.obj}' does not stand on '{self.fixture}' (its lowest point is at "
                    f"z = {bottom:.3f} m, the face at {self.face.z:.3f} m)")
        centre = X[:2]
        for footprint in self.context.footprints(self.fixture, state.X_WO, exclude=(self.obj,)):
            gap = footprint.distance(centre)
            if gap < self.reach:
                return (f"'{footprint.name}' stands {gap * 100:.1f} cm from '{self.obj}'; the "
                        f"open jaws need {self.reach * 100:.1f} cm")
        return None

    # -- the grasp -------------------------------------------------------------------------

    def closing_yaw(self, state: WorldState, side: int) -> float:
        """The tool's yaw that puts the jaws' closing axis across the object's narrow side
        (across the other pair of faces for ``side`` 1, when they fit too); of the two
        such yaws, the one nearer the wrist's present yaw."""
        heading = yaw_of(state.X_WO[self.obj][3:])
        if self.box is not None:
            narrow = 0 if self.box[0] <= self.box[1] else 1
            if side == 1 and float(max(self.box[:2])) <= self.p.max_width_m:
                narrow = 1 - narrow
            axis = heading + narrow * math.pi / 2
        else:
            axis = heading + side * math.pi / 2
        # tool_down(yaw) closes the jaws along the direction yaw - 90 deg.
        yaw = axis + math.pi / 2
        X_now = self.context.tool_pose(state).rotation().matrix()
        now = math.atan2(X_now[1, 0], X_now[0, 0])
        if abs(math.remainder(yaw - now, 2 * math.pi)) > math.pi / 2:
            yaw += math.pi
        return yaw

    def steps(self, state: WorldState, side: int) -> list[Step]:
        """The motion table: open, above, down, close, lift."""
        p = self.p
        X = state.X_WO[self.obj]
        top = float(X[2]) + self.height / 2.0
        # The tool point a little below the top, the fingertips clear of the table.
        z = max(top - self.grasp.below_top_m, self.face.z + self.tip_m + 0.005)
        R = tool_down(self.closing_yaw(state, side))

        def at(height: float) -> RigidTransform:
            return RigidTransform(R, np.array([X[0], X[1], height]))

        return [Grip(p.jaw_open_m, 0.3),
                Free(f"above '{self.obj}'", at(z + p.approach_m)),
                Straight("down", at(z), speed_m_s=0.08),
                Hold(0.2),
                Grasp(self.grasp.close_s),
                Hold(0.3),
                Straight("lift", at(z + p.lift_m), speed_m_s=0.1),
                Hold(0.3)]

    # -- the stages ------------------------------------------------------------------------

    def motion(self, start: WorldState | None, target: Target | None, theta: Theta,
               rng: np.random.Generator) -> Motion | Failure:
        """From an island (``start`` None) or the state given: the pick as a motion table."""
        island = None
        if start is None:
            proposed = self.island(theta, rng)
            if isinstance(proposed, str):
                return Failure(Reason.NOT_APPLICABLE, proposed)
            start = island = proposed
        refused = self.refusal(start)
        if refused is not None:
            return Failure(Reason.NOT_APPLICABLE, refused, start=island)
        return Motion.compose(self.context, start, self.steps(start, int(theta.get("side", 0))),
                              rng, touching=(self.obj,), island=island)

    def judge(self, start: WorldState, target: Target | None, motion: Motion,
              end: WorldState) -> tuple[Reason, str] | None:
        """Held between the jaws, and lifted at least half the lift clear of the table."""
        if end.grasped != self.obj:
            return (Reason.OBJECT_DROPPED, f"after the lift '{self.obj}' is not between the "
                                           f"jaws (it is at z = {end.position(self.obj)[2]:.3f} m)")
        bottom = self.context.geometry.lowest_z(self.obj, end.X_WO[self.obj])
        if bottom < self.face.z + 0.5 * self.p.lift_m:
            return (Reason.TARGET_MISSED, f"'{self.obj}' is held but only "
                                          f"{(bottom - self.face.z) * 100:.1f} cm above "
                                          f"'{self.fixture}'")
        return None
