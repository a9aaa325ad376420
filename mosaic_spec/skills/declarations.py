"""The built-in skill types, as declarations: params models, roles, parameter spaces.

Everything ``mosaic skills list`` and ``mosaic validate --no-scene`` need to know
of a skill type lives here, so that neither imports pydrake nor torch: each
skill's ``Params`` model (the library's ``params:`` block, with units), its
roles, its parameter space where the params alone fix it, and the checkpoint
files it loads. The implementations (``pick``, ``push``, ``transport``,
``rearrange``) import their ``Params`` from here and still export them, so
``from mosaic_spec.skills.pick import EdgePickParams`` keeps working. A
third-party package declares its skills the same way (see ``examples/``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Annotated, Any, ClassVar, Literal, Self

from pydantic import Field

from mosaic_spec.registry import SKILLS, builtin_origin
from mosaic_spec.sdk import (
    RobotDefault,
    SceneRef,
    SkillDeclaration,
    SkillParams,
    ThetaRange,
    ThetaSpace,
    from_task,
)
from mosaic_spec.spec.free_space import side_edges
from mosaic_spec.spec.models import Body
from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = [
    "BUILTIN_SKILLS",
    "Edge",
    "EdgePickParams",
    "PushParams",
    "RearrangeParams",
    "TransportParams",
    "push_theta_space",
    "transport_theta_space",
]

Edge = Literal["+x", "-x", "+y", "-y"]
"""A table edge, by its outward normal."""


# The jaws' span a top grasp assumes when neither the robot's description nor its model
# file gives a stroke, metres: the shipped UR10e gripper's.
_UNKNOWN_SPAN_M = 0.1


def _narrowest_width(body: Body) -> float:
    """How wide an upright cylinder or box is where a top grasp closes on it narrowest,
    metres: the diameter, or the shorter side (the jaws may close across either side of a
    box, and the grasp's yaw is sampled, so some grasps close on the shorter one)."""
    if body.cylinder is not None:
        return 2 * body.cylinder.radius
    assert body.box is not None
    return float(min(body.box[0], body.box[1]))


def _not_movable(geometry: TaskGeometry, obj: str) -> str | None:
    """Why ``obj`` may not be moved on purpose, or None."""
    if not geometry.task.scene.objects[obj].movable:
        return f"'{obj}' is movable: false"
    return None


def _not_flat(geometry: TaskGeometry, obj: str) -> str | None:
    """Why ``obj``, a cylinder (its ``SceneRef`` asks for one), is not flat and movable (a
    plate lying on its face), or None. Flat: no longer than its radius (the plate: 2 cm
    against 12 cm; a can, 12 cm against 4 cm, would tip over under a push and has no rim
    to pinch)."""
    moved = _not_movable(geometry, obj)
    if moved is not None:
        return moved
    cylinder = geometry.object_body(obj).cylinder
    if cylinder is not None and cylinder.length > cylinder.radius:
        return (f"'{obj}' is not flat: {cylinder.length * 100:.0f} cm long, radius "
                f"{cylinder.radius * 100:.0f} cm")
    return None


class EdgePickParams(SkillParams):
    """Parameters of ``edge_pick``."""

    object: Annotated[str, SceneRef("object", resolve="goal_object",
                                    shape="cylinder")] = from_task()
    """The flat object to pick (a cylinder lying on the fixture); when omitted, the object
    the goal puts in a region."""
    fixture: Annotated[str, SceneRef("fixture", resolve="support")] = from_task()
    """The box fixture whose edge the object overhangs; when omitted, the one the object
    rests on at the start."""
    edges: list[Edge] = from_task(min_length=1)
    """Edges an island may use, by outward normal. When omitted, the fixture's two sides
    beside the robot (``free_space.side_edges``: the edges across the direction from the
    robot's base to the table, ``["-y", "+y"]`` in the shipped scenarios), which a robot
    whose base stands beside the table's near edge reaches with a horizontal gripper;
    cells the robot cannot reach get no islands."""
    overhang_m: tuple[float, float] = (0.05, 0.08)
    """Range of overhang for proposed islands, metres. Measured: 7 cm held the plate."""
    min_overhang_m: float = Field(0.04, gt=0)
    """Least overhang a pinch can use: the lower jaw must stay beyond the edge."""
    along_range_m: tuple[float, float] | None = None
    """Where along an edge islands may be (x for y-edges, y for x-edges), metres; anywhere
    the object rests on the fixture when omitted. Cells the robot cannot reach get no
    islands either way (measured with the shipped arm on its pedestal: pre-grasps beyond
    x = 0.9 m have no IK)."""
    pad_outside_edge_m: Annotated[float, RobotDefault("edge_clearance_m")] = from_task(ge=0)
    """How far beyond the edge the pad centres stay, so the lower jaw clears the table,
    metres; the robot model's ``edge_clearance_m`` when omitted."""
    approach_m: float = Field(0.08, gt=0)
    """Length of the straight approach, metres."""
    lift_m: float = Field(0.12, gt=0)
    """Height of the lift, metres (12 cm: the lift the picks were measured with)."""
    jaw_open_m: Annotated[float, RobotDefault("approach_opening_m")] = from_task(gt=0)
    """Opening of each jaw from the centre during the approach, metres; the robot model's
    ``approach_opening_m`` when omitted (half the stroke)."""
    clearance_m: float = Field(0.03, ge=0)
    """Least gap between the island's footprint and anything standing on the fixture,
    metres: the rim rises 12 cm in the lift, and the upper jaw lies on it."""
    corridor_m: Annotated[float, RobotDefault("corridor_m")] = from_task(gt=0)
    """Half-width of the gripper's path beyond the edge that must be free, metres; the robot
    model's ``corridor_m`` when omitted."""
    goal_distance_scale_m: float = Field(0.5, ge=0)
    """Islands are weighted by exp(-d / scale), d the object's distance to the region the
    goal puts it in, metres; 0 turns the weight off. At 0.5 m an island on the side of the
    table nearer the bin is drawn about 4 times as often as one on the far side (0.4 m
    against 1.2 m from the bin in scenario (a))."""

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """A rim pinch needs a flat, movable cylinder (the shape its ``SceneRef`` asks)."""
        return _not_flat(geometry, obj)

    def with_scene_defaults(self, geometry: TaskGeometry) -> Self:
        """The edges beside the robot, when the library names none."""
        if self.edges is not None:
            return self
        return self.model_copy(update={"edges": side_edges(geometry, self.fixture)})


class PushParams(SkillParams):
    """Parameters of ``push``."""

    object: Annotated[str, SceneRef("object", resolve="goal_object",
                                    shape="cylinder")] = from_task()
    """The flat cylinder to push; when omitted, the object the goal puts in a region."""
    fixture: Annotated[str, SceneRef("fixture", resolve="support")] = from_task()
    """The box fixture it slides on; when omitted, the one the object rests on at the
    start."""
    policy: Literal["diffusion", "scripted"] = "diffusion"
    """Who names the pusher positions: the learned policy or the scripted MPC expert."""
    checkpoint: str = "push_policy.pt"
    """The diffusion policy's checkpoint, relative to the skill library file."""
    tolerance_m: float = Field(0.02, gt=0)
    """A connection succeeds when the plate ends this close to the target, metres."""
    stop_tolerance_m: float = Field(0.01, gt=0)
    """The push stops once the plate centre is this close; below ``tolerance_m`` because
    the plate coasts 1-2 mm and the back-off can nudge it."""
    max_ticks: int = Field(150, gt=0)
    """Step budget in 0.1 s ticks: 15 s, twice the longest demonstration."""
    overhang_edges: list[Edge] = from_task()
    """Edges that sampled (generator) targets may overhang: the sides Pick grasps from;
    when omitted, the fixture's two sides beside the robot, as Pick's ``edges``."""
    max_overhang_m: float = Field(0.08, ge=0)
    """Largest overhang of a sampled target, metres (Pick uses 5-8 cm)."""
    min_progress_m: float = Field(0.02, gt=0)
    """A generated push must move the plate at least this far, metres."""
    clearance_m: float = Field(0.03, ge=0)
    """Least gap between the plate's straight path to its target (and the target) and any
    fixture or other object on the table, metres: pushes end up to ``tolerance_m`` off the
    line, and a push whose line passes closer is not tried."""

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """The push policy slides flat, movable cylinders (it was trained on plates; the
        shape its ``SceneRef`` asks)."""
        return _not_flat(geometry, obj)

    def with_scene_defaults(self, geometry: TaskGeometry) -> Self:
        """The edges beside the robot, when the library names none."""
        if self.overhang_edges is not None:
            return self
        return self.model_copy(update={"overhang_edges": side_edges(geometry, self.fixture)})


class TransportParams(SkillParams):
    """Parameters of ``transport``."""

    needs_held: ClassVar[bool] = True  # it carries what another skill has grasped

    object: Annotated[str, SceneRef("object", resolve="goal_object")] = from_task()
    """The object carried; when omitted, the object the goal puts in a region."""
    region: Annotated[str, SceneRef("region", resolve="goal_region")] = from_task()
    """Region in which release points are sampled when the target is a condition; when
    omitted, the region the goal puts the object in."""
    release_above_top_m: tuple[float, float] = (0.1, 0.18)
    """Range of the object's height above the region's top at release, metres: the jaws
    cannot reach down into a bin past its wall, so the object drops in from above the rim."""
    region_margin_m: float = Field(0.1, ge=0)
    """The object's centre at release keeps this far from the region's sides, metres."""
    retreat_m: float = Field(0.12, gt=0)
    """Height the tool rises after the release, metres."""
    match_tolerance_m: float = Field(0.03, gt=0)
    """For a world-state target: how close the object must land, metres."""
    place_on_states: bool = False
    """Whether the skill also connects to world-state targets (placing the object at its
    pose there). Off by default: transport is for carrying into a goal region, and the
    oracle then spends no calls on placing plates back onto the table."""

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """Transport carries whatever is held, if it may be moved."""
        return _not_movable(geometry, obj)


class RearrangeParams(SkillParams):
    """Parameters of ``rearrange``."""

    exclude: Annotated[tuple[str, ...],
                       SceneRef("object", resolve="unfit_goal_objects")] = from_task()
    """Objects this skill never moves (other skills handle them); when omitted, every
    object the goal names that it cannot move (too wide for the open jaws, not upright, or
    ``movable: false``). A goal object it can move it may put into its goal region."""
    objects: Annotated[tuple[str, ...], SceneRef("object", movable=True)] = ()
    """The objects it may move (every movable object not excluded, if empty)."""
    parking_region: Annotated[str | None, SceneRef("region")] = None
    """Where moved objects are put down: for a condition target, required; for the
    generator, a free spot of the fixture the object stands on when omitted."""
    clearance_m: float | None = Field(None, ge=0)
    """Least gap between a put-down object and anything standing near it, metres; when
    omitted, how far the open jaws reach past the object's side (the robot's stroke plus
    a jaw's thickness, less the object's radius) plus 1 cm. Derived, three 8 cm cans fit a
    22 cm tray; the former fixed 6 cm left room for two."""
    position_tol_m: float = Field(0.03, gt=0)
    """An object within this distance of its new pose counts as placed, metres."""
    lift_m: float = Field(0.1, gt=0)
    """Height objects are lifted while carried, metres."""
    grip_height_m: float = Field(0.02, ge=0)
    """Height of the tool centre above the object's centre when grasping, metres."""
    max_width_m: float | None = Field(None, gt=0)
    """Widest object a top grasp takes, metres, measured where the jaws can close on it
    narrowest: a cylinder's diameter, a box's shorter side. When omitted, the open jaws'
    span: twice the robot's stroke (10 cm on the shipped UR10e gripper, 8 cm on the
    Panda), or 10 cm when neither the description nor the model file gives a stroke."""
    drop_clearance_m: float = Field(0.03, ge=0)
    """Into a region inside a container (an open box), the object is released with its
    lowest point this far above the container's rim, metres: the jaws cannot reach past
    its walls."""

    def acts_on(self, geometry: TaskGeometry) -> list[str]:
        """The objects it may move before its fit test: ``objects``, or every object of
        the scene, less those it ``exclude``s."""
        names = self.objects or tuple(geometry.task.scene.objects)
        return [n for n in names if n not in (self.exclude or ())]

    def object_fits(self, geometry: TaskGeometry, obj: str) -> str | None:
        """A top grasp takes a movable upright cylinder or box no wider than the jaws."""
        moved = _not_movable(geometry, obj)
        if moved is not None:
            return moved
        body = geometry.object_body(obj)
        if body.cylinder is None and body.box is None:
            return f"'{obj}' is a {body.shape_kind}; a top grasp takes cylinders and boxes"
        width = _narrowest_width(body)
        widest = self.widest_m(geometry)
        if width > widest:
            source = ("max_width_m" if self.max_width_m is not None
                      else "twice the robot's stroke" if geometry.jaw_stroke_m is not None
                      else "the default without a known stroke")
            return (f"'{obj}' is {width * 100:.1f} cm across at its narrowest; the open "
                    f"jaws take {widest * 100:.1f} cm ({source})")
        return None

    def widest_m(self, geometry: TaskGeometry) -> float:
        """The widest footprint a top grasp takes: ``max_width_m``, else the jaws' span."""
        if self.max_width_m is not None:
            return self.max_width_m
        stroke = geometry.jaw_stroke_m
        return _UNKNOWN_SPAN_M if stroke is None else 2 * stroke


def push_theta_space(p: PushParams) -> ThetaSpace:
    """A target on the table as fractions of the target region, and a yaw."""
    return {"u": ThetaRange(0.0, 1.0), "v": ThetaRange(0.0, 1.0),
            "yaw": ThetaRange(-math.pi, math.pi)}


def _push_checkpoints(p: PushParams) -> Mapping[str, str]:
    """The scripted expert loads nothing; the diffusion policy its checkpoint."""
    return {"checkpoint": p.checkpoint} if p.policy == "diffusion" else {}


def transport_theta_space(p: TransportParams) -> ThetaSpace:
    """The height of the release above the region's top, metres."""
    return {"height_m": ThetaRange(*p.release_above_top_m)}


BUILTIN_SKILLS: dict[str, SkillDeclaration[Any]] = {
    # edge_pick's space along an edge and rearrange's object index depend on the scene
    # (reach, free space, movable objects): no params-only space is declared for them,
    # the skill's own theta_space() gives it.
    "edge_pick": SkillDeclaration(
        implementation="mosaic_spec.skills.pick:EdgePick", params=EdgePickParams,
        roles=("generator",),
        summary="Pinch the rim of a plate that overhangs a table edge, and lift it."),
    "push": SkillDeclaration(
        implementation="mosaic_spec.skills.push.skill:Push", params=PushParams,
        roles=("generator", "connector"),
        summary="Push a plate on the table with the closed gripper, by diffusion policy or "
                "MPC expert.",
        theta_space=push_theta_space, checkpoints=_push_checkpoints,
        check_checkpoint="mosaic_spec.learning.push.policy:check_checkpoint",
        checkpoint_help="make one with `mosaic train push --checkpoint PATH`",
        learning="mosaic_spec.learning.push:PUSH_LEARNING"),
    "transport": SkillDeclaration(
        implementation="mosaic_spec.skills.transport:Transport", params=TransportParams,
        roles=("connector",),
        summary="Carry a held object along a collision-free motion and release it at a "
                "target.",
        theta_space=transport_theta_space),
    "rearrange": SkillDeclaration(
        implementation="mosaic_spec.skills.rearrange:Rearrange", params=RearrangeParams,
        roles=("generator", "connector"),
        summary="Move movable objects to new poses by top-down pick and place."),
}
"""The built-in skill types by their YAML ``type:`` name."""

for _name, _declaration in BUILTIN_SKILLS.items():
    SKILLS.add(_name, _declaration, builtin_origin(_declaration))
