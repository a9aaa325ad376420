"""The geometry a task describes, resolved to world coordinates without Drake.

:class:`TaskGeometry` is what conditions, skills and checks need to know about
the scene as numbers: fixture poses and top faces, region boxes, object shapes
and start poses. :mod:`mosaic_spec.spec.compile_conditions` turns YAML
conditions into functions of a world state over it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from math import radians
from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.errors import Issue, SpecError
from mosaic_spec.geometry import FloatArray, compose, quat_from_rpy, rotation_from_quat
from mosaic_spec.spec._names import listing
from mosaic_spec.spec.jaw_stroke import jaw_stroke_m
from mosaic_spec.spec.models import Body, BoxRegion, OnRegion, Pose, StartState, Task

if TYPE_CHECKING:
    from mosaic_spec.spec.robots import LoadedRobot

__all__ = [
    "AxisAlignedBox",
    "TaskGeometry",
    "TopFace",
    "body_points",
    "pose_vector",
]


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
        jaw_stroke_m: Each jaw's travel from closed to open, metres, as the robot's
            description or model file gives it (:func:`jaw_stroke_m`); None when the task
            was resolved without its robot.
    """

    task: Task
    X_WF: Mapping[str, FloatArray]
    X_WO_start: Mapping[str, FloatArray]
    q_arm_start: FloatArray
    regions: Mapping[str, AxisAlignedBox]
    top_faces: Mapping[str, TopFace]
    jaw_stroke_m: float | None = None

    @classmethod
    def from_task(cls, task: Task, robot: LoadedRobot | None = None) -> TaskGeometry:
        """Resolve every pose and region of a task (and, given its loaded robot, the
        stroke of its jaws).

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
                                    f"have; objects are: {listing(scene.objects)}",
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
                                        f"fixture; fixtures are: {listing(scene.fixtures)}",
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
        stroke = None if robot is None else jaw_stroke_m(robot.description, robot.model_file)
        return cls(task, X_WF, X_WO, np.radians(np.asarray(q_start_deg, dtype=float)),
                   regions, top_faces, stroke)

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


def _unknown_frame(name: str, frames: Mapping[str, FloatArray],
                   key_path: tuple[str | int, ...]) -> Issue:
    return Issue("unknown_frame",
                 f"pose is relative to '{name}', which is not a known frame; valid frames "
                 f"are world and the fixtures listed before it: {listing(frames)}",
                 key_path=key_path)
