"""Boundary conditions compiled into functions of a world state.

:func:`compile_condition` turns a YAML condition (:mod:`mosaic_spec.spec.conditions`)
into a :class:`CompiledCondition` over :class:`~mosaic_spec.state.WorldState`,
against the numbers of a :class:`~mosaic_spec.spec.task_geometry.TaskGeometry`.
Each condition type has one compile function, chosen by dispatch on the type;
a new condition type is one more ``@_compile.register`` function.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import singledispatch
from math import radians

import numpy as np

from mosaic_spec.errors import Issue, SpecError
from mosaic_spec.geometry import FloatArray, quat_angle, quat_from_rpy
from mosaic_spec.spec import conditions as c
from mosaic_spec.spec._names import listing
from mosaic_spec.spec.task_geometry import AxisAlignedBox, TaskGeometry
from mosaic_spec.state import WorldState

__all__ = ["CompiledCondition", "compile_condition"]

# Weight of one radian of orientation error in condition distances; matches
# StateDistanceWeights.angle so that pairing by state and by condition agree.
_ANGLE_WEIGHT = 0.05

_Path = tuple[str | int, ...]


@dataclass(frozen=True)
class CompiledCondition:
    """A boundary condition as two functions of a world state.

    Attributes:
        holds: Whether the condition holds.
        distance: A measure >= 0 of how far the state is from satisfying it; 0 exactly
            where ``holds`` is true.
        text: A short human-readable form, for logs and reports.
        names: The objects the condition names.
        places: The objects it puts in a region (``object_in_region``, not negated).
        parts: The conjuncts of an ``all``, compiled (empty for any other condition).
    """

    holds: Callable[[WorldState], bool]
    distance: Callable[[WorldState], float]
    text: str
    names: frozenset[str] = frozenset()
    places: frozenset[str] = frozenset()
    parts: tuple[CompiledCondition, ...] = ()

    def about(self, obj: str) -> CompiledCondition:
        """The part of the condition a skill acting on ``obj`` must achieve: the condition
        without the conjuncts that name only *other* objects it places in regions (a goal
        "plate and can in the bin" is "plate in the bin" for a skill that carries the
        plate). A condition that places no other object is returned as it is.
        """
        others = {name for part in self.parts for name in part.places} - {obj}
        keep = [p for p in self.parts if not (p.names and p.names <= others)]
        if len(keep) == len(self.parts):
            return self
        return _junction(keep, all, sum, " and ")

    def part_holds(self, state: WorldState) -> tuple[bool, ...]:
        """Whether each conjunct holds (the condition itself when it is not an ``all``)."""
        return tuple(p.holds(state) for p in self.parts) if self.parts else (self.holds(state),)


def compile_condition(cond: c.Condition, geometry: TaskGeometry,
                      key_path: _Path = ("goal",)) -> CompiledCondition:
    """Compile a condition against a task's geometry.

    Args:
        cond: The condition, as validated from YAML.
        geometry: The task's resolved geometry.
        key_path: Where the condition is written, for the key paths of issues.

    Returns:
        The condition as functions of a world state.

    Raises:
        SpecError: Listing every object, region or fixture the condition names that the
            scene does not have.
    """
    compiler = _Compiler(geometry)
    compiled = compiler.compile(cond, key_path)
    if compiler.issues:
        raise SpecError(issues=compiler.issues)
    return compiled


@dataclass
class _Compiler:
    """One compilation: the geometry it is against and the issues found so far."""

    g: TaskGeometry
    issues: list[Issue] = field(default_factory=list)

    @property
    def objects(self) -> Iterable[str]:
        return self.g.task.scene.objects

    def compile(self, cond: c.Condition, path: _Path) -> CompiledCondition:
        return _compile(cond, self, path)

    def compile_each(self, conds: Iterable[c.Condition], path: _Path) -> list[CompiledCondition]:
        return [self.compile(sub, (*path, i)) for i, sub in enumerate(conds)]

    def check_name(self, kind: str, name: str, valid: Iterable[str], key_path: _Path) -> None:
        valid = list(valid)
        if name not in valid:
            self.issues.append(Issue(f"unknown_{kind}",
                                     f"no {kind} named '{name}'; {kind}s are: {listing(valid)}",
                                     key_path=key_path))

    def check_object_and(self, path: _Path, obj: str, kind: str, name: str,
                         valid: Iterable[str]) -> None:
        """Checks the ``object`` and the ``kind`` key (region, fixture) of a condition."""
        self.check_name("object", obj, self.objects, (*path, "object"))
        self.check_name(kind, name, valid, (*path, kind))


def _excess(value: float, tol: float) -> float:
    return max(0.0, value - tol)


def _add_pose_excess(total: float, p: FloatArray, p_target: FloatArray, position_tol: float,
                     q: FloatArray, q_target: FloatArray | None, angle_tol: float) -> float:
    """``total`` plus how far a position and orientation are beyond their tolerances.

    One radian of orientation counts as ``_ANGLE_WEIGHT`` metres; no target orientation
    means orientation is ignored. The two terms are added to ``total`` one at a time.
    """
    total += _excess(float(np.linalg.norm(p - p_target)), position_tol)
    if q_target is not None:
        total += _ANGLE_WEIGHT * _excess(quat_angle(q, q_target), angle_tol)
    return total


def _by_distance(distance: Callable[[WorldState], float], text: str,
                 names: Iterable[str] = ()) -> CompiledCondition:
    """A condition that holds exactly where its distance is 0."""
    return CompiledCondition(lambda s: distance(s) == 0.0, distance, text, frozenset(names))


@singledispatch
def _compile(cond: c.Condition, compiler: _Compiler, path: _Path) -> CompiledCondition:
    raise TypeError(f"unhandled condition type {type(cond).__name__}")


@_compile.register(c.ObjectInRegion)
def _object_in_region(cond: c.ObjectInRegion, compiler: _Compiler,
                      path: _Path) -> CompiledCondition:
    a, g = cond.object_in_region, compiler.g
    compiler.check_object_and((*path, "object_in_region"), a.object, "region", a.region, g.regions)
    region = g.regions.get(a.region, AxisAlignedBox(np.zeros(3), np.zeros(3)))
    return CompiledCondition(lambda s: region.contains(s.position(a.object)),
                             lambda s: region.distance(s.position(a.object)),
                             f"{a.object} in {a.region}", frozenset({a.object}),
                             frozenset({a.object}))


@_compile.register(c.ObjectNearPose)
def _object_near_pose(cond: c.ObjectNearPose, compiler: _Compiler,
                      path: _Path) -> CompiledCondition:
    n = cond.object_near_pose
    compiler.check_name("object", n.object, compiler.objects,
                        (*path, "object_near_pose", "object"))
    target_p = np.asarray(n.pose.xyz, dtype=float)
    target_q = None if n.pose.rpy_deg is None else quat_from_rpy(np.radians(n.pose.rpy_deg))
    tol_angle = radians(n.angle_tol_deg)

    def near_distance(s: WorldState) -> float:
        return _add_pose_excess(0.0, s.position(n.object), target_p, n.position_tol,
                                s.quaternion(n.object), target_q, tol_angle)

    return _by_distance(near_distance, f"{n.object} near {list(n.pose.xyz)}", [n.object])


@_compile.register(c.ObjectNotMoved)
def _object_not_moved(cond: c.ObjectNotMoved, compiler: _Compiler,
                      path: _Path) -> CompiledCondition:
    m, g = cond.object_not_moved, compiler.g
    for i, name in enumerate(m.objects):
        compiler.check_name("object", name, compiler.objects,
                            (*path, "object_not_moved", "objects", i))
    tol_angle = radians(m.angle_tol_deg)
    starts = {o: g.X_WO_start[o] for o in m.objects if o in g.X_WO_start}

    def moved_distance(s: WorldState) -> float:
        total = 0.0
        for name, X0 in starts.items():
            X = s.X_WO[name]
            total = _add_pose_excess(total, X[:3], X0[:3], m.position_tol, X[3:], X0[3:],
                                     tol_angle)
        return total

    return _by_distance(moved_distance, f"{', '.join(m.objects)} not moved", m.objects)


@_compile.register(c.ObjectOverhangs)
def _object_overhangs(cond: c.ObjectOverhangs, compiler: _Compiler,
                      path: _Path) -> CompiledCondition:
    o, g = cond.object_overhangs, compiler.g
    compiler.check_object_and((*path, "object_overhangs"), o.object, "fixture", o.fixture,
                              g.top_faces)

    def overhang_distance(s: WorldState) -> float:
        return _excess(o.min_overhang_m, g.overhang(o.object, s.X_WO[o.object], o.fixture))

    return _by_distance(overhang_distance,
                        f"{o.object} overhangs {o.fixture} by {o.min_overhang_m} m", [o.object])


@_compile.register(c.RobotNear)
def _robot_near(cond: c.RobotNear, compiler: _Compiler, path: _Path) -> CompiledCondition:
    r, home_deg = cond.robot_near, compiler.g.task.scene.robot.home_deg
    q_target = np.radians(np.asarray(r.q_deg, dtype=float))
    if len(r.q_deg) != len(home_deg):
        compiler.issues.append(Issue("wrong_length",
                                     f"robot_near needs {len(home_deg)} joint "
                                     f"values, got {len(r.q_deg)}",
                                     key_path=(*path, "robot_near", "q_deg")))
    tol = radians(r.tol_deg)

    def robot_distance(s: WorldState) -> float:
        if s.q_arm.shape != q_target.shape:
            return float("inf")
        return _excess(float(np.max(np.abs(s.q_arm - q_target))), tol)

    return _by_distance(robot_distance, "robot near configuration")


@_compile.register(c.Grasped)
def _grasped(cond: c.Grasped, compiler: _Compiler, path: _Path) -> CompiledCondition:
    name = cond.grasped.object
    compiler.check_name("object", name, compiler.objects, (*path, "grasped", "object"))
    return CompiledCondition(lambda s: s.grasped == name,
                             lambda s: 0.0 if s.grasped == name else 1.0,
                             f"{name} grasped", frozenset({name}))


@_compile.register(c.RestingOn)
def _resting_on(cond: c.RestingOn, compiler: _Compiler, path: _Path) -> CompiledCondition:
    ro, g = cond.resting_on, compiler.g
    compiler.check_object_and((*path, "resting_on"), ro.object, "fixture", ro.fixture,
                              g.top_faces)

    def resting_distance(s: WorldState) -> float:
        face = g.top_faces[ro.fixture]
        X = s.X_WO[ro.object]
        gap = abs(g.lowest_z(ro.object, X) - face.z)
        xy = X[:2]
        outside = np.maximum(0.0, np.maximum(face.lo - xy, xy - face.hi))
        return _excess(gap, ro.height_tol) + float(np.linalg.norm(outside))

    return _by_distance(resting_distance, f"{ro.object} resting on {ro.fixture}", [ro.object])


@_compile.register(c.All)
def _all(cond: c.All, compiler: _Compiler, path: _Path) -> CompiledCondition:
    return _junction(compiler.compile_each(cond.all, (*path, "all")), all, sum, " and ")


@_compile.register(c.Any_)
def _any(cond: c.Any_, compiler: _Compiler, path: _Path) -> CompiledCondition:
    return _junction(compiler.compile_each(cond.any, (*path, "any")), any, min, " or ")


def _junction(parts: list[CompiledCondition], holds: Callable[[Iterable[bool]], bool],
              total: Callable[[Iterable[float]], float], word: str) -> CompiledCondition:
    """``all`` (distances summed) or ``any`` (the nearest distance) of compiled parts.

    An ``all`` keeps its conjuncts (``parts``), so that a planner sees which of a goal's
    objects are placed, and a skill the part about its own object (``about``). An ``any``
    places an object only if every alternative does.
    """
    names = frozenset().union(*(q.names for q in parts))
    conjunction = holds is all
    places = (frozenset().union(*(q.places for q in parts)) if conjunction else
              frozenset.intersection(*(q.places for q in parts)) if parts else frozenset())
    return CompiledCondition(lambda s: holds(q.holds(s) for q in parts),
                             lambda s: total(q.distance(s) for q in parts),
                             word.join(f"({q.text})" for q in parts), names, places,
                             tuple(parts) if conjunction else ())


@_compile.register(c.Not)
def _not(cond: c.Not, compiler: _Compiler, path: _Path) -> CompiledCondition:
    inner = compiler.compile(cond.not_, (*path, "not"))
    # A negation has no metric; a constant keeps "0 exactly where it holds".
    return CompiledCondition(lambda s: not inner.holds(s),
                             lambda s: 1.0 if inner.holds(s) else 0.0,
                             f"not ({inner.text})", inner.names)
