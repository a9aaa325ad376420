"""The task language, as pydantic models.

Each field's docstring becomes its description in the exported JSON Schema
(``use_attribute_docstrings``), so this file is also the spec reference.
Units are SI unless a key says otherwise (``_deg``, ``_s``).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    field_validator,
    model_validator,
)

from mosaic_spec.spec.conditions import Condition
from mosaic_spec.spec.robot_description import PackageSpec, RobotDescription

__all__ = [
    "SPEC_VERSION",
    "Body",
    "BoxRegion",
    "Capsule",
    "Cylinder",
    "FixtureSpec",
    "Inertia",
    "Mesh",
    "ObjectSpec",
    "OnRegion",
    "OpenBox",
    "PhysicsConfig",
    "PlannerConfig",
    "Pose",
    "Region",
    "RobotSpec",
    "Scene",
    "SkillLibrary",
    "SkillSpec",
    "Sphere",
    "StartState",
    "Task",
]

SPEC_VERSION = 1
"""The version of the task language this package reads."""


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


Vec3 = tuple[float, float, float]
PositiveFloat = Annotated[float, Field(gt=0)]


class Pose(_Spec):
    """A rigid pose: a position and at most one way of writing a rotation."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    """Position in metres, in the frame named by `relative_to`."""
    rpy_deg: Vec3 | None = None
    """Roll, pitch, yaw in degrees (extrinsic X-Y-Z, as Drake's RollPitchYaw)."""
    quaternion_wxyz: tuple[float, float, float, float] | None = None
    """Unit quaternion [w, x, y, z]. Its norm must be within 1e-3 of 1."""
    relative_to: str = "world"
    """Frame the pose is measured in: `world`, or the name of a fixture."""

    @model_validator(mode="after")
    def _one_rotation(self) -> Pose:
        if self.rpy_deg is not None and self.quaternion_wxyz is not None:
            raise ValueError("give either rpy_deg or quaternion_wxyz, not both")
        if self.quaternion_wxyz is not None:
            norm = math.sqrt(sum(c * c for c in self.quaternion_wxyz))
            if abs(norm - 1.0) > 1e-3:
                raise ValueError(
                    f"quaternion_wxyz has norm {norm:.4g}; a rotation needs a unit quaternion "
                    "(norm 1), e.g. [1, 0, 0, 0]"
                )
        return self


class Cylinder(_Spec):
    """A solid cylinder along its local z-axis, centred on its frame."""

    radius: PositiveFloat
    """Radius in metres."""
    length: PositiveFloat
    """Length along z in metres."""


class Sphere(_Spec):
    """A solid sphere centred on its frame."""

    radius: PositiveFloat
    """Radius in metres."""


class Capsule(_Spec):
    """A cylinder with hemispherical caps, along its local z-axis."""

    radius: PositiveFloat
    """Radius in metres."""
    length: PositiveFloat
    """Length of the cylindrical part along z in metres."""


class OpenBox(_Spec):
    """A box without a lid (a bin): a floor and four walls; its frame is at the floor's centre."""

    size: tuple[PositiveFloat, PositiveFloat, PositiveFloat]
    """Outer size x, y, z in metres."""
    wall: PositiveFloat = 0.01
    """Thickness of the walls and the floor in metres."""

    @model_validator(mode="after")
    def _walls_fit(self) -> OpenBox:
        if 2 * self.wall >= min(self.size[0], self.size[1]) or self.wall >= self.size[2]:
            raise ValueError(f"wall {self.wall} m is too thick for an open box of size {self.size}")
        return self


class Mesh(_Spec):
    """A mesh file: OBJ, glTF, or any format trimesh reads (STL, DAE, PLY, ...), which is
    converted to OBJ once and cached."""

    file: str
    """Path of the mesh, relative to the file that names it, inside the library root, or
    `package://NAME/...`."""
    scale: PositiveFloat = 1.0
    """Uniform scale factor."""


class Inertia(_Spec):
    """Rotational inertia about the centre of mass, in the body frame, kg m^2."""

    ixx: PositiveFloat
    """Moment about x."""
    iyy: PositiveFloat
    """Moment about y."""
    izz: PositiveFloat
    """Moment about z."""
    ixy: float = 0.0
    """Product xy."""
    ixz: float = 0.0
    """Product xz."""
    iyz: float = 0.0
    """Product yz."""


Rgba = tuple[float, float, float, float]

_SHAPE_KEYS = ("box", "cylinder", "sphere", "capsule", "open_box", "mesh")


class Body(_Spec):
    """A rigid body with exactly one shape key (`box`, `cylinder`, `sphere`, `capsule`,
    `open_box` or `mesh`)."""

    box: tuple[PositiveFloat, PositiveFloat, PositiveFloat] | None = None
    """A box: size x, y, z in metres, centred on the body frame."""
    cylinder: Cylinder | None = None
    """A cylinder along the body z-axis."""
    sphere: Sphere | None = None
    """A sphere."""
    capsule: Capsule | None = None
    """A capsule along the body z-axis."""
    open_box: OpenBox | None = None
    """A lidless box (a bin), its frame at the floor's centre."""
    mesh: Mesh | None = None
    """A mesh file. Its collision geometry is the mesh's convex hull."""
    pose: Pose = Pose()
    """Pose of the body frame (for objects: at the start)."""
    friction: Annotated[float, Field(ge=0, le=5)] = 0.5
    """Coulomb friction coefficient (static = dynamic). 0.5 is wood or plastic on wood."""
    color: Rgba = (0.6, 0.6, 0.6, 1.0)
    """Display colour, RGBA in [0, 1]."""

    @model_validator(mode="after")
    def _exactly_one_shape(self) -> Body:
        given = [k for k in _SHAPE_KEYS if getattr(self, k) is not None]
        if len(given) != 1:
            listed = ", ".join(given) if given else "none"
            raise ValueError(
                f"a body needs exactly one shape key ({', '.join(_SHAPE_KEYS)}); got {listed}"
            )
        return self

    @property
    def shape_kind(self) -> str:
        """The name of the one shape key that is set."""
        return next(k for k in _SHAPE_KEYS if getattr(self, k) is not None)


class FixtureSpec(Body):
    """A body welded to the world: a table, a bin, a static obstacle."""


class ObjectSpec(Body):
    """A free body: it moves only when something pushes, grasps or drops it."""

    mass: PositiveFloat = 0.3
    """Mass in kg."""
    inertia: Inertia | None = None
    """Rotational inertia; computed from the shape as a uniform solid when omitted."""
    movable: bool = True
    """Whether skills may move this object on purpose (e.g. Rearrange). Objects with
    `movable: false` must only move when a goal says so."""


class RobotSpec(_Spec):
    """The manipulator: which robot, where its base is, and how it starts."""

    model: str | None = None
    """A registered robot (`mosaic show --models` lists them): `ur10e_gripper` (the default
    when neither `model` nor `description` is given), `panda`, or one an installed package
    registers."""
    description: str | RobotDescription | None = None
    """A robot description instead of a registered one: the path of a description file
    (relative to this file, or `package://NAME/...`), or the description inline."""
    file: str | None = None
    """Replaces the description's model file (URDF, SDF or MJCF), relative to this file or
    `package://NAME/...`; the names the description gives must exist in it."""
    base: Pose = Pose()
    """Pose of the robot base in the world."""
    home_deg: tuple[float, ...] = ()
    """Arm joint positions at home, degrees, one per arm joint; the description's home when
    empty (the loader reads it from the robot's description file)."""
    gripper_open_m: Annotated[float, Field(ge=0)] | None = None
    """Opening of each jaw at the start, metres from the centre; 80 % of the gripper's stroke
    when omitted (0.04 m for the shipped gripper)."""

    @model_validator(mode="after")
    def _one_source(self) -> RobotSpec:
        if self.model is not None and self.description is not None:
            raise ValueError("give either model (a registered robot) or description, not both")
        return self


class BoxRegion(_Spec):
    """An axis-aligned box in the world."""

    center: Vec3
    """Centre in world coordinates, metres."""
    size: tuple[PositiveFloat, PositiveFloat, PositiveFloat]
    """Size x, y, z in metres."""


class OnRegion(_Spec):
    """The slab just above a fixture's top face."""

    on: str
    """Name of the fixture (a box, or an open box for its floor)."""
    height: PositiveFloat = 0.1
    """Height of the slab above the top face, metres."""
    margin: Annotated[float, Field(ge=0)] = 0.0
    """Shrinks the slab inward from the fixture's edges, metres."""


def _region_tag(value: Any) -> str | None:
    if isinstance(value, dict):
        return "on" if "on" in value else "box"
    if isinstance(value, OnRegion):
        return "on"
    if isinstance(value, BoxRegion):
        return "box"
    return None


Region = Annotated[
    Annotated[BoxRegion, Tag("box")] | Annotated[OnRegion, Tag("on")],
    Discriminator(_region_tag),
]
"""A named volume: `{center, size}` or `{on: fixture}`."""


class PhysicsConfig(_Spec):
    """How skill rollouts are simulated."""

    time_step_s: Annotated[float, Field(gt=0, le=0.01)] = 4e-3
    """Discrete plant step (SAP solver, lagged contact approximation). Chosen by skill success
    on scenarios (a) and (b), 10 calls per skill and role: at 4e-3 every skill stayed within
    5 points of its success at 2e-3 for under half the wall time per simulated second; at
    8e-3 Push as a connector fell from 100 % to 60 % (plates dropped off the edge or missed)
    and Pick dropped a plate (docs/performance.md, "Choosing the time step")."""
    contact_model: Literal["point", "hydroelastic_with_fallback"] = "point"
    """Drake contact model. Point contact is 10x cheaper here; the jaws carry sphere pads so
    that it still holds a thin plate."""
    hunt_crossley_dissipation: Annotated[float, Field(gt=0)] = 5.0
    """Default dissipation, s/m. The default lets a resting plate sink at 2e-3 s steps."""
    penetration_tolerance_m: Annotated[float, Field(gt=0)] = 1e-3
    """Penetration beyond which a start state counts as in collision."""


class StartState(_Spec):
    """Overrides of the scene's poses and the robot's home configuration."""

    robot_deg: tuple[float, ...] | None = None
    """Arm joint positions at the start, degrees; the robot's home when omitted."""
    objects: dict[str, Pose] = {}
    """Start poses of some objects, replacing the poses given in the scene."""


class SkillSpec(_Spec):
    """One skill of a library: a registered implementation and how the planner may use it."""

    type: str
    """Registered skill type (`mosaic skills list`), e.g. `edge_pick`."""
    roles: list[Literal["generator", "connector"]] = Field(min_length=1)
    """Roles the planner may use it in; each must be one the type implements."""
    params: dict[str, Any] = {}
    """Parameters and their ranges, checked against the skill type's own `Params` model."""
    enabled: bool = True
    """Set false to keep a skill in a shared library without offering it to the planner."""


class SkillLibrary(_Spec):
    """A named set of skills that tasks share."""

    library: str
    """Name of the library."""
    description: str = ""
    """What the library is for."""
    skills: dict[str, SkillSpec] = Field(min_length=1)
    """Skills by the name plans refer to them by."""
    packages: dict[str, PackageSpec] = {}
    """Packages that `package://NAME/...` names resolve to (see the task's `packages`)."""


class PlannerConfig(_Spec):
    """Which planner runs, for how long, and with what seed."""

    algorithm: str = "mosaic"
    """Registered planner: `mosaic`, `roadmap`, `incremental_roadmap`, `options` or `cem`."""
    time_limit_s: PositiveFloat = 300.0
    """Wall-time budget of one solve, seconds."""
    seed: Annotated[int, Field(ge=0)] = 0
    """Seed of every random choice; the same seed and task give the same graph."""
    options: dict[str, Any] = {}
    """Planner-specific options, checked against the planner's own `Options` model
    (each planner's options are listed in docs/spec-reference.md); MOSAIC's oracle
    settings are `options.oracle`."""


class Scene(_Spec):
    """Everything physical: the robot, welded fixtures, free objects and named regions."""

    robot: RobotSpec = RobotSpec()
    """The manipulator."""
    fixtures: dict[str, FixtureSpec] = {}
    """Bodies welded to the world, by name."""
    objects: dict[str, ObjectSpec] = {}
    """Free bodies, by name."""
    regions: dict[str, Region] = {}
    """Named volumes that conditions and skills refer to."""
    directives: list[dict[str, Any]] | str = []
    """Extra Drake model directives: the list itself (the `.dmd.yaml` format), or the name of a
    `.dmd.yaml` file of them (a top-level `directives:` list) relative to this file. Files are
    named relative to the file that names them (inside the library root) or
    `package://NAME/...` (`package://drake/...` is the installed Drake's share/drake); nested
    `add_directives` are followed. A body a directive leaves free becomes an object, and a
    body welded to the world a fixture, named after its model instance (see docs/robots.md)."""
    physics: PhysicsConfig = PhysicsConfig()
    """Simulation settings."""

    @model_validator(mode="after")
    def _unique_names(self) -> Scene:
        both = sorted(set(self.fixtures) & set(self.objects))
        if both:
            raise ValueError(f"names used for both a fixture and an object: {', '.join(both)}")
        return self


class Task(_Spec):
    """A manipulation task: a scene, where it starts, what must hold at the end, the skills,
    and the planner."""

    mosaic: Literal[1] = 1
    """Version of the task language."""
    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")
    """Identifier of the task: letters, digits, `_` and `-`."""
    description: str = ""
    """What the task is, for people."""
    scene: Scene
    """The world."""
    start: Literal["scene"] | StartState = "scene"
    """`scene` (its poses and the robot's home), or overrides of them."""
    goal: Condition
    """The goal condition (xi_g), a boundary condition."""
    skills: str | SkillLibrary
    """A skill library: a path relative to this file (e.g. `../skills/tabletop.yaml`), a file
    inside an installed distribution (`pkg:mosaic-spec/data/skills/tabletop.yaml`), or inline."""
    planner: PlannerConfig = PlannerConfig()
    """Planner settings."""
    packages: dict[str, PackageSpec] = {}
    """Packages that `package://NAME/...` names (the robot, meshes, directives) resolve to:
    a folder relative to this file inside the library root, or
    `{distribution: NAME, path: ...}` for a folder of an installed Python distribution."""

    @field_validator("skills")
    @classmethod
    def _library_path(cls, value: str | SkillLibrary) -> str | SkillLibrary:
        if isinstance(value, str) and not value.endswith((".yaml", ".yml")):
            raise ValueError(f"a skill library path must end in .yaml or .yml, got {value!r}")
        return value

    def library(self) -> SkillLibrary:
        """The resolved skill library (the loader replaces a path with its content)."""
        if isinstance(self.skills, str):
            raise TypeError("skill library path not resolved; load the task with spec.load_task")
        return self.skills
