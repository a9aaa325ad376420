"""Skill parameters that name things of the scene: marked, checked, and resolved.

A skill's ``Params`` field that names an object, a fixture or a region carries a
:class:`SceneRef` in its annotation::

    object: Annotated[str | None, SceneRef("object", resolve="goal_object")] = None

``mosaic validate`` then checks every such name against the task's scene
(:func:`skill_param_issues`: ``file:line:col``, a did-you-mean and the valid
names, in the validator's words), and a skill built on a scene fills the names
left out from the goal or the scene (:func:`resolve_params`), saying what it
chose. When the goal puts several objects in regions, an ``object`` left out is
each of them that the skill fits (its ``object_fits`` test): one, and it is
resolved to that one; several, and each call chooses (:func:`object_choices`; the
runtime builds one skill instance per object). Nothing here imports Drake.
"""

from __future__ import annotations

import difflib
import logging
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from mosaic_spec.errors import Issue, MosaicError, SpecError
from mosaic_spec.spec._names import listing
from mosaic_spec.spec._ranges import range_issues
from mosaic_spec.spec._validation import issues_from_validation
from mosaic_spec.spec._yaml import dotted
from mosaic_spec.spec.goal_objects import (
    fit_table,
    goal_objects,
    goal_regions,
    object_fit,
    placed_objects,
    support_of,
)
from mosaic_spec.spec.loader import LoadedTask
from mosaic_spec.spec.scene_markers import Kind, Rule, SceneRef, library_params, scene_refs
from mosaic_spec.spec.skill_use import skill_use, unfit_reason
from mosaic_spec.spec.task_geometry import TaskGeometry

__all__ = [
    "Resolution",
    "SceneRef",
    "fit_table",
    "goal_objects",
    "goal_regions",
    "library_fits",
    "library_params",
    "library_resolutions",
    "object_choices",
    "object_fit",
    "placed_objects",
    "resolve_params",
    "scene_refs",
    "skill_key_path",
    "skill_param_issues",
    "support_of",
    "validate_library_params",
]

_log = logging.getLogger(__name__)


def skill_key_path(skill: str, *keys: str) -> tuple[str, ...]:
    """Where a skill's keys are in a task's library: ``skill_key_path("push", "params",
    "checkpoint")`` is ``skills.push.params.checkpoint`` (the one place that spells it)."""
    return ("skills", "skills", skill, *keys)

_RULE_WORDS = {
    "goal_object": "the object the goal puts in a region (when it puts several there, each "
                   "that the skill fits, chosen per call)",
    "support": "the fixture under that object at the start",
    "goal_region": "the region the goal puts that object in",
    "goal_objects": "the objects the goal names",
    "unfit_goal_objects": "the objects the goal names that the skill cannot move",
}

_PER_CALL_WORDS = "chosen per call: the objects the goal puts in regions that the skill fits"


@dataclass(frozen=True)
class Resolution:
    """A parameter value a skill chose because the library left it out.

    Attributes:
        field: The parameter.
        value: What was chosen.
        why: Where it came from, in words.
    """

    field: str
    value: Any
    why: str

    def __str__(self) -> str:
        return f"params.{self.field} = {self.value!r} ({self.why})"


@dataclass(frozen=True)
class _PerCall:
    """The answer of ``goal_object`` when several placed objects fit: each call chooses."""

    objects: tuple[str, ...]


def _goal_object(params: BaseModel, geometry: TaskGeometry) -> tuple[Any, str] | _PerCall | str:
    """``goal_object``: of the objects the goal places, those the skill fits (one: that one;
    more: each call chooses); or why there is none (the skill is then left out of the
    task, :mod:`mosaic_spec.spec.skill_use`)."""
    placed = placed_objects(geometry.task)
    if not placed:
        return "the goal puts no object in a region"
    why = {name: unfit_reason(params, geometry, name) for name in placed}
    fitting = [name for name in placed if why[name] is None]
    if len(fitting) == 1:
        if len(placed) == 1:
            return placed[0], "the object the goal puts in a region"
        return fitting[0], ("the only object the goal puts in a region that the skill fits "
                            f"(of {', '.join(placed)})")
    if fitting:
        return _PerCall(tuple(fitting))
    if len(placed) == 1:
        return f"the goal puts only '{placed[0]}' in a region, and {why[placed[0]]}"
    return (f"the goal puts several objects in regions ({', '.join(placed)}) and the skill "
            f"fits none: {'; '.join(str(w) for w in why.values())}")


def _resolve_one(rule: Rule, ref: SceneRef, values: Mapping[str, Any], params: BaseModel,
                 geometry: TaskGeometry) -> tuple[Any, str] | _PerCall | str:
    """The value a rule gives, with the words for it, or why there is none."""
    task = geometry.task
    if rule == "goal_objects":
        return tuple(goal_objects(task)), _RULE_WORDS[rule]
    if rule == "unfit_goal_objects":
        unfit = [n for n in goal_objects(task) if object_fit(params, geometry, n) is not None]
        return tuple(unfit), _RULE_WORDS[rule]
    if rule == "goal_object":
        return _goal_object(params, geometry)
    obj = values.get(ref.of)
    if not isinstance(obj, str) or obj not in task.scene.objects:
        return f"params.{ref.of} names no object of the scene"
    if rule == "support":
        support = support_of(geometry, obj)
        if support is None:
            return f"no fixture is under '{obj}' at the start"
        return support, f"the fixture under '{obj}' at the start"
    regions = goal_regions(task, obj)
    if not regions:
        return f"the goal puts '{obj}' in no region"
    return regions[0], f"the region the goal puts '{obj}' in"


def _resolved_values(params: BaseModel, geometry: TaskGeometry
                     ) -> tuple[dict[str, Any], list[Resolution], list[tuple[str, str]],
                                dict[str, tuple[str, ...]]]:
    """The params' values with every name left out filled, what was chosen, the problems,
    and the fields whose object each call chooses (with the candidates)."""
    values = params.model_dump()
    chosen: list[Resolution] = []
    problems: list[tuple[str, str]] = []
    per_call: dict[str, tuple[str, ...]] = {}
    # "goal_object" first: "support" and "goal_region" are about the object it fills in.
    refs = sorted(scene_refs(type(params)).items(), key=lambda kv: kv[1].resolve != "goal_object")
    for name, ref in refs:
        if values.get(name) is not None or ref.resolve is None:
            continue
        if ref.of in per_call:
            continue  # about an object each call chooses: resolved for each object
        answer = _resolve_one(ref.resolve, ref, values, params, geometry)
        if isinstance(answer, str):
            problems.append((name, answer))
            continue
        if isinstance(answer, _PerCall):
            per_call[name] = answer.objects
            chosen.append(Resolution(name, answer.objects, _PER_CALL_WORDS))
            continue
        values[name] = answer[0]
        chosen.append(Resolution(name, answer[0], answer[1]))
    return values, chosen, problems, per_call


def object_choices(params: BaseModel, geometry: TaskGeometry) -> dict[str, tuple[str, ...]]:
    """The params fields left out whose object each call chooses, with the candidates: the
    objects the goal puts in regions that the skill fits, when there are several of them
    (``{"object": ("plate", "can")}``); empty when every name resolves to one value."""
    return _resolved_values(params, geometry)[3]


ParamsT = TypeVar("ParamsT", bound=BaseModel)


def resolve_params(params: ParamsT, geometry: TaskGeometry, skill: str
                   ) -> tuple[ParamsT, list[Resolution]]:
    """The params with every name left out filled from the goal or the scene (each choice
    is logged at INFO, and ``mosaic show`` prints it).

    Args:
        params: A skill's validated params.
        geometry: The task's geometry.
        skill: The skill's name, for messages.

    Returns:
        The filled params and what was chosen.

    Raises:
        SpecError: A name cannot be resolved (``mosaic validate`` reports where).
    """
    values, chosen, problems, per_call = _resolved_values(params, geometry)
    for resolution in chosen:
        _log.info("skill '%s': %s", skill, resolution)
    problems += [(name, f"each call chooses it among {', '.join(objects)}, so one skill is "
                        "built for each of them (mosaic_spec.runtime.build_skills)")
                 for name, objects in per_call.items()]
    if problems:
        name, why = problems[0]
        raise SpecError.single("unresolved_param",
                               f"skills.{skill}.params.{name} is not given and cannot be "
                               f"resolved: {why}; name it in the library")
    # A value still left out keeps its default unvalidated: a field the robot model fills in
    # (``RobotDefault``) is typed as the number it becomes, with None until the skill is built.
    fields = type(params).model_fields
    given = {k: v for k, v in values.items() if v is not None or fields[k].default is not None}
    return type(params).model_validate(given), chosen


# -- what mosaic validate says ----------------------------------------------------------------


def _names_of(kind: Kind, task: Any, geometry: TaskGeometry) -> list[str]:
    if kind == "object":
        return list(task.scene.objects)
    if kind == "fixture":
        return list(task.scene.fixtures)
    return list(geometry.regions)


def _a(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"


def _name_issue(kind: Kind, ref: SceneRef, value: str, where: str, task: Any,
                geometry: TaskGeometry) -> tuple[str, str] | None:
    valid = _names_of(kind, task, geometry)
    if value not in valid:
        for other in ("object", "fixture", "region"):
            if other != kind and value in _names_of(other, task, geometry):
                return (f"unknown_{kind}", f"{where}: '{value}' is {_a(other)}, not "
                                           f"{_a(kind)}; {kind}s are: {listing(valid)}")
        close = difflib.get_close_matches(value, valid, n=1)
        hint = (f"; did you mean '{close[0]}'? {kind.capitalize()}s are: " if close
                else f"; {kind}s are: ")
        return (f"unknown_{kind}", f"{where}: no {kind} named '{value}'{hint}{listing(valid)}")
    if kind == "object":
        spec = task.scene.objects[value]
        if ref.shape is not None and spec.shape_kind != ref.shape:
            return ("wrong_shape", f"{where}: '{value}' is a {spec.shape_kind}; this skill "
                                   f"needs a {ref.shape}")
        if ref.movable and not spec.movable:
            return ("not_movable", f"{where}: '{value}' is movable: false, so no skill may "
                                   "move it on purpose")
    return None


def validated_params(model: type[BaseModel], raw: Mapping[str, Any],
                     base: tuple[str | int, ...], where: str, *, locate_value: Any,
                     locate_key: Any) -> tuple[BaseModel | None, list[Issue]]:
    """One skill's ``params:`` block validated against its model: the params, or every
    problem as the loader reports it (did-you-mean, valid keys), named from ``where``
    (``skills.pick.params``), with key paths from ``base`` (where the block is), located by
    the two locators (paths inside the block)."""
    try:
        params = model.model_validate(dict(raw))
    except ValidationError as exc:
        found = issues_from_validation(exc, model, dict(raw), locate_value=locate_value,
                                       locate_key=locate_key, root_name=where)
    else:
        ranges = range_issues(params, base, where, locate_value)
        return (None, ranges) if ranges else (params, [])
    out = []
    for issue in found:
        message = issue.message
        if issue.key_path and message.startswith(dotted(issue.key_path)):
            message = f"{where}.{message}"  # pydantic's paths start inside params
        out.append(Issue(issue.code, message, issue.location, (*base, *issue.key_path)))
    return None, out


def skill_param_issues(loaded: LoadedTask, geometry: TaskGeometry, skill: str,
                       model: type[BaseModel], raw: Mapping[str, Any], *,
                       enabled: bool = True) -> list[Issue]:
    """Every problem of one skill's ``params:`` block, located in the library.

    Unknown keys and wrong values are reported as the loader reports them (did-you-mean,
    valid keys); names of scene things are checked against the scene, and names left out
    must be resolvable, unless the skill has nothing to do in this task (it fits none of
    its objects, or it is disabled): then it is left out of the task, not an error, since a
    shared library serves tasks it was not written for (:mod:`mosaic_spec.spec.skill_use`).
    """

    base: tuple[str | int, ...] = skill_key_path(skill, "params")
    where = f"skills.{skill}.params"

    def locate_key(path: Any) -> Any:
        full = (*base, *path)
        if loaded.library_map is not None:
            return loaded.library_map.locate_key(full[1:])
        return loaded.source_map.locate_key(full)

    params, invalid = validated_params(model, raw, base, where,
                                       locate_value=lambda p: loaded.locate((*base, *p)),
                                       locate_key=locate_key)
    if params is None:
        return invalid
    task = loaded.task
    issues: list[Issue] = []
    for name, ref in scene_refs(model).items():
        value = getattr(params, name)
        names = [value] if isinstance(value, str) else list(value or ())
        for k, item in enumerate(names):
            key = (*base, name) if isinstance(value, str) else (*base, name, k)
            text = f"{where}.{name}" + ("" if isinstance(value, str) else f"[{k}]")
            problem = _name_issue(ref.kind, ref, item, text, task, geometry)
            if problem is not None:
                issues.append(Issue(problem[0], problem[1], loaded.locate(key), key))
    if not issues and skill_use(skill, params, geometry, enabled).left_out is None:
        _, chosen, problems, _ = _resolved_values(params, geometry)
        for name, why in problems:
            issues.append(Issue("unresolved_param",
                                f"{where}.{name} is not given and cannot be resolved: {why}; "
                                "name it", loaded.locate(base), (*base, name)))
        issues += _resolved_issues(loaded, scene_refs(model), chosen, where, base, geometry)
    return issues


def _resolved_issues(loaded: LoadedTask, refs: Mapping[str, SceneRef],
                     chosen: list[Resolution], where: str, base: tuple[str | int, ...],
                     geometry: TaskGeometry) -> list[Issue]:
    """A name the library left out must fit the skill as much as one it wrote: a push
    resolved to a box would otherwise pass ``validate`` and stop the solve at its first
    call."""
    issues = []
    for resolution in chosen:
        value = resolution.value
        for item in [value] if isinstance(value, str) else list(value):
            text = f"{where}.{resolution.field} (left out, so {resolution.why})"
            problem = _name_issue(refs[resolution.field].kind, refs[resolution.field], item,
                                  text, loaded.task, geometry)
            if problem is not None:
                issues.append(Issue(problem[0], f"{problem[1]}; name one in the library",
                                    loaded.locate(base), (*base, resolution.field)))
    return issues


def validate_library_params(loaded: LoadedTask, geometry: TaskGeometry) -> list[Issue]:
    """:func:`skill_param_issues` for every skill of a task's library whose type is known."""
    from mosaic_spec.registry import SKILLS

    issues: list[Issue] = []
    for name, spec in loaded.task.library().skills.items():
        try:  # the declaration, not the class: no Drake for --no-scene
            model: Any = SKILLS.declaration(spec.type).params
        except MosaicError:
            continue  # reported as unknown_skill_type
        issues += skill_param_issues(loaded, geometry, name, model, spec.params,
                                     enabled=spec.enabled)
    return issues


def library_resolutions(loaded: LoadedTask, geometry: TaskGeometry
                        ) -> dict[str, list[Resolution]]:
    """For every skill of a task's library, the names it leaves out and what they resolve
    to (``mosaic show`` reports them); skills whose params do not validate are skipped."""
    return {name: _resolved_values(params, geometry)[1]
            for name, _, params in library_params(loaded)}


def library_fits(loaded: LoadedTask, geometry: TaskGeometry
                 ) -> dict[str, dict[str, str | None]]:
    """For every skill of a task's library whose params validate, which objects of the
    scene it fits (None) and why it fits the others not (``mosaic show``)."""
    return {name: fit_table(params, geometry) for name, _, params in library_params(loaded)}


# -- documentation ----------------------------------------------------------------------------
