"""Which robot a task uses: a registered name, a description file, or an inline description.

::

    scene.robot.model: panda                      a registered robot (robot_files())
    scene.robot.description: robots/arm.yaml      a description file (or package://...)
    scene.robot.description: {file: ..., ...}     inline

Registered robots (:data:`ROBOTS`, a :class:`~mosaic_spec.registry.Registry`) are
description files: the shipped ones under ``mosaic_spec/scene/models/*.robot.yaml``,
and those that installed packages add through the ``mosaic_spec.robots``
entry-point group. An entry point loads to the path of a description file (a
``str`` or ``Path``), or to a callable returning one::

    [project.entry-points."mosaic_spec.robots"]
    my_arm = "my_pkg.robots:MY_ARM_YAML"

The loader calls :func:`resolve_robot` after validating a task: the task it
returns carries the description (``scene.robot.description``) and the home
configuration, and :class:`LoadedRobot` keeps where each name was written, so
that the scene compiler can point at a joint name the model lacks. This module
imports no pydrake.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from mosaic_spec.errors import Issue, Location, PluginError, SpecError
from mosaic_spec.registry import Registry
from mosaic_spec.spec._names import listing
from mosaic_spec.spec._packages import PackageMap, is_package_uri, package_folders
from mosaic_spec.spec._paths import PKG_SCHEME, distribution_root, is_pkg_reference, resolve_named
from mosaic_spec.spec._validation import issues_from_validation
from mosaic_spec.spec._yaml import KeyPath
from mosaic_spec.spec._yaml_files import read_yaml_file
from mosaic_spec.spec.models import SkillLibrary, Task
from mosaic_spec.spec.robot_description import RobotDescription

__all__ = [
    "DEFAULT_ROBOT",
    "ROBOTS",
    "ROBOT_ENTRY_POINTS",
    "SHIPPED_ROBOTS_DIR",
    "LoadedRobot",
    "describe_registered_robots",
    "load_robot_file",
    "resolve_in_task",
    "resolve_robot",
    "resolve_task_robot",
    "robot_file",
    "robot_files",
]

DEFAULT_ROBOT = "ur10e_gripper"
"""The robot of a task that names none."""

SHIPPED_ROBOTS_DIR = Path(__file__).resolve().parents[1] / "scene" / "models"
"""The folder of the shipped robot descriptions (``NAME.robot.yaml``) and their models."""

ROBOT_ENTRY_POINTS = "mosaic_spec.robots"
"""The entry-point group through which installed packages register robot descriptions."""

_SUFFIX = ".robot.yaml"
Locator = Callable[[KeyPath], Location | None]


def _declare_robot(name: str, obj: object) -> tuple[Path, Path, None]:
    """A robot entry point gives the path of a description file, or a callable returning one."""
    value = obj() if callable(obj) else obj
    if not isinstance(value, str | Path) or not Path(value).is_file():
        raise PluginError(f"robot '{name}' must be registered as the path of a robot "
                          f"description YAML file (a str or Path, or a callable returning "
                          f"one); got {value!r}", code="bad_plugin")
    path = Path(value).resolve()
    return path, path, None


ROBOTS: Registry[Path, Path] = Registry("robot", ROBOT_ENTRY_POINTS, (), declare=_declare_robot)
"""The registered robots: name -> description file. The shipped ones are registered here;
installed packages add theirs through the ``mosaic_spec.robots`` entry-point group."""

for _shipped in sorted(SHIPPED_ROBOTS_DIR.glob(f"*{_SUFFIX}")):
    ROBOTS.add(_shipped.name.removesuffix(_SUFFIX), _shipped, "mosaic-spec (built-in)")


def robot_files() -> dict[str, tuple[Path, str]]:
    """Every registered robot: its description file and who registered it.

    A plug-in that fails to load is left out here and reported by ``ROBOTS.errors`` (which
    ``mosaic validate`` shows with every other plug-in error).

    Returns:
        ``name -> (file, origin)``.
    """
    return {name: (ROBOTS.get(name), ROBOTS.origin(name)) for name in ROBOTS.names()}


def robot_file(name: str, location: Location | None = None,
               key_path: KeyPath = ("scene", "robot", "model")) -> Path:
    """The description file of a registered robot.

    Raises:
        SpecError: ``unknown_robot_model``, with a did-you-mean and the registered names.
    """
    files = robot_files()
    if name in files:
        return files[name][0]
    close = difflib.get_close_matches(name, list(files), n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise SpecError.single(
        "unknown_robot_model",
        f"unknown robot model '{name}'; {hint}registered robots: {listing(files)} (`mosaic "
        "show --models`); or describe it with scene.robot.description",
        location, key_path)


@dataclass(frozen=True)
class LoadedRobot:
    """A robot description with where it came from.

    Attributes:
        description: The validated description.
        source: The file it was written in (the task file when inline).
        locate_in_source: Where a key path *of the description* is written.
        packages: The packages its ``package://`` names resolve with (its own, then the task's).
        model_file: The model file, resolved (``scene.robot.file`` when given).
        model_location: Where the model file is named.
        root: The folder relative names in the model may not leave (the description's
            package or distribution, the library root, or the shipped models folder).
        allow_outside: Whether they may leave it all the same (``--allow-outside``).
    """

    description: RobotDescription
    source: Path
    locate_in_source: Locator
    packages: PackageMap
    model_file: Path
    model_location: Location | None
    root: Path
    allow_outside: bool = False

    def locate(self, key_path: KeyPath) -> Location | None:
        """Where a key of the description is written (``("arm_joints", 2)``)."""
        return self.locate_in_source(key_path)


def _resolve_name(name: str, *, base_dir: Path, root: Path, allow_outside: bool, what: str,
                  location: Location | None, key_path: KeyPath, packages: PackageMap) -> Path:
    if is_package_uri(name):
        return packages.resolve(name, what=what, location=location, key_path=key_path)
    return resolve_named(name, base_dir=base_dir, root=root, allow_outside=allow_outside,
                         what=what, location=location, key_path=key_path)


def _read_description(path: Path, location: Location | None
                      ) -> tuple[object, Locator, Locator]:
    try:
        read = read_yaml_file(path, what="robot description")
    except SpecError as error:
        if error.code != "file_not_found":
            raise
        raise SpecError.single("file_not_found", f"{error.message}", location) from error
    data, values, keys = read.data, read.values, read.keys

    def locate(key_path: KeyPath) -> Location | None:
        for end in range(len(key_path), -1, -1):
            if tuple(key_path[:end]) in values:
                return values[tuple(key_path[:end])]
        return Location(str(path))

    def locate_key(key_path: KeyPath) -> Location | None:
        return keys.get(tuple(key_path)) or locate(key_path)

    return data, locate, locate_key


def resolve_robot(task: Task, *, source: Path, root: Path, allow_outside: bool,
                  locate: Locator, locate_key: Locator, task_packages: PackageMap
                  ) -> tuple[Task, LoadedRobot | None, list[Issue]]:
    """Loads the task's robot description and fills in what the task leaves to it.

    Args:
        task: The validated task.
        source: The task file.
        root: The library root.
        allow_outside: Whether files may lie outside the root.
        locate: Where a key path of the task is written.
        locate_key: Where the key of a key path of the task is written.
        task_packages: The task's (and its library's) packages.

    Returns:
        The task with ``scene.robot.description`` a :class:`RobotDescription` and ``home_deg``
        and ``gripper_open_m`` filled in; the loaded robot (None if it failed); the issues.
    """
    spec = task.scene.robot
    prefix: KeyPath = ("scene", "robot")
    where_model = locate((*prefix, "model"))
    try:
        if isinstance(spec.description, RobotDescription):
            loaded = _from_inline(spec.description, source, root, locate, task_packages,
                                  allow_outside)
        else:
            if spec.description is not None:
                key: KeyPath = (*prefix, "description")
                path = _resolve_name(spec.description, base_dir=_dir_of(locate(key), source),
                                     root=root, allow_outside=allow_outside,
                                     what="robot description", location=locate(key),
                                     key_path=key, packages=task_packages)
                # A description reached through pkg: names its files inside its distribution.
                file_root = (distribution_root(spec.description[len(PKG_SCHEME):]
                                               .partition("/")[0])
                             if is_pkg_reference(spec.description) else root)
            else:
                path = robot_file(spec.model or DEFAULT_ROBOT, where_model)
                file_root = path.parent
            loaded = _from_file(path, file_root, allow_outside, task_packages,
                                locate((*prefix, "description")) or where_model)
    except SpecError as error:
        return task, None, list(error.issues)
    if spec.file is not None:
        key = (*prefix, "file")
        try:
            model = _resolve_name(spec.file, base_dir=_dir_of(locate(key), source), root=root,
                                  allow_outside=allow_outside, what="robot file",
                                  location=locate(key), key_path=key, packages=task_packages)
        except SpecError as error:
            return task, None, list(error.issues)
        loaded = LoadedRobot(loaded.description, loaded.source, loaded.locate_in_source,
                             loaded.packages, model, locate(key), root, allow_outside)
    description = loaded.description
    update: dict[str, object] = {"description": description}
    if not spec.home_deg:
        update["home_deg"] = tuple(description.home_deg)
    robot = spec.model_copy(update=update)
    scene = task.scene.model_copy(update={"robot": robot})
    return task.model_copy(update={"scene": scene}), loaded, []


def _dir_of(location: Location | None, default: Path) -> Path:
    return Path(location.file).parent if location is not None and location.file else default.parent


def _from_inline(description: RobotDescription, source: Path, root: Path, locate: Locator,
                 task_packages: PackageMap, allow_outside: bool) -> LoadedRobot:
    prefix: KeyPath = ("scene", "robot", "description")

    def locate_in(key_path: KeyPath) -> Location | None:
        return locate((*prefix, *key_path))

    own, issues = package_folders(description.packages, base_dir=_dir_of(locate(prefix), source),
                                  root=root, allow_outside=allow_outside, locate=locate_in,
                                  declared_in=str(source))
    if issues:
        raise SpecError(issues=issues)
    packages = own.merged(task_packages)
    where = locate_in(("file",))
    model = _resolve_name(description.file, base_dir=_dir_of(where, source), root=root,
                          allow_outside=allow_outside, what="robot model file", location=where,
                          key_path=(*prefix, "file"), packages=packages)
    return LoadedRobot(description, source, locate_in, packages, model, where, root,
                       allow_outside)


def _from_file(path: Path, root: Path, allow_outside: bool, task_packages: PackageMap,
               location: Location | None) -> LoadedRobot:
    data, locate_in, locate_key = _read_description(path, location)
    if not isinstance(data, dict):
        raise SpecError.single("not_a_mapping", f"the robot description {path} must be a "
                               "mapping with file, base_link, arm_joints, gripper, tcp and "
                               "home_deg", locate_in(()))
    try:
        description = RobotDescription.model_validate(data)
    except ValidationError as error:
        raise SpecError(issues=issues_from_validation(
            error, RobotDescription, data, locate_value=locate_in, locate_key=locate_key,
            root_name="the robot description")) from error
    # A description's own files may lie beside it even when it is outside the task's root
    # (a registered robot inside an installed package): confine them to its folder instead.
    own_root = root if path.is_relative_to(root) else path.parent
    own, issues = package_folders(description.packages, base_dir=path.parent, root=own_root,
                                  allow_outside=allow_outside, locate=locate_in,
                                  declared_in=str(path))
    if issues:
        raise SpecError(issues=issues)
    packages = own.merged(task_packages)
    where = locate_in(("file",))
    model = _resolve_name(description.file, base_dir=path.parent, root=own_root,
                          allow_outside=allow_outside, what="robot model file", location=where,
                          key_path=("file",), packages=packages)
    return LoadedRobot(description, path, locate_in, packages, model, where, own_root,
                       allow_outside)


def resolve_task_robot(task: Task, *, source: Path, root: Path, allow_outside: bool,
                       locate: Locator, locate_key: Locator, library_source: Path | None,
                       locate_in_library: Locator | None
                       ) -> tuple[Task, PackageMap, LoadedRobot | None, list[Issue]]:
    """The task's packages (its own, then its library's), its robot, and the package
    names of its meshes checked; what the loader calls after validating a task.

    Returns:
        The task with its robot filled in (:func:`resolve_robot`), the package map, the
        loaded robot (None if it failed) and every issue found.
    """
    packages, issues = package_folders(task.packages, base_dir=source.parent, root=root,
                                       allow_outside=allow_outside, locate=locate,
                                       declared_in=str(source))
    library = task.skills if isinstance(task.skills, SkillLibrary) else None
    if (library is not None and library.packages and library_source is not None
            and locate_in_library is not None):
        lib_packages, more = package_folders(
            library.packages, base_dir=library_source.parent, root=root,
            allow_outside=allow_outside, locate=locate_in_library,
            declared_in=str(library_source))
        packages, issues = packages.merged(lib_packages), issues + more
    task, robot, more = resolve_robot(task, source=source, root=root,
                                      allow_outside=allow_outside, locate=locate,
                                      locate_key=locate_key, task_packages=packages)
    issues += more
    for group in ("fixtures", "objects"):
        bodies = getattr(task.scene, group)
        for name, body in bodies.items():
            if body.mesh is not None and is_package_uri(body.mesh.file):
                key: KeyPath = ("scene", group, name, "mesh", "file")
                try:
                    packages.resolve(body.mesh.file, what="mesh file", location=locate(key),
                                     key_path=key)
                except SpecError as error:
                    issues += error.issues
    return task, packages, robot, issues


def resolve_in_task(name: str, *, packages: PackageMap, resolve_relative: Callable[[], Path],
                    what: str, location: Location | None, key_path: KeyPath) -> Path:
    """A file name of a loaded task: ``package://`` through its packages, else relative."""
    if is_package_uri(name):
        return packages.resolve(name, what=what, location=location, key_path=key_path)
    return resolve_relative()


def load_robot_file(path: Path, *, allow_outside: bool = False) -> LoadedRobot:
    """A robot description file on its own (its files confined to its own folder).

    Raises:
        SpecError: Every problem of the description, located in its file.
    """
    path = path.resolve()
    return _from_file(path, path.parent, allow_outside, PackageMap(), Location(str(path)))


def describe_registered_robots() -> str:
    """One line per registered robot: name, joints, description and where it comes from.

    Raises:
        SpecError: A registered description file is invalid (located in that file).
        PluginError: A robot entry point is broken.
    """
    lines = []
    for name, (path, origin) in sorted(robot_files().items()):
        robot = load_robot_file(path, allow_outside=True)
        d = robot.description
        lines.append(f"{name:16s} {len(d.arm_joints)} arm + {len(d.gripper.joints)} jaw joints"
                     f"  {d.description or d.name}")
        lines.append(f"{'':16s} from {origin}: {path}")
    return "\n".join(lines) if lines else "no robots registered"
