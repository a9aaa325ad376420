"""What each skill of a library does for one task, and whether the task's goal is served.

A shared library is written for many tasks, so a task will often leave some of its
skills with nothing to do: a push trained on plates has no work in a task of cans, a
rim pinch none in a task of boxes. Such a skill is *left out* of that task (never
built, never called; ``mosaic show`` says why), and the task is refused only when a
part of its goal has no skill left that could act on its object
(:func:`goal_service_issues`). Nothing here imports Drake.

A skill's objects, for one task:

* a skill whose ``object`` the library names acts on that object;
* a skill whose ``object`` is left out acts on the objects the goal puts in regions
  that it fits (its ``object_fits`` and the shape its ``SceneRef`` asks for);
* any other skill acts on every object of the scene it fits, narrowed by its own
  ``SkillParams.acts_on`` (rearrange: not the objects it excludes).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from mosaic_spec.errors import Issue
from mosaic_spec.spec import conditions as c
from mosaic_spec.spec.goal_objects import object_fit, placed_objects
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.scene_markers import library_params, scene_refs
from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = ["GoalPart", "SkillUse", "goal_parts", "goal_service_issues", "library_use",
           "part_holds_at_start", "skill_use", "unfit_reason"]


@dataclass(frozen=True)
class SkillUse:
    """What one skill of the library does for a task.

    Attributes:
        skill: The skill's name in the library.
        objects: The objects it may act on in this task, in scene order.
        left_out: Why it has nothing to do in this task (then it is never built nor
            called), or None.
    """

    skill: str
    objects: tuple[str, ...]
    left_out: str | None = None
    needs_held: bool = False

    def takes(self, obj: str) -> bool:
        """Whether it may move ``obj`` from where it lies (not only once it is held)."""
        return obj in self.objects and not self.needs_held

    def __str__(self) -> str:
        if self.left_out is not None:
            return f"{self.skill}: {self.left_out}"
        held = " once another skill holds it" if self.needs_held else ""
        return f"{self.skill}: acts on {', '.join(self.objects)}{held}"


@dataclass(frozen=True)
class GoalPart:
    """One ``object_in_region`` of the goal that is not negated, with where it is written.

    Attributes:
        object: The object the part places.
        region: The region it must be in.
        key_path: Where the part is written in the task (``goal.all.2``).
    """

    object: str
    region: str
    key_path: tuple[str | int, ...]


def unfit_reason(params: BaseModel, geometry: TaskGeometry, obj: str) -> str | None:
    """Why a skill cannot act on ``obj`` (the one fit test, :func:`object_fit`); None when
    it can."""
    return object_fit(params, geometry, obj)


def _object_field(params: BaseModel) -> str | None:
    """The params field that names the one object a call acts on, if the model has one."""
    return next((name for name, ref in scene_refs(type(params)).items()
                 if ref.kind == "object" and ref.resolve == "goal_object"), None)


def skill_use(name: str, params: BaseModel, geometry: TaskGeometry,
              enabled: bool = True) -> SkillUse:
    """What a skill with validated params does for the task of ``geometry``."""
    if not enabled:
        return SkillUse(name, (), "enabled: false")
    scene_objects = list(geometry.task.scene.objects)
    held = bool(getattr(params, "needs_held", False))
    field = _object_field(params)
    if field is not None and getattr(params, field) is not None:
        return SkillUse(name, (getattr(params, field),), needs_held=held)  # named
    if field is not None:
        # Without the compiled scene, a goal may name bodies its directives add: those are
        # judged by the full check, when the scene knows them.
        placed = [obj for obj in placed_objects(geometry.task) if obj in scene_objects]
        if not placed:
            return SkillUse(name, (), "the goal puts no object in a region, and the "
                                      f"library names no {field} for it")
        why = {obj: unfit_reason(params, geometry, obj) for obj in placed}
        fitting = tuple(obj for obj in placed if why[obj] is None)
        if not fitting:
            return SkillUse(name, (), "it fits none of the objects the goal puts in "
                                      f"regions: {'; '.join(str(w) for w in why.values())}")
        return SkillUse(name, fitting, needs_held=held)
    narrowed = getattr(params, "acts_on", None)
    candidates = [obj for obj in (narrowed(geometry) if narrowed is not None else scene_objects)
                  if obj in scene_objects]
    why = {obj: unfit_reason(params, geometry, obj) for obj in candidates}
    fitting = tuple(obj for obj in scene_objects if obj in why and why[obj] is None)
    if not fitting:
        reasons = "; ".join(str(w) for w in why.values()) or "it may act on none"
        return SkillUse(name, (), f"it fits no object of the scene: {reasons}")
    return SkillUse(name, fitting, needs_held=held)


def library_use(loaded: LoadedTask, geometry: TaskGeometry) -> dict[str, SkillUse]:
    """:func:`skill_use` of every skill of a task's library whose type is registered and
    whose params validate (the others are reported by ``mosaic validate``)."""
    return {name: skill_use(name, params, geometry, enabled=spec.enabled)
            for name, spec, params in library_params(loaded)}


def _leaves(cond: c.Condition, path: tuple[str | int, ...], negated: bool = False
            ) -> Iterator[tuple[Any, tuple[str | int, ...], bool]]:
    """Every leaf of a condition with its key path and whether it is under an odd number
    of ``not``; the branches of an ``any`` are left out (no one of them is required)."""
    if isinstance(cond, c.All):
        for i, sub in enumerate(cond.all):
            yield from _leaves(sub, (*path, "all", i), negated)
    elif isinstance(cond, c.Not):
        yield from _leaves(cond.not_, (*path, "not"), not negated)
    elif not isinstance(cond, c.Any_):
        yield cond, path, negated


def goal_parts(task: Any) -> list[GoalPart]:
    """The goal's required ``object_in_region`` parts (not negated, not in an ``any``)."""
    return [GoalPart(leaf.object_in_region.object, leaf.object_in_region.region, path)
            for leaf, path, negated in _leaves(task.goal, ("goal",))
            if not negated and isinstance(leaf, c.ObjectInRegion)]


def part_holds_at_start(geometry: TaskGeometry, part: GoalPart) -> bool:
    """Whether a part holds before anything moves (nothing need act on its object)."""
    X = geometry.X_WO_start.get(part.object)
    region = geometry.regions.get(part.region)
    return X is not None and region is not None and region.contains(X[:3])


def _unservable(cond: c.Condition, path: tuple[str | int, ...],
                served: Callable[[GoalPart], bool]) -> list[GoalPart]:
    """The parts that make ``cond`` impossible for the library: every unserved required
    part, and under an ``any``, the parts of its branches when no branch can be served
    (one that can is enough). Negated conditions place nothing and are not judged."""
    if isinstance(cond, c.All):
        return [part for i, sub in enumerate(cond.all)
                for part in _unservable(sub, (*path, "all", i), served)]
    if isinstance(cond, c.Any_):
        branches = [_unservable(sub, (*path, "any", i), served)
                    for i, sub in enumerate(cond.any)]
        return [part for branch in branches for part in branch] if all(branches) else []
    if isinstance(cond, c.ObjectInRegion):
        part = GoalPart(cond.object_in_region.object, cond.object_in_region.region, path)
        return [] if served(part) else [part]
    return []


def goal_service_issues(loaded: LoadedTask, geometry: TaskGeometry,
                        uses: dict[str, SkillUse]) -> list[Issue]:
    """A part of the goal that does not hold at the start and that no skill left in the
    library may act on, each at its line in the task, with why each skill does not (under
    an ``any``, only when none of its branches can be served)."""
    objects = geometry.task.scene.objects

    def served(part: GoalPart) -> bool:
        if part.object not in objects or part.region not in geometry.regions:
            return True  # the goal's own check names it
        return part_holds_at_start(geometry, part) or any(
            use.takes(part.object) for use in uses.values())

    issues = []
    for part in _unservable(loaded.task.goal, ("goal",), served):
        why = [str(use) for use in uses.values()]
        issues.append(Issue(
            "goal_part_unserved",
            f"the goal puts '{part.object}' in '{part.region}', but no skill of the library "
            f"can act on '{part.object}' ({'; '.join(why) or 'the library has no skill'}); "
            "add a skill that fits it, or name it in a skill's params"
            + (" (no branch of its 'any' can be served)" if "any" in part.key_path else ""),
            loaded.locate(part.key_path), part.key_path))
    if not issues and uses and all(use.left_out is not None for use in uses.values()):
        unused = "; ".join(str(use) for use in uses.values())
        issues.append(Issue("library_unused", "no skill of the library has anything to do "
                            f"in this task ({unused}); add a skill that fits its objects",
                            loaded.locate(("skills",)), ("skills",)))
    return issues
