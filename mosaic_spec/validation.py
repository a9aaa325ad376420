"""``mosaic validate``: every check of a task, from its YAML to its compiled Drake scene.

Schema errors come first; a task that fails them is not compiled. Then the
scene is compiled, so that what its directives add is known, and the goal, the
skills and the scene things their params name, the planner, the checkpoints and
the start (joint limits, penetration, objects at rest) are checked against it.
:func:`compiled_task_issues` is that second part; ``mosaic solve``, ``bench``
and ``skills bench`` run it too, so a task they accept is one ``validate``
accepts.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

from mosaic_spec.errors import Issue, Location, MosaicError, SpecError
from mosaic_spec.spec._paths import find_root, resolve_named
from mosaic_spec.spec.compile_conditions import compile_condition
from mosaic_spec.spec.loader import LoadedTask, SourceMap, load_library, load_task
from mosaic_spec.spec.models import SkillLibrary
from mosaic_spec.spec.skill_refs import skill_key_path, validated_params
from mosaic_spec.spec.task_geometry import TaskGeometry

if TYPE_CHECKING:
    from mosaic_spec.scene.compiler import CompiledScene

__all__ = ["ValidationReport", "collect_task_files", "compiled_task_issues", "validate_file",
           "validate_paths", "validate_task"]


@dataclass
class ValidationReport:
    """The outcome of validating one file.

    Attributes:
        path: The file.
        kind: "task" or "library".
        issues: Every problem found, located where possible.
        warnings: Values whose unit is likely wrong (they do not fail the file).
        timings: Seconds spent per stage ("load", "compile", "checks").
    """

    path: Path
    kind: str
    issues: list[Issue] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    warnings: list[Issue] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether nothing is wrong."""
        return not self.issues

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {"path": str(self.path), "kind": self.kind, "ok": self.ok,
                "issues": [i.to_json() for i in self.issues],
                "warnings": [i.to_json() for i in self.warnings],
                "timings_s": {k: round(v, 4) for k, v in self.timings.items()}}


_DIRECTIVES_SUFFIX = ".dmd.yaml"


def collect_task_files(paths: Iterable[Path]) -> list[Path]:
    """The files named, and every ``*.yaml``, ``*.yml`` and ``*.yaml.j2`` under folders named.

    Hidden files and folders (``.pre-commit-config.yaml``, ``.github/``) are skipped: they
    hold tool configuration, not tasks; so are Drake's ``*.dmd.yaml`` directives files,
    which the tasks that name them check.
    """
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = [p for p in sorted(path.rglob("*"))
                     if p.is_file() and p.name.endswith((".yaml", ".yml", ".yaml.j2"))
                     and not p.name.endswith(_DIRECTIVES_SUFFIX)
                     and not any(part.startswith(".") for part in p.relative_to(path).parts)]
            files.extend(found)
        else:
            files.append(path)
    return files


def _is_library(path: Path) -> bool:
    if path.name.endswith(".j2"):
        return False
    from mosaic_spec.spec._yaml_files import read_capped

    try:  # a pipe, a device or a file over the cap is refused by the load that follows
        head = read_capped(path, what="file").decode("utf-8", errors="replace")
    except SpecError:
        return False
    return any(line.startswith("library:") for line in head.splitlines())


def _located(loaded: LoadedTask, issues: Iterable[Issue]) -> list[Issue]:
    out = []
    for issue in issues:
        loc = issue.location or loaded.locate(issue.key_path) or Location(str(loaded.source))
        out.append(Issue(issue.code, issue.message, loc, issue.key_path))
    return out


def validate_skills(loaded: LoadedTask) -> list[Issue]:
    """Every skill resolves to a registered type that supports its roles and params."""
    return _skill_type_issues(loaded.task.library(), skill_key_path)


def _skill_type_issues(library: SkillLibrary,
                       base_of: Callable[[str], tuple[str | int, ...]]) -> list[Issue]:
    """Each skill's type is registered (the declaration, not the class: no Drake for
    ``--no-scene``) and supports its roles; key paths from ``base_of(skill)``, unlocated."""
    from mosaic_spec.registry import SKILLS

    issues = []
    for name, spec in library.skills.items():
        base = base_of(name)
        try:
            declared = SKILLS.declaration(spec.type)
        except MosaicError:
            issues.append(Issue("unknown_skill_type", SKILLS.unknown_message(spec.type),
                                key_path=(*base, "type")))
            continue
        for i, role in enumerate(spec.roles):
            if role not in declared.roles:
                issues.append(Issue("unsupported_role",
                                    f"skill '{name}' ({spec.type}) cannot be a {role}; it "
                                    f"supports: {', '.join(declared.roles)}",
                                    key_path=(*base, "roles", i)))
    return issues


def validate_skill_params(loaded: LoadedTask, geometry: TaskGeometry) -> list[Issue]:
    """Every skill's params: unknown keys and bad values (did-you-mean), and every object,
    fixture and region they name checked against the scene (``spec/skill_refs.py``)."""
    from mosaic_spec.spec.skill_refs import validate_library_params

    return validate_library_params(loaded, geometry)


def validate_goal_service(loaded: LoadedTask, geometry: TaskGeometry) -> list[Issue]:
    """Every part of the goal that must change has a skill left in the library that may
    act on its object (the skills with nothing to do in the task are left out, not
    errors: ``spec/skill_use.py``)."""
    from mosaic_spec.spec.skill_use import goal_service_issues, library_use

    return goal_service_issues(loaded, geometry, library_use(loaded, geometry))


def validate_planner(loaded: LoadedTask) -> list[Issue]:
    """The planner algorithm is registered and its options are valid."""
    from mosaic_spec.registry import PLANNERS

    planner = loaded.task.planner
    try:
        cls: Any = PLANNERS.get(planner.algorithm)
    except MosaicError:
        return [Issue("unknown_planner", PLANNERS.unknown_message(planner.algorithm),
                      key_path=("planner", "algorithm"))]
    try:
        cls.Options.model_validate(planner.options)
    except ValidationError as exc:
        return [Issue("invalid_options", f"planner.options: {e['msg']}",
                      key_path=("planner", "options", *e["loc"])) for e in exc.errors()]
    return []


def validate_task(loaded: LoadedTask, *, scene_checks: bool = True,
                  timings: dict[str, float] | None = None) -> list[Issue]:
    """Every check of a loaded task after its schema; issues are located.

    With ``scene_checks`` the scene is compiled first, so that the goal, the regions and the
    skills may name the bodies its directives add, and then :func:`compiled_task_issues`
    runs; without, the same checks run on the spec alone (no Drake, no torch).

    Raises:
        MosaicError: If the scene does not compile (a ``SceneError``, or a ``SpecError`` for a
            directives file that does not resolve).
    """
    timings = timings if timings is not None else {}
    if not scene_checks:
        return _spec_only_issues(loaded)
    from mosaic_spec.scene.compiler import compile_scene

    t0 = time.perf_counter()
    scene = compile_scene(loaded)
    timings["compile"] = time.perf_counter() - t0
    return compiled_task_issues(scene, timings=timings)


def compiled_task_issues(scene: CompiledScene, *,
                         timings: dict[str, float] | None = None) -> list[Issue]:
    """Everything ``mosaic validate`` checks of a task whose scene is compiled, located.

    The goal, the skills (registered types, roles, params and the scene things they name),
    the planner, plug-ins, every checkpoint (loaded as its skill loads it), and the start:
    the home configuration within limits, nothing penetrating, every object at rest. This is
    what ``mosaic solve``, ``bench`` and ``skills bench`` run before the first skill call.

    Args:
        scene: The compiled scene; its task has the directives' bodies lifted into it.
        timings: Filled with the seconds the start checks took (``checks``).
    """
    from mosaic_spec.scene.checks import (
        check_goal_reach,
        check_home_configuration,
        check_objects_at_rest,
        check_start_penetration,
    )
    from mosaic_spec.sim.rollout import Simulation

    loaded = scene.loaded
    spec_issues = _spec_issues(loaded, scene.geometry, load_checkpoints=True)
    t0 = time.perf_counter()
    start = scene.start_state()
    issues = check_home_configuration(scene) + check_goal_reach(scene, start)
    penetration = check_start_penetration(scene, start)
    issues += penetration
    if not penetration:
        sim = Simulation(scene)
        issues += check_objects_at_rest(scene, start, lambda s, d: sim.hold(s, d).end)
    if timings is not None:
        timings["checks"] = time.perf_counter() - t0
    return spec_issues + _located(loaded, issues)


# Names of scene things, and what skills resolve from them (the fixture under an object):
# without compiling, a task's directives may add any of them.
_SCENE_NAME_CODES = frozenset({"unknown_object", "unknown_fixture", "unknown_region",
                               "unresolved_param"})


def _spec_only_issues(loaded: LoadedTask) -> list[Issue]:
    """What ``--no-scene`` checks. The bodies a task's directives add are known only once
    Drake has read them, so with directives a name the spec lacks (a region on the
    directives' table, a goal about their crate) is left to the full check."""
    task = loaded.task
    from_directives = bool(task.scene.directives)
    if from_directives:
        regions = {name: region for name, region in task.scene.regions.items()
                   if getattr(region, "on", None) in (None, *task.scene.fixtures)}
        task = task.model_copy(update={"scene": task.scene.model_copy(
            update={"regions": regions})})
    try:
        geometry = TaskGeometry.from_task(task, loaded.robot)
    except SpecError as exc:
        return _located(loaded, exc.issues)
    unknowable = _SCENE_NAME_CODES if from_directives else frozenset()
    issues = _spec_issues(loaded, geometry, load_checkpoints=False, unknowable=unknowable)
    return [i for i in issues if i.code not in unknowable]


def _spec_issues(loaded: LoadedTask, geometry: TaskGeometry, *, load_checkpoints: bool,
                 unknowable: frozenset[str] = frozenset()) -> list[Issue]:
    """The goal, the skills, the planner, plug-ins and checkpoints, against a geometry.

    A goal that does not compile is the only issue reported (what the skills resolve from
    it would fail in its wake), unless its issues are all of the ``unknowable`` codes.
    """
    try:
        compile_condition(loaded.task.goal, geometry)
    except SpecError as exc:
        if any(i.code not in unknowable for i in exc.issues):
            return _located(loaded, exc.issues)
    issues = validate_skills(loaded) + validate_skill_params(loaded, geometry)
    # Which skill serves which goal object is read from valid params: with a skill's params
    # refused, "no skill can act on" an object would blame the goal for the library's typo.
    if not issues:
        issues += validate_goal_service(loaded, geometry)
    issues += validate_planner(loaded)
    issues += validate_plugins_and_checkpoints(loaded, load=load_checkpoints)
    if load_checkpoints:  # the full check imports what a solve imports
        issues += validate_skill_classes(loaded)
    return _located(loaded, issues)


def validate_skill_classes(loaded: LoadedTask) -> list[Issue]:
    """Each skill type's implementation imports and agrees with its declaration, as when a
    solve builds it: a plug-in whose class is misnamed or plays another role would pass
    ``validate`` and stop the solve at once."""
    from mosaic_spec.registry import SKILLS
    from mosaic_spec.sdk._base import check_skill_class

    issues = []
    for name, spec in loaded.task.library().skills.items():
        if not spec.enabled:
            continue  # never built
        try:
            declared = SKILLS.declaration(spec.type)
        except MosaicError:
            continue  # reported as unknown_skill_type
        try:
            check_skill_class(spec.type, SKILLS.get(spec.type), declared)
        except MosaicError as exc:
            issues.append(Issue(exc.code, exc.message, key_path=(*skill_key_path(name),
                                                                 "type")))
    return issues


def validate_file(path: Path, *, variables: Mapping[str, str] | None = None,
                  allow_outside: bool = False, scene_checks: bool = True) -> ValidationReport:
    """Validate one task, skill-library or Drake directives file; never raises for a bad spec.

    A directives file (``*.dmd.yaml``) named on its own is checked for its shape only: the
    files it names and the frames it welds are checked by the task that names it."""
    if path.name.endswith(_DIRECTIVES_SUFFIX):
        from mosaic_spec.scene._directive_files import directives_file_issues

        return ValidationReport(path, "directives", directives_file_issues(path))
    kind = "library" if _is_library(path) else "task"
    report = ValidationReport(path, kind)
    t0 = time.perf_counter()
    try:
        if kind == "library":
            library, source_map = load_library(path, allow_outside=allow_outside)
            report.timings["load"] = time.perf_counter() - t0
            report.issues = library_file_issues(library, source_map, path,
                                                allow_outside=allow_outside)
            return report
        loaded = load_task(path, variables=variables, allow_outside=allow_outside)
    except SpecError as exc:
        report.issues = list(exc.issues) or [_issue_of(exc, path)]
        return report
    report.timings["load"] = time.perf_counter() - t0
    from mosaic_spec.spec.plausibility import plausibility_warnings

    report.warnings = plausibility_warnings(loaded)
    try:
        report.issues = validate_task(loaded, scene_checks=scene_checks, timings=report.timings)
    except MosaicError as exc:
        issues = _located(loaded, list(exc.issues) or [_issue_of(exc, path)])
        # What needs no scene (the library's keys and values, the planner) is still said in
        # the same run, so that fixing the scene does not reveal a second round of typos.
        report.issues = issues + [i for i in _spec_only_issues(loaded) if i not in issues]
    return report


def library_file_issues(library: SkillLibrary, source_map: SourceMap, path: Path, *,
                        allow_outside: bool = False) -> list[Issue]:
    """What can be checked of a skill library without a task: every skill's type is
    registered and supports its roles, its params validate (keys, types, values), and the
    checkpoints they name exist. Which object, fixture or region a param names is checked by
    each task that uses the library, against its scene: a shared library is checked in CI
    by ``mosaic validate`` over its folder as much as it can be on its own."""
    from mosaic_spec.registry import SKILLS

    issues = [Issue(i.code, i.message, source_map.locate(i.key_path), i.key_path)
              for i in _skill_type_issues(library, lambda name: ("skills", name))]
    for name, spec in library.skills.items():
        try:
            declared = SKILLS.declaration(spec.type)
        except MosaicError:
            continue  # said above
        inner: tuple[str | int, ...] = ("skills", name, "params")
        params, found = validated_params(
            declared.params, spec.params, inner, f"skills.{name}.params",
            locate_value=lambda p, inner=inner: source_map.locate((*inner, *p)),
            locate_key=lambda p, inner=inner: source_map.locate_key((*inner, *p)))
        issues += found
        if params is None or declared.checkpoints is None or not spec.enabled:
            continue  # a disabled skill loads no checkpoint
        for key, file in declared.checkpoints(params).items():
            # Relative to the file that wrote it (a library may extend another, of another
            # distribution), and inside that file's root; else this one's.
            written = source_map.locate((*inner, key))
            folder = Path(written.file).parent if written is not None and written.file else \
                path.parent
            try:
                resolve_named(file, base_dir=folder, root=find_root(folder),
                              allow_outside=allow_outside, what="checkpoint",
                              location=written, key_path=(*inner, key))
            except SpecError as error:
                hint = f"; {declared.checkpoint_help}" if declared.checkpoint_help else ""
                issues += [dataclasses.replace(i, message=i.message + hint)
                           for i in error.issues]
    return issues


def _issue_of(error: MosaicError, path: Path) -> Issue:
    """A raised error that holds no issues, as the one issue of the file it is about."""
    return Issue(error.code, error.message, error.location or Location(str(path)))


def validate_paths(paths: Iterable[Path], **options: Any) -> list[ValidationReport]:
    """Validate every task and library file named or found under the folders named."""
    return [validate_file(p, **options) for p in collect_task_files(paths)]


def validate_plugins_and_checkpoints(loaded: LoadedTask, *, load: bool) -> list[Issue]:
    """Broken or clashing plug-ins (located at their entry point), and every checkpoint.

    Args:
        loaded: The task.
        load: Also load each checkpoint as its skill would (torch, and the skill's package);
            without it only its existence and place are checked.
    """
    from mosaic_spec.registry import plugin_errors
    from mosaic_spec.skills.checkpoints import checkpoint_issues

    issues = [Issue(e.code, e.message, e.location or Location(str(loaded.source)))
              for e in plugin_errors()]
    return issues + checkpoint_issues(loaded, load=load)
