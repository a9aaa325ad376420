"""The geometry a task describes, resolved to world coordinates without Drake.

:class:`TaskGeometry` is what conditions, skills and checks need to know about
the scene as numbers: fixture poses and top faces, region boxes, object shapes
and start poses. :func:`compile_condition` turns a YAML condition into a
:class:`CompiledCondition` over :class:`~mosaic_spec.state.WorldState`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from math import radians

import numpy as np

from mosaic_spec.errors import Issue, SpecError
from mosaic_spec.geometry import (
    FloatArray,
    compose,
    quat_angle,
    quat_from_rpy,
    rotation_from_quat,
)
from mosaic_spec.spec import conditions as c
from mosaic_spec.spec.models import Body, BoxRegion, OnRegion, Pose, StartState, Task
from mosaic_spec.state import WorldState

__all__ = [
    "AxisAlignedBox",
    "CompiledCondition",
    "TaskGeometry",
    "body_points",
    "compile_condition",
    "pose_vector",
]

# Weight of one radian of orientation error in condition distances; matches
# StateDistanceWeights.angle so that pairing by state and by condition agree.
_ANGLE_WEIGHT = 0.05


def pose_vector(pose: Pose, frames: Mapping[str, FloatArray]) -> FloatArray:
    """World pose 7-vector of a spec pose, composing with the frame it is relative to.

    Raises:
        KeyError: If ``pose.relative_to`` names no known frame.
    """
    if pose.quaternion_wxyz is not None:
        q = np.asarray(pose.quaternion_wxyz, dtype=float)
        q /= np.linalg.norm(q)
    elif pose.rpy_deg is not None:
        q = quat_from_rpy([radians(a) for a in pose.rpy_deg])
    else:
        q = np.array([1.0, 0.0, 0.0, 0.0])
    X_FB = np.concatenate([np.asarray(pose.xyz, dtype=float), q])
    return compose(frames[pose.relative_to], X_FB)


@dataclass(frozen=True)
class AxisAlignedBox:
    """A world-aligned box, ``lo <= p <= hi`` componentwise (metres)."""

    lo: FloatArray
    hi: FloatArray

    def contains(self, p: FloatArray) -> bool:
        """Whether a point is inside (boundary included)."""
        return bool(np.all(p >= self.lo) and np.all(p <= self.hi))

    def distance(self, p: FloatArray) -> float:
        """Euclidean distance from a point to the box, 0 inside."""
        gap = np.maximum(0.0, np.maximum(self.lo - p, p - self.hi))
        return float(np.linalg.norm(gap))

    @property
    def center(self) -> FloatArray:
        """Centre point."""
        return 0.5 * (self.lo + self.hi)


def _cylinder_points(radius: float, half_length: float, n: int = 16) -> FloatArray:
    angles = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    top = np.column_stack([ring, np.full(n, half_length)])
    bottom = np.column_stack([ring, np.full(n, -half_length)])
    return np.vstack([top, bottom])


def _box_points(size: Iterable[float]) -> FloatArray:
    hx, hy, hz = (0.5 * s for s in size)
    return np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1)
                     for sz in (-1, 1)])


def body_points(body: Body) -> FloatArray:
    """Points in the body frame whose convex hull bounds the shape, shape (N, 3).

    Spheres and capsules are bounded by boxes; meshes, which are not read
    here, by a 1 cm cube, so conditions on mesh objects use their origin only.
    """
    if body.box is not None:
        return _box_points(body.box)
    if body.cylinder is not None:
        return _cylinder_points(body.cylinder.radius, 0.5 * body.cylinder.length)
    if body.sphere is not None:
        r = body.sphere.radius
        return _box_points((2 * r, 2 * r, 2 * r))
    if body.capsule is not None:
        r = body.capsule.radius
        return _cylinder_points(r, 0.5 * body.capsule.length + r)
    if body.open_box is not None:
        sx, sy, sz = body.open_box.size
        return _box_points((sx, sy, sz)) + np.array([0.0, 0.0, 0.5 * sz])
    return _box_points((0.01, 0.01, 0.01))


def _world_points(body: Body, X_WB: FloatArray) -> FloatArray:
    R = rotation_from_quat(X_WB[3:])
    return np.asarray(body_points(body) @ R.T + X_WB[:3])


@dataclass(frozen=True)
class TopFace:
    """The top face of a fixture as a world-aligned rectangle at height ``z``."""

    lo: FloatArray  # (2,) x, y
    hi: FloatArray
    z: float


@dataclass(frozen=True)
class TaskGeometry:
    """A task's scene resolved to world coordinates.

    Attributes:
        task: The task it was built from.
        X_WF: World pose of every fixture.
        X_WO_start: World pose of every free object at the start.
        q_arm_start: Arm joint positions at the start, radians.
        regions: Every named region as a world-aligned box.
        top_faces: The top face of every box-like fixture.
    """

    task: Task
    X_WF: Mapping[str, FloatArray]
    X_WO_start: Mapping[str, FloatArray]
    q_arm_start: FloatArray
    regions: Mapping[str, AxisAlignedBox]
    top_faces: Mapping[str, TopFace]

    @classmethod
    def from_task(cls, task: Task) -> TaskGeometry:
        """Resolve every pose and region of a task.

        Raises:
            SpecError: If a pose is relative to an unknown frame, or a region is on an
                unknown fixture.
        """
        issues: list[Issue] = []
        scene = task.scene
        frames: dict[str, FloatArray] = {"world": np.array([0.0, 0, 0, 1, 0, 0, 0])}
        # Fixtures may be relative to fixtures listed earlier; resolve in order.
        for name, fixture in scene.fixtures.items():
            try:
                frames[name] = pose_vector(fixture.pose, frames)
            except KeyError:
                issues.append(_unknown_frame(fixture.pose.relative_to, frames,
                                             ("scene", "fixtures", name, "pose", "relative_to")))
        X_WF = {n: frames[n] for n in scene.fixtures if n in frames}
        start = task.start if isinstance(task.start, StartState) else StartState()
        X_WO: dict[str, FloatArray] = {}
        for name, obj in scene.objects.items():
            key: tuple[str | int, ...] = ("scene", "objects", name, "pose", "relative_to")
            pose = obj.pose
            if name in start.objects:
                pose, key = start.objects[name], ("start", "objects", name, "relative_to")
            try:
                X_WO[name] = pose_vector(pose, frames)
            except KeyError:
                issues.append(_unknown_frame(pose.relative_to, frames, key))
        for name in start.objects:
            if name not in scene.objects:
                issues.append(Issue("unknown_object",
                                    f"start names object '{name}', which the scene does not "
                                    f"have; objects are: {_listing(scene.objects)}",
                                    key_path=("start", "objects", name)))
        top_faces = {n: _top_face(scene.fixtures[n], X) for n, X in X_WF.items()}
        regions: dict[str, AxisAlignedBox] = {}
        for name, region in scene.regions.items():
            if isinstance(region, BoxRegion):
                center, half = np.asarray(region.center), 0.5 * np.asarray(region.size)
                regions[name] = AxisAlignedBox(center - half, center + half)
            elif isinstance(region, OnRegion):
                face = top_faces.get(region.on)
                if face is None:
                    issues.append(Issue("unknown_fixture",
                                        f"region '{name}' is on '{region.on}', which is not a "
                                        f"fixture; fixtures are: {_listing(scene.fixtures)}",
                                        key_path=("scene", "regions", name, "on")))
                    continue
                m = region.margin
                regions[name] = AxisAlignedBox(
                    np.array([face.lo[0] + m, face.lo[1] + m, face.z]),
                    np.array([face.hi[0] - m, face.hi[1] - m, face.z + region.height]),
                )
        if issues:
            raise SpecError(issues=issues)
        q_start_deg = (start.robot_deg if start.robot_deg is not None
                       else scene.robot.home_deg)
        return cls(task, X_WF, X_WO, np.radians(np.asarray(q_start_deg, dtype=float)),
                   regions, top_faces)

    def object_body(self, name: str) -> Body:
        """The spec of a free object."""
        return self.task.scene.objects[name]

    def lowest_z(self, name: str, X_WO: FloatArray) -> float:
        """Height of the lowest point of an object at a pose, metres."""
        return float(_world_points(self.object_body(name), X_WO)[:, 2].min())

    def overhang(self, name: str, X_WO: FloatArray, fixture: str) -> float:
        """How far the object reaches beyond an edge of a fixture's top face (the edge it
        overhangs most), metres; negative when it lies wholly inside the face."""
        face = self.top_faces[fixture]
        xy = _world_points(self.object_body(name), X_WO)[:, :2]
        beyond = np.concatenate([xy[:, 0] - face.hi[0], face.lo[0] - xy[:, 0],
                                 xy[:, 1] - face.hi[1], face.lo[1] - xy[:, 1]])
        return float(beyond.max())


def _top_face(body: Body, X_WF: FloatArray) -> TopFace:
    pts = _world_points(body, X_WF)
    if body.open_box is not None:
        # The floor of a bin is what things rest on.
        floor_z = float(X_WF[2] + body.open_box.wall)
        w = body.open_box.wall
        lo, hi = pts[:, :2].min(axis=0) + w, pts[:, :2].max(axis=0) - w
        return TopFace(lo, hi, floor_z)
    return TopFace(pts[:, :2].min(axis=0), pts[:, :2].max(axis=0), float(pts[:, 2].max()))


def _listing(names: Iterable[str]) -> str:
    listed = sorted(names)
    return ", ".join(listed) if listed else "(none)"


def _unknown_frame(name: str, frames: Mapping[str, FloatArray],
                   key_path: tuple[str | int, ...]) -> Issue:
    return Issue("unknown_frame",
                 f"pose is relative to '{name}', which is not a known frame; valid frames "
                 f"are world and the fixtures listed before it: {_listing(frames)}",
                 key_path=key_path)


@dataclass(frozen=True)
class CompiledCondition:
    """A boundary condition as two functions of a world state.

    Attributes:
        holds: Whether the condition holds.
        distance: A measure >= 0 of how far the state is from satisfying it; 0 exactly
            where ``holds`` is true.
        text: A short human-readable form, for logs and reports.
    """

    holds: Callable[[WorldState], bool]
    distance: Callable[[WorldState], float]
    text: str


def _excess(value: float, tol: float) -> float:
    return max(0.0, value - tol)


def compile_condition(cond: c.Condition, geometry: TaskGeometry,
                      key_path: tuple[str | int, ...] = ("goal",)) -> CompiledCondition:
    """Compile a condition against a task's geometry.

    Raises:
        SpecError: Listing every object, region or fixture the condition names that the
            scene does not have.
    """
    issues: list[Issue] = []
    compiled = _compile(cond, geometry, key_path, issues)
    if issues:
        raise SpecError(issues=issues)
    return compiled


def _check_name(kind: str, name: str, valid: Iterable[str], key_path: tuple[str | int, ...],
                issues: list[Issue]) -> None:
    valid = list(valid)
    if name not in valid:
        issues.append(Issue(f"unknown_{kind}",
                            f"no {kind} named '{name}'; {kind}s are: {_listing(valid)}",
                            key_path=key_path))


def _compile(cond: c.Condition, g: TaskGeometry, path: tuple[str | int, ...],
             issues: list[Issue]) -> CompiledCondition:
    objects = g.task.scene.objects
    if isinstance(cond, c.ObjectInRegion):
        a = cond.object_in_region
        p = (*path, "object_in_region")
        _check_name("object", a.object, objects, (*p, "object"), issues)
        _check_name("region", a.region, g.regions, (*p, "region"), issues)
        region = g.regions.get(a.region, AxisAlignedBox(np.zeros(3), np.zeros(3)))
        return CompiledCondition(lambda s: region.contains(s.position(a.object)),
                                 lambda s: region.distance(s.position(a.object)),
                                 f"{a.object} in {a.region}")
    if isinstance(cond, c.ObjectNearPose):
        n = cond.object_near_pose
        _check_name("object", n.object, objects, (*path, "object_near_pose", "object"), issues)
        target_p = np.asarray(n.pose.xyz, dtype=float)
        target_q = None if n.pose.rpy_deg is None else quat_from_rpy(np.radians(n.pose.rpy_deg))
        tol_angle = radians(n.angle_tol_deg)

        def near_distance(s: WorldState) -> float:
            d = _excess(float(np.linalg.norm(s.position(n.object) - target_p)), n.position_tol)
            if target_q is not None:
                d += _ANGLE_WEIGHT * _excess(quat_angle(s.quaternion(n.object), target_q),
                                             tol_angle)
            return d

        return CompiledCondition(lambda s: near_distance(s) == 0.0, near_distance,
                                 f"{n.object} near {list(n.pose.xyz)}")
    if isinstance(cond, c.ObjectNotMoved):
        m = cond.object_not_moved
        for i, name in enumerate(m.objects):
            _check_name("object", name, objects, (*path, "object_not_moved", "objects", i),
                        issues)
        tol_angle = radians(m.angle_tol_deg)
        starts = {o: g.X_WO_start[o] for o in m.objects if o in g.X_WO_start}

        def moved_distance(s: WorldState) -> float:
            total = 0.0
            for name, X0 in starts.items():
                X = s.X_WO[name]
                total += _excess(float(np.linalg.norm(X[:3] - X0[:3])), m.position_tol)
                total += _ANGLE_WEIGHT * _excess(quat_angle(X[3:], X0[3:]), tol_angle)
            return total

        return CompiledCondition(lambda s: moved_distance(s) == 0.0, moved_distance,
                                 f"{', '.join(m.objects)} not moved")
    if isinstance(cond, c.ObjectOverhangs):
        o = cond.object_overhangs
        p = (*path, "object_overhangs")
        _check_name("object", o.object, objects, (*p, "object"), issues)
        _check_name("fixture", o.fixture, g.top_faces, (*p, "fixture"), issues)

        def overhang_distance(s: WorldState) -> float:
            return _excess(o.min_overhang_m, g.overhang(o.object, s.X_WO[o.object], o.fixture))

        return CompiledCondition(lambda s: overhang_distance(s) == 0.0, overhang_distance,
                                 f"{o.object} overhangs {o.fixture} by {o.min_overhang_m} m")
    if isinstance(cond, c.RobotNear):
        r = cond.robot_near
        q_target = np.radians(np.asarray(r.q_deg, dtype=float))
        if len(r.q_deg) != len(g.task.scene.robot.home_deg):
            issues.append(Issue("wrong_length",
                                f"robot_near needs {len(g.task.scene.robot.home_deg)} joint "
                                f"values, got {len(r.q_deg)}",
                                key_path=(*path, "robot_near", "q_deg")))
        tol = radians(r.tol_deg)

        def robot_distance(s: WorldState) -> float:
            if s.q_arm.shape != q_target.shape:
                return float("inf")
            return _excess(float(np.max(np.abs(s.q_arm - q_target))), tol)

        return CompiledCondition(lambda s: robot_distance(s) == 0.0, robot_distance,
                                 "robot near configuration")
    if isinstance(cond, c.Grasped):
        name = cond.grasped.object
        _check_name("object", name, objects, (*path, "grasped", "object"), issues)
        return CompiledCondition(lambda s: s.grasped == name,
                                 lambda s: 0.0 if s.grasped == name else 1.0,
                                 f"{name} grasped")
    if isinstance(cond, c.RestingOn):
        ro = cond.resting_on
        p = (*path, "resting_on")
        _check_name("object", ro.object, objects, (*p, "object"), issues)
        _check_name("fixture", ro.fixture, g.top_faces, (*p, "fixture"), issues)

        def resting_distance(s: WorldState) -> float:
            face = g.top_faces[ro.fixture]
            X = s.X_WO[ro.object]
            gap = abs(g.lowest_z(ro.object, X) - face.z)
            xy = X[:2]
            outside = np.maximum(0.0, np.maximum(face.lo - xy, xy - face.hi))
            return _excess(gap, ro.height_tol) + float(np.linalg.norm(outside))

        return CompiledCondition(lambda s: resting_distance(s) == 0.0, resting_distance,
                                 f"{ro.object} resting on {ro.fixture}")
    if isinstance(cond, c.All):
        parts = [_compile(sub, g, (*path, "all", i), issues) for i, sub in enumerate(cond.all)]
        return CompiledCondition(lambda s: all(q.holds(s) for q in parts),
                                 lambda s: sum(q.distance(s) for q in parts),
                                 " and ".join(f"({q.text})" for q in parts))
    if isinstance(cond, c.Any_):
        parts = [_compile(sub, g, (*path, "any", i), issues) for i, sub in enumerate(cond.any)]
        return CompiledCondition(lambda s: any(q.holds(s) for q in parts),
                                 lambda s: min(q.distance(s) for q in parts),
                                 " or ".join(f"({q.text})" for q in parts))
    if isinstance(cond, c.Not):
        inner = _compile(cond.not_, g, (*path, "not"), issues)
        # A negation has no metric; a constant keeps "0 exactly where it holds".
        return CompiledCondition(lambda s: not inner.holds(s),
                                 lambda s: 1.0 if inner.holds(s) else 0.0,
                                 f"not ({inner.text})")
    raise TypeError(f"unhandled condition type {type(cond).__name__}")
